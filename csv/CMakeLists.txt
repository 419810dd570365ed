# The CSV reader of every CSV input (csv_reader.hpp documents the dialects it reads).
add_library(pendular_csv src/csv_reader.cpp)
target_include_directories(pendular_csv PUBLIC include)
target_link_libraries(pendular_csv PRIVATE pendular_options)
