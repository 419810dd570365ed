# Each test file is its own binary, bridgegen_<file>, so a module's tests build and run alone.
# CTest names start with bridgegen. so that `ctest -R bridgegen` runs them all (as tables.* and
# dem.* do).
function(pendular_bridgegen_test name)
  add_executable(bridgegen_${name} ${name}.cpp)
  target_link_libraries(bridgegen_${name} PRIVATE ${ARGN} pendular_options fmt::fmt GTest::gmock
    GTest::gtest_main)
  gtest_discover_tests(bridgegen_${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "bridgegen.")
endfunction()

pendular_bridgegen_test(analytic_test bridgegen_analytic)
pendular_bridgegen_test(bridge_solver_test bridgegen_core)
pendular_bridgegen_test(references_test bridgegen_core)
pendular_bridgegen_test(table_generator_test bridgegen_tables)
pendular_bridgegen_test(scene_slice_test bridgegen_tables)
# The integrator is private to bridgegen_core: its header is included directly.
pendular_bridgegen_test(dop853_test pendular_options)
target_include_directories(bridgegen_dop853_test PRIVATE ${PROJECT_SOURCE_DIR}/bridgegen/src)

# The command line on bad input (cli_test.cpp runs the binary): exit codes and messages.
add_executable(bridgegen_cli_test cli_test.cpp)
target_link_libraries(bridgegen_cli_test PRIVATE pendular_options GTest::gmock GTest::gtest_main)
target_compile_definitions(bridgegen_cli_test PRIVATE BRIDGEGEN_EXE="$<TARGET_FILE:bridgegen>")
add_dependencies(bridgegen_cli_test bridgegen)
gtest_discover_tests(bridgegen_cli_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "bridgegen.cli."
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
