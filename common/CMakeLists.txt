# What the modules share: the bounds every front end applies alike (header only), and what the
# bridgegen and dem command lines say alike.
add_library(pendular_limits INTERFACE)
target_include_directories(pendular_limits INTERFACE include)

add_library(pendular_cli STATIC src/subcommands.cpp)
target_include_directories(pendular_cli PUBLIC include)
target_link_libraries(pendular_cli PUBLIC CLI11::CLI11 PRIVATE fmt::fmt pendular_options)
