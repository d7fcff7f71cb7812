# A decoder-only consumer: find_package(meshwave COMPONENTS decoder) needs no
# other package (run.sh forbids finding Draco), and the program links the shared
# meshwave::decoder through the C API.
cmake_minimum_required(VERSION 3.20)
project(meshwave_decoder_consumer LANGUAGES C CXX)
find_package(meshwave 0.1 REQUIRED COMPONENTS decoder)
add_executable(decoder_consumer main.c)
target_link_libraries(decoder_consumer PRIVATE meshwave::decoder)
# The C API is implemented in C++: link with the C++ driver.
set_target_properties(decoder_consumer PROPERTIES LINKER_LANGUAGE CXX)
