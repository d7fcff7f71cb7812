# libFuzzer harnesses; configure with CMAKE_CXX_COMPILER=clang++ and MESHWAVE_BUILD_FUZZ=ON.
foreach(format Obj Off Ply)
  string(TOLOWER ${format} lower)
  add_executable(fuzz_${lower} fuzz_mesh_parser.cpp)
  target_compile_definitions(fuzz_${lower} PRIVATE MESHWAVE_FUZZ_PARSER=Parse${format})
  target_link_libraries(fuzz_${lower} PRIVATE meshwave_io meshwave_build_flags)
  target_compile_options(fuzz_${lower} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${lower} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# The decoder, on raw streams and with the chunk CRCs repaired.
foreach(variant decoder decoder_nocrc)
  add_executable(fuzz_${variant} fuzz_decoder.cpp)
  target_link_libraries(fuzz_${variant} PRIVATE meshwave_decoder meshwave_build_flags)
  target_compile_options(fuzz_${variant} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${variant} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_compile_definitions(fuzz_decoder_nocrc PRIVATE MESHWAVE_FUZZ_REPAIR_CRC)

# The streaming decoder with fuzzer-chosen piece sizes, the header parsers,
# and the path-based readers (PC2, MDD, glTF binary, an OBJ's material library).
add_executable(fuzz_stream fuzz_stream.cpp)
target_link_libraries(fuzz_stream PRIVATE meshwave_decoder meshwave_build_flags)
add_executable(fuzz_headers fuzz_headers.cpp)
target_link_libraries(fuzz_headers PRIVATE meshwave_common meshwave_build_flags)
foreach(ext pc2 mdd glb mtl)
  add_executable(fuzz_${ext} fuzz_file.cpp)
  target_compile_definitions(fuzz_${ext} PRIVATE MESHWAVE_FUZZ_EXT=.${ext})
  target_link_libraries(fuzz_${ext} PRIVATE meshwave_io meshwave_build_flags)
endforeach()
foreach(name stream headers pc2 mdd glb mtl)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
