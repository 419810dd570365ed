# Each test file is its own binary so a module's tests build and run alone.
function(pendular_bridgegen_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} pendular_options GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

pendular_bridgegen_test(analytic_test bridgegen_analytic)
pendular_bridgegen_test(bridge_solver_test bridgegen_core)
pendular_bridgegen_test(references_test bridgegen_core)
pendular_bridgegen_test(table_generator_test bridgegen_tables)
# The integrator is private to bridgegen_core: its header is included directly.
pendular_bridgegen_test(dop853_test pendular_options)
target_include_directories(dop853_test PRIVATE ${PROJECT_SOURCE_DIR}/bridgegen/src)
