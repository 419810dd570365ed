# dem: the DEM engine with capillary bridges. See dem/README.md.
find_package(tomlplusplus REQUIRED)

# Engine: particles, walls, contact law, capillary bridges, neighbour search, integration,
# measurements. Bridges are looked up in tables:: interpolators.
# The Simulation class spans several files: construction, stepping and capillarity
# (simulation.cpp), the state file (state_io.cpp), neighbour search (neighbours.cpp), the thread
# plan, the particle pass with one translation unit per instruction set (particle_pass*.cpp), the
# walls and servo (walls.cpp), the per-step fusion numbers of overlapping menisci
# (menisci_fusion.cpp).
add_library(dem_engine STATIC src/simulation.cpp src/state_io.cpp src/binary_io.cpp
  src/neighbours.cpp src/thread_plan.cpp src/particle_pass.cpp src/particle_pass_avx2.cpp
  src/particle_pass_avx512.cpp src/walls.cpp src/measure.cpp src/capillary_measure.cpp
  src/stress_invariants.cpp src/cap_overlaps.cpp src/menisci_overlaps.cpp src/menisci_fusion.cpp
  src/generate.cpp src/coordination.cpp)
target_include_directories(dem_engine PUBLIC include PRIVATE src)
# Eigen for the tensor algebra of output steps (stress invariants, the μ and σ tensors); the
# hot loops use vec3.hpp's fixed-size types.
target_link_libraries(dem_engine PUBLIC tables OpenMP::OpenMP_CXX PRIVATE fmt::fmt
  pendular_options PkgConfig::XXHASH Eigen3::Eigen)
# sqrt as one instruction (no errno branch); results are unchanged (IEEE sqrt is exact-rounded).
# No implicit a*b + c fusion, whatever the target (the particle pass also has an AVX2 version):
# the lane kernels must do the scalar kernels' roundings. Public, so that the tests and the
# benchmark, which inline the kernels, are built the same way.
target_compile_options(dem_engine PUBLIC -fno-math-errno -ffp-contract=off)
# GCC notes that 32-byte vectors (the 4-lane kernels' type) pass differently with and without
# AVX. Every function taking or returning one is always_inline (contact_lanes.hpp), so no call
# ever passes one; the note is noise.
target_compile_options(dem_engine PUBLIC -Wno-psabi)
# Opt-in: code for the build machine's CPU (the contact kernel then runs 4 pairs per instruction
# with AVX instead of 2 with SSE2; contact_lanes.hpp). Off by default: the binaries must run on
# other machines (CI); the default build picks its AVX2 pass at run time anyway (within ~4 %).
option(PENDULAR_DEM_NATIVE "Build the DEM engine (and its users) with -march=native" OFF)
if(PENDULAR_DEM_NATIVE)
  target_compile_options(dem_engine PUBLIC -march=native)
endif()

# Scenes, protocols and outputs on top of the engine. Table generation and exact bridge solves
# come from bridgegen when it is built (PENDULAR_WITH_BRIDGEGEN); without it a wet scene needs
# an existing table file.
add_library(dem_app STATIC src/scene.cpp src/protocol.cpp src/output.cpp src/wet.cpp
  src/output_file.cpp src/output_lock.cpp src/memory_check.cpp src/export.cpp)
target_include_directories(dem_app PUBLIC include)
target_link_libraries(dem_app PUBLIC dem_engine PRIVATE tomlplusplus::tomlplusplus fmt::fmt
  pendular_options pendular_limits OpenMP::OpenMP_CXX)
if(TARGET bridgegen_tables)
  target_link_libraries(dem_app PRIVATE bridgegen_tables)
  target_compile_definitions(dem_app PRIVATE DEM_WITH_BRIDGEGEN=1)
else()
  target_compile_definitions(dem_app PRIVATE DEM_WITH_BRIDGEGEN=0)
endif()

add_executable(dem cli/main.cpp cli/common.cpp cli/run_command.cpp cli/check_command.cpp
  cli/tables_command.cpp cli/export_command.cpp cli/coordination_command.cpp)
target_link_libraries(dem PRIVATE dem_app CLI11::CLI11 fmt::fmt pendular_version pendular_options
  pendular_limits pendular_cli)
