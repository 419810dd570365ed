# The Python module `pendular` (pybind11, Debian's python3): build/python/pendular/, importable
# with PYTHONPATH=build/python. The C++ core (_core) links the solver and table libraries; the
# broadcasting layer and the pure-Python helpers are pendular/__init__.py, copied beside it.
pybind11_add_module(pendular_core MODULE NO_EXTRAS src/module.cpp src/dem_bindings.cpp)
set_target_properties(pendular_core PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/pendular)
target_link_libraries(pendular_core PRIVATE dem_app bridgegen_core bridgegen_tables tables fmt::fmt
  OpenMP::OpenMP_CXX pendular_options)
configure_file(pendular/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/pendular/__init__.py COPYONLY)
