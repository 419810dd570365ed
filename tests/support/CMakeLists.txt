# Support code of the tests of several modules: running a binary and capturing its output.
add_library(pendular_test_support STATIC run_binary.cpp run_binary.hpp)
target_include_directories(pendular_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pendular_test_support PRIVATE pendular_options)
