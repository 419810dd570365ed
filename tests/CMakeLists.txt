include(GoogleTest)
# Tests mirror the modules: tests/<module>/ holds the tests of <module>/.
foreach(module bridgegen tables dem lammps)
  string(TOUPPER ${module} upper)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND (module STREQUAL "tables" OR PENDULAR_WITH_${upper}))
    add_subdirectory(${module})
  endif()
endforeach()
