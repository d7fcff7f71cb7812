find_package(benchmark REQUIRED)
add_executable(meshwave_bench metrics_bench.cpp)
target_link_libraries(meshwave_bench PRIVATE meshwave_io meshwave_metrics Eigen3::Eigen benchmark::benchmark
  meshwave_build_flags)
target_compile_definitions(meshwave_bench PRIVATE MESHWAVE_DATA_DIR="${MESHWAVE_DATA_DIR}")

# Rate-distortion and speed harness (bench/rd.sh runs it and draws the plots).
# Peers: quantize + delta + zstd -19 (libzstd) and meshoptimizer's codecs (Debian's 0.18).
find_package(zstd REQUIRED)
find_package(meshoptimizer REQUIRED)
add_executable(meshwave_rd rd.cpp peers.cpp)
target_link_libraries(meshwave_rd PRIVATE meshwave_io meshwave_metrics meshwave_encoder meshwave_decoder draco::draco
  zstd::libzstd_shared meshoptimizer::meshoptimizer meshwave_build_flags)
target_compile_definitions(meshwave_rd PRIVATE MESHWAVE_DATA_DIR="${MESHWAVE_DATA_DIR}")

# Decoder kernels: range and zerotree decoding, inverse lifting, a full GOP.
add_executable(meshwave_codec_bench codec_bench.cpp)
target_link_libraries(meshwave_codec_bench PRIVATE meshwave_io meshwave_encoder meshwave_decoder benchmark::benchmark
  meshwave_build_flags)
target_compile_definitions(meshwave_codec_bench PRIVATE MESHWAVE_DATA_DIR="${MESHWAVE_DATA_DIR}")

# Where the bits of a mode (iv) stream go (bench/RESULTS-bits.md).
add_executable(meshwave_bits bits.cpp)
target_link_libraries(meshwave_bits PRIVATE meshwave_io meshwave_encoder meshwave_common meshwave_build_flags)

# Native decode speed through the frame callback (bindings/web/bench.mjs compares it with WebAssembly).
add_executable(meshwave_decode_speed decode_speed.cpp)
target_link_libraries(meshwave_decode_speed PRIVATE meshwave_decoder meshwave_build_flags)

# The experiment behind BASE's vertex-order stream (bench/RESULTS.md).
add_executable(meshwave_vertex_order_estimate vertex_order_estimate.cpp)
target_link_libraries(meshwave_vertex_order_estimate PRIVATE meshwave_io meshwave_encoder meshwave_decoder meshwave_common
  meshwave_build_flags)

# Where the bytes of ORIG's unweld table go (the estimate behind its next format).
add_executable(meshwave_unweld_estimate unweld_estimate.cpp)
target_link_libraries(meshwave_unweld_estimate PRIVATE meshwave_io meshwave_common meshwave_build_flags)

# What a multi-symbol coder would cost and save against the zerotree (an estimate).
add_executable(meshwave_coefficient_coder_estimate coefficient_coder_estimate.cpp)
target_link_libraries(meshwave_coefficient_coder_estimate PRIVATE meshwave_decoder meshwave_common meshwave_build_flags)

# The cost of a first touch of fresh memory (bench/decode_threads.sh prints it beside its first decodes).
add_executable(meshwave_page_fault_cost page_fault_cost.cpp)
target_link_libraries(meshwave_page_fault_cost PRIVATE meshwave_build_flags)
