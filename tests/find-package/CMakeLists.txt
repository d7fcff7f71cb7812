# A consumer project: proves that an installed meshwave is usable through find_package.
cmake_minimum_required(VERSION 3.20)
project(meshwave_consumer LANGUAGES CXX)
find_package(meshwave 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE meshwave::io meshwave::metrics)
target_compile_features(consumer PRIVATE cxx_std_17)
