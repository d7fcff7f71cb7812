# libFuzzer harnesses; configure with CMAKE_CXX_COMPILER=clang++ and MESHWAVE_BUILD_FUZZ=ON.
foreach(name fuzz_obj fuzz_off fuzz_ply)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE meshwave_io meshwave_build_flags)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
