# The peers benchmark (README.md): dem's side, run by run.py with LAMMPS and Yade.
add_executable(dem_peers dem_peers.cpp)
target_link_libraries(dem_peers PRIVATE dem_app fmt::fmt pendular_options)
