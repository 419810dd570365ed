# Analytical references: catenoid, toroidal approximation, Willett, Lian.
add_library(bridgegen_analytic src/analytic.cpp src/gsl_numerics.cpp)
target_include_directories(bridgegen_analytic PUBLIC include PRIVATE src)
target_link_libraries(bridgegen_analytic PUBLIC tables_fields PRIVATE pendular_options GSL::gsl)

# The exact Laplace-Young solver (DOP853, and CVODES as the reference).
add_library(bridgegen_core
  src/bridge_solver.cpp
  src/cvodes_profile.cpp
  src/dop853_profile.cpp
  src/bridge_geometry.cpp
  src/batch.cpp
  src/volume_rupture.cpp
  src/sundials_check.cpp
  src/progress_bar.cpp
)
target_include_directories(bridgegen_core PUBLIC include PRIVATE src)
target_link_libraries(bridgegen_core
  PUBLIC tables_fields bridgegen_analytic
  PRIVATE pendular_options SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
  OpenMP::OpenMP_CXX fmt::fmt)

# Table generation: exact solutions on the grids of tables/, and the slice a DEM scene needs.
add_library(bridgegen_tables src/table_generator.cpp src/scene_slice.cpp)
target_include_directories(bridgegen_tables PUBLIC include)
target_link_libraries(bridgegen_tables PUBLIC bridgegen_core tables
  PRIVATE pendular_options pendular_limits fmt::fmt OpenMP::OpenMP_CXX)

# Capillary files for Yade's capillary law, from the exact solver.
add_library(bridgegen_yade src/yade_export.cpp)
target_include_directories(bridgegen_yade PUBLIC include PRIVATE src)
target_link_libraries(bridgegen_yade PUBLIC bridgegen_core
  PRIVATE pendular_options pendular_limits fmt::fmt OpenMP::OpenMP_CXX)

# The command-line tool; main stays thin, subcommands live in cli/.
add_executable(bridgegen
  cli/main.cpp
  cli/solve_command.cpp
  cli/family_command.cpp
  cli/bench_command.cpp
  cli/table_command.cpp
  cli/references_command.cpp
  cli/table_bench_command.cpp
  cli/export_yade_command.cpp
  cli/io.cpp
  cli/output_file.cpp
  cli/options.cpp
)
target_include_directories(bridgegen PRIVATE cli)
target_link_libraries(bridgegen PRIVATE bridgegen_core bridgegen_tables bridgegen_yade pendular_options
  pendular_limits pendular_cli pendular_version CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json pendular_csv OpenMP::OpenMP_CXX)

