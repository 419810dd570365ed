include(GoogleTest)
# Tests mirror the modules: tests/<module>/ holds the tests of <module>/.
foreach(module csv bridgegen tables dem)
  string(TOUPPER ${module} upper)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND (module STREQUAL "tables" OR module STREQUAL "csv" OR PENDULAR_WITH_${upper}))
    add_subdirectory(${module})
  endif()
endforeach()
