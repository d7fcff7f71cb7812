find_package(benchmark REQUIRED)
add_executable(meshwave_bench metrics_bench.cpp)
target_link_libraries(meshwave_bench PRIVATE meshwave_io meshwave_metrics Eigen3::Eigen benchmark::benchmark
  meshwave_build_flags)
target_compile_definitions(meshwave_bench PRIVATE MESHWAVE_DATA_DIR="${MESHWAVE_DATA_DIR}")
