# Tests of tables/: format, validation, interpolation.
add_executable(tables_test
  basics_test.cpp
  fast_math_test.cpp
  interpolator_test.cpp
  kernel_sets_test.cpp
  reference_test.cpp
  table_file_test.cpp
)
# HDF5 directly too: the tests damage files with the raw C API. tables/src for the internal
# fast_math.hpp, compiled like the library (no implicit FMA contraction).
target_include_directories(tables_test PRIVATE ${PROJECT_SOURCE_DIR}/tables/src)
target_compile_options(tables_test PRIVATE -ffp-contract=off)
target_link_libraries(tables_test PRIVATE tables HDF5::HDF5 pendular_version pendular_options
  GTest::gtest_main)
# Named tables.* so that `ctest -R tables` runs them all.
gtest_discover_tests(tables_test DISCOVERY_TIMEOUT 30 TEST_PREFIX "tables."
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# The lookups again on the other kernel sets the CPU offers (tables/README.md "Cost"): the
# SSE2 fallback, and AVX2 without the AVX-512 all-fields contraction. On a CPU without them
# these runs repeat the default kernels.
set(tables_kernel_tests "Interpolator*:Tables/MatchesReference*:FastMath*")
gtest_discover_tests(tables_test DISCOVERY_TIMEOUT 30 TEST_PREFIX "tables.sse2." TEST_FILTER
  ${tables_kernel_tests} PROPERTIES ENVIRONMENT
  "PENDULAR_TABLES_NO_AVX2=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
gtest_discover_tests(tables_test DISCOVERY_TIMEOUT 30 TEST_PREFIX "tables.avx2." TEST_FILTER
  ${tables_kernel_tests} PROPERTIES ENVIRONMENT
  "PENDULAR_TABLES_NO_AVX512=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")

# Own executable: it replaces the global operator new to count allocations.
add_executable(tables_alloc_test alloc_test.cpp)
target_link_libraries(tables_alloc_test PRIVATE tables HDF5::HDF5 pendular_options
  GTest::gtest_main)
gtest_discover_tests(tables_alloc_test DISCOVERY_TIMEOUT 30 TEST_PREFIX "tables.")
