# Lookup speed of tables/ on synthetic tables: ./bench/tables/tables_bench
add_executable(tables_bench lookup_bench.cpp)
target_link_libraries(tables_bench PRIVATE tables pendular_options benchmark::benchmark)
# The C++ reference of the Python module's Table.force benchmark (bench/python/bench_pendular.py).
add_executable(force_points_bench force_points_bench.cpp)
target_link_libraries(force_points_bench PRIVATE tables fmt::fmt pendular_options)
