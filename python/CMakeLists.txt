# The Python module `railvib` (pybind11 from Debian): the package folder python/railvib/ of the
# build tree holds __init__.py and the compiled _railvib; `PYTHONPATH=build/release/python`
# imports it (README "Python"), and `cmake --install` puts it under the prefix's Python path.
set(RAILVIB_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python/railvib)
pybind11_add_module(railvib_python MODULE src/railvib_module.cpp src/case_values.cpp)
set_target_properties(railvib_python PROPERTIES OUTPUT_NAME _railvib
                      LIBRARY_OUTPUT_DIRECTORY ${RAILVIB_PYTHON_PACKAGE})
target_include_directories(railvib_python PRIVATE src)
target_link_libraries(railvib_python PRIVATE railvib::pipeline tomlplusplus::tomlplusplus
                      spdlog::spdlog fmt::fmt)
railvib_set_warnings(railvib_python)
configure_file(railvib/__init__.py ${RAILVIB_PYTHON_PACKAGE}/__init__.py COPYONLY)
