cmake_minimum_required(VERSION 3.20)
project(meshwave VERSION 0.1.0 LANGUAGES CXX)

# Tests, benchmarks and fuzzers default to ON only when meshwave is the top-level project.
set(MESHWAVE_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MESHWAVE_IS_TOP_LEVEL ON)
endif()

option(MESHWAVE_BUILD_CLI "Build the meshwave command-line tool" ON)
option(MESHWAVE_BUILD_TESTS "Build the GoogleTest suite" ${MESHWAVE_IS_TOP_LEVEL})
option(MESHWAVE_BUILD_BENCH "Build the Google Benchmark microbenchmarks" ${MESHWAVE_IS_TOP_LEVEL})
option(MESHWAVE_BUILD_FUZZ "Build libFuzzer harnesses (needs clang)" OFF)
option(MESHWAVE_WERROR "Treat warnings as errors" OFF)
option(MESHWAVE_BUILD_PYTHON "Build the Python module (bindings/python, pybind11)" OFF)
set(MESHWAVE_PYTHON_OUTPUT_DIR "${CMAKE_BINARY_DIR}/python" CACHE PATH "Where the Python module is written")
# The decoder alone (common + decoder, Draco's decoder): the WebAssembly build
# (bindings/web) configures this with Emscripten; nothing else is looked for.
if(EMSCRIPTEN)
  set(MESHWAVE_DECODER_ONLY_DEFAULT ON)
else()
  set(MESHWAVE_DECODER_ONLY_DEFAULT OFF)
endif()
option(MESHWAVE_DECODER_ONLY "Build only the decoder (and, with Emscripten, its WebAssembly module)" ${MESHWAVE_DECODER_ONLY_DEFAULT})
option(MESHWAVE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(MESHWAVE_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared test animations (read-only, never copied into the tree)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Threads REQUIRED)
if(MESHWAVE_DECODER_ONLY)
  set(MESHWAVE_BUILD_CLI OFF)
  set(MESHWAVE_BUILD_TESTS OFF)
  set(MESHWAVE_BUILD_BENCH OFF)
  set(MESHWAVE_BUILD_PYTHON OFF)
  set(MESHWAVE_BUILD_FUZZ OFF)
  include(cmake/DracoForDecoderOnly.cmake)
else()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(TinyGLTF REQUIRED)
  find_package(OpenMesh REQUIRED)
  find_package(draco REQUIRED)
endif()
if(MESHWAVE_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
endif()

# Warnings and sanitizers are applied per target through this interface library,
# never through global flags.
add_library(meshwave_build_flags INTERFACE)
target_compile_features(meshwave_build_flags INTERFACE cxx_std_17)
target_compile_options(meshwave_build_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  $<$<BOOL:${MESHWAVE_WERROR}>:-Werror>)
# Every floating-point operation rounds on its own (format-spec section 9): no
# a * b + c fused into one FMA. GCC fuses by default in GNU mode wherever the
# target has FMA (aarch64, or x86-64 with -march=x86-64-v3 or native), and
# Clang within an expression; either way every decoded position then differs
# from the conformance vectors' in its last bits.
target_compile_options(meshwave_build_flags INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
if(MESHWAVE_BUILD_FUZZ)
  # Coverage for libFuzzer in every meshwave target (the harnesses add the fuzzer runtime).
  target_compile_options(meshwave_build_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(MESHWAVE_SANITIZE)
  target_compile_options(meshwave_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(meshwave_build_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(codec)

if(MESHWAVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MESHWAVE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MESHWAVE_BUILD_PYTHON)
  add_subdirectory(bindings/python)
endif()
if(MESHWAVE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(MESHWAVE_DECODER_ONLY)
  if(EMSCRIPTEN)
    add_subdirectory(bindings/web)
  endif()
  return()
endif()

# Exported package: find_package(meshwave) gives meshwave::common, meshwave::io, meshwave::metrics.
install(EXPORT meshwaveTargets NAMESPACE meshwave:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meshwave)
configure_package_config_file(cmake/meshwaveConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/meshwaveConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meshwave)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/meshwaveConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/meshwaveConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/meshwaveConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meshwave)
