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
pendular_bridgegen_test(table_generator_test bridgegen_tables pendular_limits)
pendular_bridgegen_test(scene_slice_test bridgegen_tables)
# The integrator is private to bridgegen_core: its header is included directly.
pendular_bridgegen_test(dop853_test pendular_options)
target_include_directories(bridgegen_dop853_test PRIVATE ${PROJECT_SOURCE_DIR}/bridgegen/src)
# So are the GSL wrappers of the analytic references.
pendular_bridgegen_test(gsl_numerics_test bridgegen_analytic GSL::gsl GTest::gmock)
target_include_directories(bridgegen_gsl_numerics_test PRIVATE ${PROJECT_SOURCE_DIR}/bridgegen/src)

# The command line on bad input (cli_test.cpp runs the binary): exit codes and messages.
add_executable(bridgegen_cli_test cli_test.cpp)
target_link_libraries(bridgegen_cli_test PRIVATE pendular_test_support pendular_options GTest::gmock
  GTest::gtest_main)
target_compile_definitions(bridgegen_cli_test PRIVATE BRIDGEGEN_EXE="$<TARGET_FILE:bridgegen>")
add_dependencies(bridgegen_cli_test bridgegen)
gtest_discover_tests(bridgegen_cli_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "bridgegen.cli."
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Table files under faults (docs/reliability.md "Tables"): full disk, unfinished files, writers
# sharing a path, tables rewritten with h5py (Debian's python3-h5py, for the system python).
add_library(enospc_shim MODULE enospc_shim.c)
target_link_libraries(enospc_shim PRIVATE ${CMAKE_DL_LIBS})
find_program(PENDULAR_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT PENDULAR_SYSTEM_PYTHON)
  find_program(PENDULAR_SYSTEM_PYTHON NAMES python3)
endif()
foreach(case full_disk partial parallel tamper)
  add_test(NAME bridgegen.table_reliability.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/table_reliability_test.sh ${case}
      $<TARGET_FILE:bridgegen> $<TARGET_FILE:enospc_shim> ${PENDULAR_SYSTEM_PYTHON}
      ${CMAKE_CURRENT_SOURCE_DIR}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bridgegen.table_reliability.${case} PROPERTIES LABELS reliability
    SKIP_RETURN_CODE 77)
endforeach()

# Yade capillary files: the library (yade_export_test.cpp), the command line
# (export_yade_cli_test.cpp), and Yade's own capillary law on exported files
# (yade_capillary_test.sh, skipped when the Debian package yade is absent).
pendular_bridgegen_test(yade_export_test bridgegen_yade GTest::gmock)
add_executable(export_yade_cli_test export_yade_cli_test.cpp)
target_link_libraries(export_yade_cli_test PRIVATE pendular_test_support pendular_options
  GTest::gtest_main)
target_compile_definitions(export_yade_cli_test PRIVATE BRIDGEGEN_EXE="$<TARGET_FILE:bridgegen>")
add_dependencies(export_yade_cli_test bridgegen)
gtest_discover_tests(export_yade_cli_test DISCOVERY_TIMEOUT 60
  TEST_PREFIX "bridgegen.cli.export_yade." WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME bridgegen.yade_capillary
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/yade_capillary_test.sh $<TARGET_FILE:bridgegen>
    ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(bridgegen.yade_capillary PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

# The command line's files: points files in users' dialects, full disks, JSON output.
add_executable(cli_files_test cli_files_test.cpp)
target_link_libraries(cli_files_test PRIVATE pendular_test_support pendular_options
  nlohmann_json::nlohmann_json
  GTest::gmock GTest::gtest_main)
target_compile_definitions(cli_files_test PRIVATE BRIDGEGEN_EXE="$<TARGET_FILE:bridgegen>"
  CSV_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/csv/data")
add_dependencies(cli_files_test bridgegen)
gtest_discover_tests(cli_files_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "bridgegen.cli_files."
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
