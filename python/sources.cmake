# granshear._core, the Python module (docs/python.md): pybind11 from Debian (pybind11-dev),
# built into build/python/granshear/, where the package python/granshear finds it.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(granshear_core MODULE
  python/bindings/module.cpp
  python/bindings/data.cpp
  python/bindings/analyses.cpp
  python/bindings/structure.cpp
)
target_link_libraries(granshear_core PRIVATE gs_formats gs_analyses gs_lib)
set_target_properties(granshear_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/granshear)
# The libraries it links go into a shared object.
set_target_properties(gs_lib gs_analyses gs_formats PROPERTIES POSITION_INDEPENDENT_CODE ON)
