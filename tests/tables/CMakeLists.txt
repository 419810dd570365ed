# Tests of tables/: format, validation, interpolation. Each test file is its own binary,
# tables_<file>; CTest names start with tables. so that `ctest -R tables` runs them all.
set(tables_lsan "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
function(pendular_tables_test name)
  add_executable(tables_${name} ${name}.cpp test_util.hpp)
  # HDF5 directly too: the tests damage files with the raw C API. tables/src for the internal
  # fast_math.hpp, compiled like the library (no implicit FMA contraction).
  target_include_directories(tables_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tables/src)
  target_compile_options(tables_${name} PRIVATE -ffp-contract=off)
  target_link_libraries(tables_${name} PRIVATE tables HDF5::HDF5 pendular_version pendular_options
    fmt::fmt GTest::gmock GTest::gtest_main)
  gtest_discover_tests(tables_${name} DISCOVERY_TIMEOUT 30 TEST_PREFIX "tables."
    PROPERTIES ENVIRONMENT "${tables_lsan}")
endfunction()

pendular_tables_test(basics_test)
pendular_tables_test(table_file_test)
# Replaces the global operator new to count allocations.
pendular_tables_test(alloc_test)
# The kernel sets against each other: AVX-512 = AVX2 bit for bit, SSE2 to rounding.
pendular_tables_test(kernel_sets_test)

# The lookups again on the other kernel sets the CPU offers (tables/README.md "Cost"): the
# SSE2 fallback, and AVX2 without the AVX-512 all-fields contraction. On a CPU without them
# these runs repeat the default kernels.
set(tables_kernel_tests "Interpolator*:Swings/BatchedForces*:Tables/MatchesReference*:FastMath*")
foreach(name fast_math_test interpolator_test gap_cell_test batched_lookup_test reference_test)
  pendular_tables_test(${name})
  gtest_discover_tests(tables_${name} DISCOVERY_TIMEOUT 30 TEST_PREFIX "tables.sse2." TEST_FILTER
    ${tables_kernel_tests} PROPERTIES ENVIRONMENT "PENDULAR_TABLES_NO_AVX2=1;${tables_lsan}")
  gtest_discover_tests(tables_${name} DISCOVERY_TIMEOUT 30 TEST_PREFIX "tables.avx2." TEST_FILTER
    ${tables_kernel_tests} PROPERTIES ENVIRONMENT "PENDULAR_TABLES_NO_AVX512=1;${tables_lsan}")
endforeach()

# Reliability of table files (docs/reliability.md "Tables"): processes sharing a table path, killed
# writers, unfinished files, corruption sweeps. The shared-path tests run twice: HDF5's own file
# locking must not matter (clusters often turn it off).
add_executable(tables_reliability_test table_reliability_test.cpp)
target_include_directories(tables_reliability_test PRIVATE ${PROJECT_SOURCE_DIR}/tables/src)
target_link_libraries(tables_reliability_test PRIVATE tables HDF5::HDF5 pendular_options
  GTest::gmock GTest::gtest_main)
gtest_discover_tests(tables_reliability_test DISCOVERY_TIMEOUT 30 TEST_PREFIX "tables.reliability."
  PROPERTIES LABELS reliability)
gtest_discover_tests(tables_reliability_test DISCOVERY_TIMEOUT 30
  TEST_PREFIX "tables.reliability.no_hdf5_locking." TEST_FILTER "SharedTablePath.*:UnfinishedTable.*"
  PROPERTIES LABELS reliability ENVIRONMENT HDF5_USE_FILE_LOCKING=FALSE)
