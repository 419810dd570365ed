include(GoogleTest)
# Tests mirror the modules: tests/<module>/ holds the tests of <module>/; tests/support/ the code
# the tests of several modules share.
add_subdirectory(support)
foreach(module common csv bridgegen tables dem lammps)
  string(TOUPPER ${module} upper)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND (module STREQUAL "tables" OR module STREQUAL "csv" OR module STREQUAL "common" OR PENDULAR_WITH_${upper}))
    add_subdirectory(${module})
  endif()
endforeach()

# Every relative link of the Markdown files resolves inside the repository, and no file mentions
# the reference material kept outside it (scripts/check_links.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs.links
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_links.py ${PROJECT_SOURCE_DIR})

# The Python module, with Debian's python3 and pytest (tests/python/), against this build's CLIs.
if(TARGET pendular_core)
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set(_pytest_env PYTHONPATH=${PROJECT_BINARY_DIR}/python PENDULAR_BUILD_DIR=${PROJECT_BINARY_DIR}
    OMP_WAIT_POLICY=PASSIVE ${PENDULAR_PYTHON_SANITIZER_ENV})
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${_pytest_env}"
    FIXTURES_REQUIRED dem_small_packing)
endif()
