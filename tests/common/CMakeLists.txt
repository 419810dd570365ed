add_executable(common_subcommands_test subcommands_test.cpp)
target_link_libraries(common_subcommands_test PRIVATE pendular_cli pendular_options GTest::gmock
  GTest::gtest_main)
gtest_discover_tests(common_subcommands_test DISCOVERY_TIMEOUT 60 TEST_PREFIX "common.")
