find_package(GTest REQUIRED)
include(GoogleTest)

add_library(meshwave_test_support STATIC test_support.cpp)
target_link_libraries(meshwave_test_support PUBLIC meshwave_io GTest::gtest Eigen3::Eigen meshwave_build_flags)
target_compile_definitions(meshwave_test_support PUBLIC
  MESHWAVE_DATA_DIR="${MESHWAVE_DATA_DIR}"
  MESHWAVE_CLI_PATH="$<TARGET_FILE:meshwave>")

target_link_libraries(meshwave_test_support PUBLIC nlohmann_json::nlohmann_json)
foreach(name io_test obj_texcoords_test obj_materials_test ply_attributes_test prepare_test topology_test metrics_test data_test cli_test remesh_test codec_test hostile_test stream_test vertex_mode_test scale_test attributes_test parts_test period_test isolated_vertices_test polygons_test)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE meshwave_test_support meshwave_io meshwave_metrics meshwave_encoder meshwave_decoder TinyGLTF::TinyGLTF GTest::gtest_main
    meshwave_build_flags)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
add_dependencies(cli_test meshwave)

# find_package(meshwave) from an installed copy, in a separate consumer project
# (not in sanitizer builds: the consumer is built without the sanitizer runtime).
if(NOT MESHWAVE_SANITIZE)
  add_test(NAME FindPackage.Consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/find-package/run.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(FindPackage.Consumer PROPERTIES TIMEOUT 300)
endif()

# Fuzz smoke: the libFuzzer harnesses driven by fuzz/smoke_main.cpp (no clang
# needed), on seeds from fuzz/seeds and from encodes of the procedural sample.
foreach(format Obj Off Ply)
  string(TOLOWER ${format} lower)
  add_executable(smoke_${lower} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_mesh_parser.cpp ${PROJECT_SOURCE_DIR}/fuzz/smoke_main.cpp)
  target_compile_definitions(smoke_${lower} PRIVATE MESHWAVE_FUZZ_PARSER=Parse${format})
  target_link_libraries(smoke_${lower} PRIVATE meshwave_io meshwave_build_flags)
  file(GLOB seeds ${PROJECT_SOURCE_DIR}/fuzz/seeds/*.${lower})
  add_test(NAME FuzzSmoke.${lower} COMMAND smoke_${lower} 20000 ${seeds})
endforeach()
foreach(variant decoder decoder_nocrc)
  add_executable(smoke_${variant} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_decoder.cpp ${PROJECT_SOURCE_DIR}/fuzz/smoke_main.cpp)
  target_link_libraries(smoke_${variant} PRIVATE meshwave_decoder meshwave_build_flags)
endforeach()
target_compile_definitions(smoke_decoder_nocrc PRIVATE MESHWAVE_FUZZ_REPAIR_CRC)
add_executable(smoke_stream ${PROJECT_SOURCE_DIR}/fuzz/fuzz_stream.cpp ${PROJECT_SOURCE_DIR}/fuzz/smoke_main.cpp)
target_link_libraries(smoke_stream PRIVATE meshwave_decoder meshwave_build_flags)
add_executable(smoke_headers ${PROJECT_SOURCE_DIR}/fuzz/fuzz_headers.cpp ${PROJECT_SOURCE_DIR}/fuzz/smoke_main.cpp)
target_link_libraries(smoke_headers PRIVATE meshwave_common meshwave_build_flags)
foreach(ext pc2 mdd glb)
  add_executable(smoke_${ext} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_file.cpp ${PROJECT_SOURCE_DIR}/fuzz/smoke_main.cpp)
  target_compile_definitions(smoke_${ext} PRIVATE MESHWAVE_FUZZ_EXT=.${ext})
  target_link_libraries(smoke_${ext} PRIVATE meshwave_io meshwave_build_flags)
endforeach()
add_test(NAME FuzzSmoke.decoder COMMAND bash ${PROJECT_SOURCE_DIR}/fuzz/smoke_decoder.sh $<TARGET_FILE:meshwave>
  $<TARGET_FILE:smoke_decoder> $<TARGET_FILE:smoke_decoder_nocrc> $<TARGET_FILE:smoke_stream> $<TARGET_FILE:smoke_headers>
  $<TARGET_FILE:smoke_pc2> $<TARGET_FILE:smoke_mdd> $<TARGET_FILE:smoke_glb> ${MESHWAVE_DATA_DIR})
set_tests_properties(FuzzSmoke.decoder PROPERTIES TIMEOUT 600)

# Segment-parallel encoding on GNU parallel (Debian's), joined by meshwave concat.
add_test(NAME Segments.GnuParallel COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gnu_parallel_test.sh $<TARGET_FILE:meshwave>)
set_tests_properties(Segments.GnuParallel PROPERTIES TIMEOUT 300)
# The Slurm job-array script on a private single-node Slurm (Debian's slurm-wlm).
add_test(NAME Segments.SlurmJobArray COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:meshwave>)
set_tests_properties(Segments.SlurmJobArray PROPERTIES TIMEOUT 300)

# Conformance vectors (format-spec/conformance): decoded hashes and must-fail errors.
add_test(NAME Conformance.Vectors COMMAND bash ${PROJECT_SOURCE_DIR}/format-spec/conformance/check.sh $<TARGET_FILE:meshwave>)
