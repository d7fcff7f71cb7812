# The Python extension module meshwave._meshwave (pybind11 from Debian's
# pybind11-dev), built from the repository's own libraries. Configured by
# setup.py through the top-level project (-DMESHWAVE_BUILD_PYTHON=ON).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_meshwave src/module.cpp)
target_link_libraries(_meshwave PRIVATE meshwave_encoder meshwave_decoder meshwave_io meshwave_metrics meshwave_build_flags)
set_target_properties(_meshwave PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${MESHWAVE_PYTHON_OUTPUT_DIR}")
