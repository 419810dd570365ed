# Field list shared by every module (header only, no dependencies).
add_library(tables_fields INTERFACE)
target_include_directories(tables_fields INTERFACE include)

# HDF5 table format and fast interpolation (README.md documents both).
add_library(tables
  src/atomic_file.cpp
  src/axis.cpp
  src/bridge_table.cpp
  src/digest.cpp
  src/field_mask.cpp
  src/gap_cell_check.cpp
  src/hdf5_util.cpp
  src/interpolator.cpp
  src/lookup_status.cpp
  src/self_check.cpp
  src/interpolator_avx2.cpp
  src/interpolator_avx512.cpp
  src/interpolator_sse2.cpp
  src/synthetic.cpp
  src/table_file.cpp
  src/table_set.cpp
)
target_include_directories(tables PUBLIC include PRIVATE src)
target_link_libraries(tables
  PUBLIC tables_fields
  PRIVATE HDF5::HDF5 PkgConfig::XXHASH fmt::fmt pendular_options pendular_version)
# sqrt as one instruction in the lookups (no errno branch); results are unchanged. No implicit
# a*b + c fusion: the kernels write every FMA they use, so that the scalar and SIMD forms of a
# computation (force alone vs all fields, exp of one lane vs of many) give the same bits.
target_compile_options(tables PRIVATE -fno-math-errno -ffp-contract=off)
