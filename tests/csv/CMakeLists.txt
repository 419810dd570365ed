add_executable(csv_reader_test csv_reader_test.cpp)
target_link_libraries(csv_reader_test PRIVATE pendular_csv pendular_options GTest::gmock GTest::gtest_main)
target_compile_definitions(csv_reader_test PRIVATE CSV_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(csv_reader_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "csv.")
