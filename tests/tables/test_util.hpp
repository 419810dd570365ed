#pragma once
// Helpers shared by the tables tests: small synthetic tables, a scratch
// directory, raw HDF5 edits that damage files on purpose, and lookup helpers.

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tables/bridge_table.hpp"
#include "tables/interpolator.hpp"
#include "tables/synthetic.hpp"

namespace tables::test {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Grid with n_r × n_s × n_w nodes: r linear on [1, 3], s log-mapped on
/// [0, 100] with offset 0.5 (s = 0 is a node), gap_min = -0.05.
inline TableGrid small_grid(int n_r = 8, int n_s = 10, int n_w = 8, double theta = 0.3) {
  TableGrid grid;
  grid.theta = theta;
  grid.ratio = Axis::linear(1.0, 3.0, n_r);
  grid.suction = Axis::log(0.0, 100.0, n_s, 0.5);
  grid.w = Axis::linear(0.0, 1.0, n_w);
  grid.gap_min = -0.05;
  return grid;
}

/// A per-test scratch directory, removed at the end of the test.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() /
            ("tables_test_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::filesystem::path file(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::vector<char> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// --- Raw HDF5 edits (what a foreign writer or a damaged disk could produce). ---

/// Opens a file read-write with HDF5 error printing off; closes on destruction.
class RawFile {
 public:
  explicit RawFile(const std::filesystem::path& path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    id_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    EXPECT_GE(id_, 0) << "cannot open " << path;
  }
  ~RawFile() {
    if (id_ >= 0) H5Fclose(id_);
  }
  RawFile(const RawFile&) = delete;
  RawFile& operator=(const RawFile&) = delete;
  hid_t id() const { return id_; }

  void remove_link(const std::string& path) {
    EXPECT_GE(H5Ldelete(id_, path.c_str(), H5P_DEFAULT), 0) << path;
  }
  void remove_attribute(const std::string& object, const std::string& name) {
    EXPECT_GE(H5Adelete_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT), 0) << name;
  }
  void set_int_attribute(const std::string& object, const std::string& name, long long value) {
    if (H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
      remove_attribute(object, name);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate_by_name(id_, object.c_str(), name.c_str(), H5T_STD_I64LE, space,
                                         H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(attr, H5T_NATIVE_LLONG, &value), 0);
    H5Aclose(attr);
    H5Sclose(space);
  }
  void set_string_attribute(const std::string& object, const std::string& name,
                            const std::string& value) {
    if (H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
      remove_attribute(object, name);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size() + 1);  // fixed-length, as some writers do
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate_by_name(id_, object.c_str(), name.c_str(), type, space,
                                         H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(attr, type, value.c_str()), 0);
    H5Aclose(attr);
    H5Sclose(space);
    H5Tclose(type);
  }
  /// A fixed-length string attribute of exactly `size` bytes padded as `pad` (h5py writes
  /// np.bytes_ as NULLPAD with size = length, no NUL). `value` may be shorter than `size`.
  void set_fixed_string_attribute(const std::string& object, const std::string& name,
                                  const std::string& value, std::size_t size, H5T_str_t pad) {
    std::string bytes = value;
    bytes.resize(size, pad == H5T_STR_SPACEPAD ? ' ' : '\0');
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, size);
    H5Tset_strpad(type, pad);
    write_string_attribute(object, name, type, bytes.data());
    H5Tclose(type);
  }
  /// A variable-length UTF-8 string attribute (h5py's default for str).
  void set_variable_string_attribute(const std::string& object, const std::string& name,
                                     const std::string& value) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    const char* pointer = value.c_str();
    write_string_attribute(object, name, type, &pointer);
    H5Tclose(type);
  }
  std::vector<double> read_doubles(const std::string& path) {
    const hid_t dset = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    EXPECT_GE(dset, 0) << path;
    const hid_t space = H5Dget_space(dset);
    std::vector<double> data(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    EXPECT_GE(H5Dread(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0);
    H5Sclose(space);
    H5Dclose(dset);
    return data;
  }
  std::vector<hsize_t> dims(const std::string& path) {
    const hid_t dset = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(dset);
    std::vector<hsize_t> d(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    H5Sget_simple_extent_dims(space, d.data(), nullptr);
    H5Sclose(space);
    H5Dclose(dset);
    return d;
  }
  void write_doubles(const std::string& path, const std::vector<double>& data) {
    const hid_t dset = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    EXPECT_GE(H5Dwrite(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0)
        << path;
    H5Dclose(dset);
  }
  void write_int8(const std::string& path, const std::vector<signed char>& data) {
    const hid_t dset = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    EXPECT_GE(H5Dwrite(dset, H5T_NATIVE_SCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0)
        << path;
    H5Dclose(dset);
  }
  /// Replaces a dataset by a contiguous one of another shape or type.
  void replace_dataset(const std::string& path, hid_t file_type, const std::vector<hsize_t>& dims) {
    remove_link(path);
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t dset =
        H5Dcreate2(id_, path.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(dset, 0) << path;
    hsize_t n = 1;
    for (hsize_t d : dims) n *= d;
    std::vector<double> ones(static_cast<std::size_t>(n), 1.0);
    EXPECT_GE(H5Dwrite(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, ones.data()), 0);
    H5Dclose(dset);
    H5Sclose(space);
  }
  /// File offset and size of the first chunk of a chunked dataset.
  std::pair<haddr_t, hsize_t> first_chunk(const std::string& path) {
    const hid_t dset = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    hsize_t offset[3] = {0, 0, 0};
    unsigned filter_mask = 0;
    haddr_t address = 0;
    hsize_t size = 0;
    const hid_t space = H5Dget_space(dset);
    EXPECT_GE(H5Dget_chunk_info(dset, space, 0, offset, &filter_mask, &address, &size), 0);
    H5Sclose(space);
    H5Dclose(dset);
    return {address, size};
  }

 private:
  void write_string_attribute(const std::string& object, const std::string& name, hid_t type,
                              const void* data) {
    if (H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
      remove_attribute(object, name);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate_by_name(id_, object.c_str(), name.c_str(), type, space,
                                         H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(attr, type, data), 0) << name;
    H5Aclose(attr);
    H5Sclose(space);
  }

  hid_t id_ = H5I_INVALID_HID;
};

/// Uniform random (r, s, d) inside a table's range: s uniform in the mapped
/// coordinate, d uniform in w over [w_min, 1] with the exact (synthetic) d_rupt.
struct Sample {
  double r, s, d;
};
inline std::vector<Sample> random_samples(const TableGrid& grid, int count, double w_min = 0.0,
                                          unsigned seed = 12345) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Sample> samples;
  samples.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double r = grid.ratio.min() + unit(rng) * (grid.ratio.max() - grid.ratio.min());
    const double xs = grid.suction.mapped_min() +
                      unit(rng) * (grid.suction.mapped_max() - grid.suction.mapped_min());
    const double s = std::clamp(grid.suction.unmapped(xs), grid.suction.min(), grid.suction.max());
    const double w = w_min + unit(rng) * (1.0 - w_min);
    const double d_rupt = synthetic::rupture_gap(grid.theta, r, s);
    samples.push_back({r, s, d_rupt - w * w * (d_rupt - grid.gap_min)});
  }
  return samples;
}

/// A fresh GapCell's force and status at (pair, d).
inline LookupStatus fresh_cell_force(const Interpolator& interp, const PairPoint& pair, double d,
                                     double& f) {
  GapCell cell;
  return interp.force(pair, cell, d, f);
}

}  // namespace tables::test
