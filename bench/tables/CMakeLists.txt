# Lookup speed of tables/ on synthetic tables: ./bench/tables/tables_bench
add_executable(tables_bench lookup_bench.cpp)
target_link_libraries(tables_bench PRIVATE tables pendular_options benchmark::benchmark)
# The C++ reference of the Python module's Table.force benchmark (bench/python/bench_pendular.py).
add_executable(force_points_bench force_points_bench.cpp)
target_link_libraries(force_points_bench PRIVATE tables fmt::fmt pendular_options)

# Opening a table file and its verification (digests, physics self-check): table_file_bench
add_executable(table_file_bench table_file_bench.cpp)
target_include_directories(table_file_bench PRIVATE ${PROJECT_SOURCE_DIR}/tables/src)
target_link_libraries(table_file_bench PRIVATE tables pendular_options benchmark::benchmark)
