# meshwave::common: core types (Animation, Status, topology); the standard library only.
add_library(meshwave_common STATIC
  common/status.cpp
  common/animation.cpp
  common/edge_map.cpp
  common/topology.cpp
  common/crc32c.cpp
  common/range_coder.cpp
  common/hierarchy.cpp
  common/vertex_hierarchy.cpp
  common/vertex_order.cpp
  common/wavelet.cpp
  common/batch_synthesis.cpp
  common/gop_temporal.cpp
  common/huge_pages.cpp
  common/zerotree_decoder.cpp
  common/polygons.cpp
  common/format.cpp)
add_library(meshwave::common ALIAS meshwave_common)
# The batch synthesis: square roots without errno (the same values), and no
# warning about the ABI of its vector types, which never leave the file.
set_source_files_properties(common/batch_synthesis.cpp PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno;-Wno-psabi>")
if(EMSCRIPTEN)
  # WebAssembly's 128-bit SIMD (every current browser and Node 16.4 on) for the same lanes.
  set_property(SOURCE common/batch_synthesis.cpp APPEND PROPERTY COMPILE_OPTIONS -msimd128)
endif()
set_target_properties(meshwave_common PROPERTIES EXPORT_NAME common POSITION_INDEPENDENT_CODE ON)
target_include_directories(meshwave_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(meshwave_common PRIVATE $<BUILD_INTERFACE:meshwave_build_flags>)

if(NOT MESHWAVE_DECODER_ONLY)
# meshwave::io: readers, writers, validation and preparation of input animations.
add_library(meshwave_io STATIC
  io/file_bytes.cpp
  io/text_mesh.cpp
  io/mtl.cpp
  io/mesh_extras.cpp
  io/ply.cpp
  io/point_cache.cpp
  io/read_animation.cpp
  io/write_animation.cpp
  io/gltf.cpp
  io/gltf_write.cpp
  io/prepare.cpp
  io/frame_source.cpp
  io/procedural.cpp)
add_library(meshwave::io ALIAS meshwave_io)
set_target_properties(meshwave_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(meshwave_io PUBLIC meshwave_common
  PRIVATE TinyGLTF::TinyGLTF Eigen3::Eigen $<BUILD_INTERFACE:meshwave_build_flags>)

# meshwave::metrics: surface distance, KG error, STED.
add_library(meshwave_metrics STATIC
  metrics/triangle_bvh.cpp
  metrics/surface_distance.cpp
  metrics/animation_error.cpp)
add_library(meshwave::metrics ALIAS meshwave_metrics)
set_target_properties(meshwave_metrics PROPERTIES EXPORT_NAME metrics POSITION_INDEPENDENT_CODE ON)
target_link_libraries(meshwave_metrics PUBLIC meshwave_common
  PRIVATE Eigen3::Eigen Threads::Threads $<BUILD_INTERFACE:meshwave_build_flags>)

endif()

# meshwave_decoder: the .mwv decoder as a static library for the tools and tests
# (common + Draco + the standard library).
add_library(meshwave_decoder STATIC
  decoder/decoder.cpp
  decoder/gop_decode.cpp
  decoder/orig_chunk_parse.cpp
  decoder/attribute_chunk_parse.cpp
  decoder/part_chunk_parse.cpp
  decoder/stages.cpp
  decoder/prepared_stream.cpp
  decoder/output_map.cpp
  decoder/draco_connectivity.cpp
  decoder/c_api.cpp)
set_target_properties(meshwave_decoder PROPERTIES EXPORT_NAME decoder_static POSITION_INDEPENDENT_CODE ON)
target_link_libraries(meshwave_decoder PUBLIC meshwave_common
  PRIVATE draco::draco Threads::Threads $<BUILD_INTERFACE:meshwave_build_flags>)

if(MESHWAVE_DECODER_ONLY)
  return()
endif()

# The installed meshwave::decoder: a shared library holding the decoder, the
# common code and, from Draco's static archive, only the objects the decoder
# pulls in (Draco's symbols stay inside). A player links it with nothing else
# than the C and C++ standard libraries.
find_library(MESHWAVE_DRACO_ARCHIVE NAMES libdraco.a)
add_library(meshwave_decoder_shared SHARED
  decoder/decoder.cpp
  decoder/gop_decode.cpp
  decoder/orig_chunk_parse.cpp
  decoder/attribute_chunk_parse.cpp
  decoder/part_chunk_parse.cpp
  decoder/stages.cpp
  decoder/prepared_stream.cpp
  decoder/output_map.cpp
  decoder/draco_connectivity.cpp
  decoder/c_api.cpp)
set_target_properties(meshwave_decoder_shared PROPERTIES OUTPUT_NAME meshwave_decoder EXPORT_NAME decoder
  VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(meshwave_decoder_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(meshwave_decoder_shared PRIVATE $<TARGET_PROPERTY:draco::draco,INTERFACE_INCLUDE_DIRECTORIES>)
if(MESHWAVE_DRACO_ARCHIVE)
  target_link_libraries(meshwave_decoder_shared PRIVATE $<BUILD_INTERFACE:meshwave_common> ${MESHWAVE_DRACO_ARCHIVE}
    Threads::Threads $<BUILD_INTERFACE:meshwave_build_flags>)
  target_link_options(meshwave_decoder_shared PRIVATE -Wl,--exclude-libs,libdraco.a
    -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/decoder/exports.map)
  set_property(TARGET meshwave_decoder_shared APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/decoder/exports.map)
else()
  message(STATUS "meshwave: no libdraco.a; the shared decoder links libdraco dynamically")
  target_link_libraries(meshwave_decoder_shared PRIVATE $<BUILD_INTERFACE:meshwave_common> draco::draco
    Threads::Threads $<BUILD_INTERFACE:meshwave_build_flags>)
endif()
add_library(meshwave::decoder ALIAS meshwave_decoder_shared)
if(MESHWAVE_DRACO_ARCHIVE)
  set(MESHWAVE_DECODER_NEEDS_DRACO FALSE PARENT_SCOPE)
else()
  set(MESHWAVE_DECODER_NEEDS_DRACO TRUE PARENT_SCOPE)
endif()

# meshwave::encoder: motion estimation, MAPS remeshing, forward transforms, zerotree coding, rate allocation.
add_library(meshwave_encoder STATIC
  encoder/motion.cpp
  encoder/maps.cpp
  encoder/semiregular.cpp
  encoder/remesh.cpp
  encoder/forward_transform.cpp
  encoder/zerotree_encoder.cpp
  encoder/location_coder.cpp
  encoder/unweld_corners.cpp
  encoder/draco_connectivity_encoder.cpp
  encoder/orig_chunk.cpp
  encoder/attribute_chunk.cpp
  encoder/part_chunk.cpp
  encoder/polygon_chunk.cpp
  encoder/header_check.cpp
  encoder/vertex_mode.cpp
  encoder/auto_mode.cpp
  encoder/gop_coding.cpp
  encoder/gop_signal.cpp
  encoder/allocation.cpp
  encoder/memory_budget.cpp
  encoder/spill_file.cpp
  encoder/stream_setup.cpp
  encoder/period_detect.cpp
  encoder/encoder.cpp)
add_library(meshwave::encoder ALIAS meshwave_encoder)
set_target_properties(meshwave_encoder PROPERTIES EXPORT_NAME encoder POSITION_INDEPENDENT_CODE ON)
target_link_libraries(meshwave_encoder PUBLIC meshwave_common meshwave_decoder meshwave_io
  PRIVATE meshwave_metrics draco::draco Eigen3::Eigen OpenMeshCore OpenMeshTools Threads::Threads
  $<BUILD_INTERFACE:meshwave_build_flags>)

install(TARGETS meshwave_common meshwave_io meshwave_metrics meshwave_decoder meshwave_decoder_shared meshwave_encoder
  EXPORT meshwaveTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/meshwave DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(MESHWAVE_BUILD_CLI)
  add_executable(meshwave
    cli/main.cpp
    cli/progress_bar.cpp
    cli/cmd_info.cpp
    cli/stream_info.cpp
    cli/cmd_convert.cpp
    cli/cmd_eval.cpp
    cli/cmd_generate.cpp
    cli/cmd_remesh.cpp
    cli/cmd_codec.cpp
    cli/cmd_concat.cpp
    cli/file_output.cpp)
  target_link_libraries(meshwave PRIVATE meshwave_io meshwave_metrics meshwave_encoder meshwave_decoder CLI11::CLI11
    nlohmann_json::nlohmann_json meshwave_build_flags)
  install(TARGETS meshwave RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
