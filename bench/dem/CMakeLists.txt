# dem benchmark: M particle-steps/s on dense packings, 1 and 2 threads, dry and wet,
# with the time split. Run by hand: build/bench/dem/dem_bench (see dem/README.md).
add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE dem_app benchmark::benchmark pendular_options)
target_compile_definitions(dem_bench PRIVATE DEM_BENCH_CACHE="${CMAKE_CURRENT_BINARY_DIR}")
# Two variants of a step in alternating blocks (dry/wet, fusion, lane widths, sphere order):
# ratios that hold on a machine whose speed drifts. Uses dem_bench's cached packings.
add_executable(dem_interleaved dem_interleaved.cpp)
target_link_libraries(dem_interleaved PRIVATE dem_app pendular_options)
target_compile_definitions(dem_interleaved PRIVATE DEM_BENCH_CACHE="${CMAKE_CURRENT_BINARY_DIR}")
# The menisci-overlap detection of output steps, µs per call on synthetic bridge sets.
add_executable(menisci_bench menisci_bench.cpp)
target_link_libraries(menisci_bench PRIVATE dem_engine benchmark::benchmark pendular_options)
