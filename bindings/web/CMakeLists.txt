# The decoder as a WebAssembly module with an ES module API (configured with
# Emscripten by bindings/web/build.sh). Everything a page or node needs ends up
# in ${MESHWAVE_WEB_OUTPUT_DIR}: meshwave.mjs (the API), meshwave_wasm.mjs and
# meshwave_wasm.wasm (the module), and the player (index.html, player.mjs, frame_cache.mjs).
set(MESHWAVE_WEB_OUTPUT_DIR "${CMAKE_BINARY_DIR}/web" CACHE PATH "Where the WebAssembly decoder and the player are written")

add_executable(meshwave_wasm web_api.cpp)
target_link_libraries(meshwave_wasm PRIVATE meshwave_decoder meshwave_build_flags)
# Zero-cost WebAssembly exceptions: the decoder reports out-of-memory (bad_alloc) as a limit error.
target_compile_options(meshwave_wasm PRIVATE -fwasm-exceptions)
target_compile_options(meshwave_decoder PRIVATE -fwasm-exceptions)
target_compile_options(meshwave_common PRIVATE -fwasm-exceptions)
target_link_options(meshwave_wasm PRIVATE
  -fwasm-exceptions
  -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createMeshwaveModule
  -sENVIRONMENT=web,worker  # node runs it too: meshwave.mjs hands it the .wasm bytes
  -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2147483648 -sABORTING_MALLOC=0
  -sFILESYSTEM=0
  "-sEXPORTED_FUNCTIONS=['_malloc','_free']"
  "-sEXPORTED_RUNTIME_METHODS=['UTF8ToString']")
set_target_properties(meshwave_wasm PROPERTIES SUFFIX ".mjs" RUNTIME_OUTPUT_DIRECTORY "${MESHWAVE_WEB_OUTPUT_DIR}")

foreach(f meshwave.mjs index.html player.mjs frame_cache.mjs)
  configure_file(${f} "${MESHWAVE_WEB_OUTPUT_DIR}/${f}" COPYONLY)
endforeach()
