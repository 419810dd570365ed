# What the modules share: the bounds every front end applies alike (header only).
add_library(pendular_limits INTERFACE)
target_include_directories(pendular_limits INTERFACE include)
