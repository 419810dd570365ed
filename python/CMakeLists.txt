# The Python module `pendular` (pybind11, Debian's python3): build/python/pendular/, importable
# with PYTHONPATH=build/python. The C++ core (_core) links the solver and table libraries; the
# broadcasting layer and the pure-Python helpers are pendular/*.py, copied beside it.
pybind11_add_module(pendular_core MODULE NO_EXTRAS src/module.cpp src/dem_bindings.cpp)
set_target_properties(pendular_core PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/pendular)
target_link_libraries(pendular_core PRIVATE dem_app bridgegen_core bridgegen_tables tables fmt::fmt
  OpenMP::OpenMP_CXX pendular_options pendular_limits)
foreach(file __init__.py _args.py)
  configure_file(pendular/${file} ${CMAKE_CURRENT_BINARY_DIR}/pendular/${file} COPYONLY)
endforeach()
