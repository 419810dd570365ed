#include "hdf5_util.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "digest.hpp"
#include "text.hpp"

namespace tables::h5 {

namespace {

herr_t collect_error(unsigned /*n*/, const H5E_error2_t* error, void* data) {
  auto* messages = static_cast<std::vector<std::string>*>(data);
  if (error->desc != nullptr && error->desc[0] != '\0') {
    std::string message = error->desc;
    if (std::find(messages->begin(), messages->end(), message) == messages->end()) {
      messages->push_back(std::move(message));
    }
  }
  return 0;
}

hsize_t element_count(const std::vector<hsize_t>& dims) {
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  return n;
}

std::string shape_text(const std::vector<hsize_t>& dims) {
  std::string text = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) text += fmt::format("{}{}", i ? ", " : "", dims[i]);
  return text + ")";
}

void write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                   hid_t file_type, hid_t memory_type, std::size_t element_size, const void* data,
                   std::string_view path) {
  const int rank = static_cast<int>(dims.size());
  Dataspace space(H5Screate_simple(rank, dims.data(), nullptr), "H5Screate_simple", path);
  // Chunked so that HDF5 can store a Fletcher-32 checksum per chunk: a flipped
  // bit in the data then fails the read instead of giving a wrong table.
  // Chunks of at most 4 MiB, split along the slowest axes first.
  std::vector<hsize_t> chunk = dims;
  for (std::size_t axis = 0; axis < chunk.size(); ++axis) {
    while (element_count(chunk) * element_size > (hsize_t{4} << 20) && chunk[axis] > 1) {
      chunk[axis] = (chunk[axis] + 1) / 2;
    }
  }
  PropertyList dcpl(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", path);
  check(H5Pset_chunk(dcpl.get(), rank, chunk.data()), "H5Pset_chunk", path);
  check(H5Pset_fletcher32(dcpl.get()), "H5Pset_fletcher32", path);
  Dataset dataset(
      H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      "H5Dcreate2", path);
  check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "H5Dwrite",
        path);
  const std::span<const std::byte> bytes(
      static_cast<const std::byte*>(data),
      static_cast<std::size_t>(element_count(dims)) * element_size);
  write_attribute(dataset.get(), detail::kDigestAttribute,
                  std::string_view(detail::digest_text(bytes)), path);
}

void check_shape(hid_t dataset, const std::vector<hsize_t>& expected, std::string_view path) {
  const std::vector<hsize_t> dims = dimensions(dataset, path);
  if (dims != expected) {
    throw std::runtime_error(fmt::format("dataset '{}' has shape {}, expected {}", path,
                                         shape_text(dims), shape_text(expected)));
  }
}

H5T_class_t dataset_class(hid_t dataset, std::string_view path) {
  Datatype type(H5Dget_type(dataset), "H5Dget_type", path);
  return check(H5Tget_class(type.get()), "H5Tget_class", path);
}

const char* class_name(H5T_class_t type_class) {
  switch (type_class) {
    case H5T_INTEGER:
      return "integer";
    case H5T_FLOAT:
      return "floating point";
    case H5T_STRING:
      return "string";
    default:
      return "other";
  }
}

Attribute open_attribute(hid_t loc, const std::string& name, std::string_view path) {
  if (!has_attribute(loc, name, path)) {
    throw std::runtime_error(fmt::format("missing attribute '{}' on '{}'", name, path));
  }
  const std::string where = fmt::format("{}@{}", path, name);
  Attribute attribute(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "H5Aopen", where);
  Dataspace space(H5Aget_space(attribute.get()), "H5Aget_space", where);
  if (check(H5Sget_simple_extent_npoints(space.get()), "H5Sget_simple_extent_npoints", where) !=
      1) {
    throw std::runtime_error(fmt::format("attribute '{}' on '{}' is not a scalar", name, path));
  }
  return attribute;
}

H5T_class_t require_class(hid_t attribute, std::initializer_list<H5T_class_t> allowed,
                          const std::string& name, std::string_view path) {
  const std::string where = fmt::format("{}@{}", path, name);
  Datatype type(H5Aget_type(attribute), "H5Aget_type", where);
  const H5T_class_t type_class = check(H5Tget_class(type.get()), "H5Tget_class", where);
  if (std::find(allowed.begin(), allowed.end(), type_class) == allowed.end()) {
    throw std::runtime_error(fmt::format("attribute '{}' on '{}' has type {}, expected {}", name,
                                         path, class_name(type_class),
                                         class_name(*allowed.begin())));
  }
  return type_class;
}

}  // namespace

void fail(std::string_view call, std::string_view object) {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &messages);
  H5Eclear2(H5E_DEFAULT);
  std::string text = fmt::format("HDF5 {} failed on '{}'", call, object);
  // The innermost entries say what is actually wrong ("truncated file: ...",
  // "data error detected by Fletcher32 checksum"); keep the last three.
  const std::size_t first = messages.size() > 3 ? messages.size() - 3 : 0;
  for (std::size_t i = first; i < messages.size(); ++i) {
    text += (i == first ? ": " : "; ") + messages[i];
  }
  throw std::runtime_error(text);
}

namespace {
void silence_error_stack() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}
}  // namespace

void quiet_shutdown_after_failure() {
  // HDF5 registers its shutdown with atexit when the library starts: started here first (a
  // refusal may come before any HDF5 call), its handler is registered before this one, and
  // handlers run in reverse order, so this one runs first.
  static const bool registered = H5open() >= 0 && std::atexit(silence_error_stack) == 0;
  static_cast<void>(registered);
}

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() {
  H5Eset_auto2(H5E_DEFAULT, function_, data_);
}

std::string join(std::string_view parent, std::string_view name) {
  if (parent.empty() || parent == "/") return fmt::format("/{}", name);
  return fmt::format("{}/{}", parent, name);
}

bool link_exists(hid_t loc, const std::string& name, std::string_view path) {
  return check(H5Lexists(loc, name.c_str(), H5P_DEFAULT), "H5Lexists", path) > 0;
}

Group create_group(hid_t loc, const std::string& name, std::string_view path) {
  return Group(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate2",
               path);
}

bool is_group(hid_t loc, const std::string& name, std::string_view path) {
  const hid_t object = check(H5Oopen(loc, name.c_str(), H5P_DEFAULT), "H5Oopen", path);
  const H5I_type_t type = H5Iget_type(object);
  H5Oclose(object);
  return type == H5I_GROUP;
}

Group open_group(hid_t loc, const std::string& name, std::string_view path) {
  if (!link_exists(loc, name, path) || !is_group(loc, name, path)) {
    throw std::runtime_error(fmt::format("missing group '{}'", path));
  }
  return Group(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), "H5Gopen2", path);
}

Dataset open_dataset(hid_t loc, const std::string& name, std::string_view path) {
  if (!link_exists(loc, name, path)) {
    throw std::runtime_error(fmt::format("missing dataset '{}'", path));
  }
  return Dataset(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "H5Dopen2", path);
}

std::vector<std::string> link_names(hid_t group, std::string_view path) {
  H5G_info_t info;
  check(H5Gget_info(group, &info), "H5Gget_info", path);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size = check(
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT),
        "H5Lget_name_by_idx", path);
    std::string name(static_cast<std::size_t>(size) + 1, '\0');
    check(H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                             H5P_DEFAULT),
          "H5Lget_name_by_idx", path);
    name.resize(static_cast<std::size_t>(size));
    names.push_back(std::move(name));
  }
  return names;
}

void write_doubles(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                   const double* data, std::string_view path) {
  write_dataset(loc, name, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, sizeof(double), data, path);
}

void write_int8(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                const std::int8_t* data, std::string_view path) {
  write_dataset(loc, name, dims, H5T_STD_I8LE, H5T_NATIVE_INT8, 1, data, path);
}

std::vector<hsize_t> dimensions(hid_t dataset, std::string_view path) {
  Dataspace space(H5Dget_space(dataset), "H5Dget_space", path);
  const int rank =
      check(H5Sget_simple_extent_ndims(space.get()), "H5Sget_simple_extent_ndims", path);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), "H5Sget_simple_extent_dims",
        path);
  return dims;
}

std::vector<double> read_doubles(hid_t dataset, const std::vector<hsize_t>& dims,
                                 std::string_view path) {
  const H5T_class_t type_class = dataset_class(dataset, path);
  if (type_class != H5T_FLOAT) {
    throw std::runtime_error(fmt::format("dataset '{}' has type {}, expected floating point", path,
                                         class_name(type_class)));
  }
  check_shape(dataset, dims, path);
  std::vector<double> data(static_cast<std::size_t>(element_count(dims)));
  check(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "H5Dread",
        path);
  return data;
}

std::vector<std::int8_t> read_int8(hid_t dataset, const std::vector<hsize_t>& dims,
                                   std::string_view path) {
  const H5T_class_t type_class = dataset_class(dataset, path);
  if (type_class != H5T_INTEGER) {
    throw std::runtime_error(
        fmt::format("dataset '{}' has type {}, expected integer", path, class_name(type_class)));
  }
  check_shape(dataset, dims, path);
  std::vector<std::int8_t> data(static_cast<std::size_t>(element_count(dims)));
  check(H5Dread(dataset, H5T_NATIVE_INT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "H5Dread",
        path);
  return data;
}

namespace {
void write_scalar_attribute(hid_t loc, const std::string& name, hid_t file_type, hid_t memory_type,
                            const void* value, std::string_view path) {
  const std::string where = fmt::format("{}@{}", path, name);
  Dataspace space(H5Screate(H5S_SCALAR), "H5Screate", where);
  Attribute attribute(
      H5Acreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2",
      where);
  check(H5Awrite(attribute.get(), memory_type, value), "H5Awrite", where);
}

// Fixed-length (not variable-length) strings: they live inside the object
// header, which carries a checksum, whereas variable-length ones live in the
// global heap, which has none (a flipped byte there changes text silently or
// crashes HDF5's reader).
Datatype utf8_string_type(std::size_t length, std::string_view where) {
  Datatype type(H5Tcopy(H5T_C_S1), "H5Tcopy", where);
  check(H5Tset_size(type.get(), length + 1), "H5Tset_size", where);
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "H5Tset_strpad", where);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset", where);
  return type;
}
}  // namespace

void write_attribute(hid_t loc, const std::string& name, double value, std::string_view path) {
  write_scalar_attribute(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, path);
}

void write_attribute(hid_t loc, const std::string& name, std::int64_t value,
                     std::string_view path) {
  write_scalar_attribute(loc, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, path);
}

void write_attribute(hid_t loc, const std::string& name, std::string_view value,
                     std::string_view path) {
  const std::string text(value);  // NUL-terminated copy
  const std::string where = fmt::format("{}@{}", path, name);
  Datatype type = utf8_string_type(text.size(), where);
  write_scalar_attribute(loc, name, type.get(), type.get(), text.c_str(), path);
}

bool has_attribute(hid_t loc, const std::string& name, std::string_view path) {
  return check(H5Aexists(loc, name.c_str()), "H5Aexists", fmt::format("{}@{}", path, name)) > 0;
}

std::vector<std::string> attribute_names(hid_t loc, std::string_view path) {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  hsize_t index = 0;
  check(H5Aiterate2(loc, H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names), "H5Aiterate2", path);
  return names;
}

H5T_class_t attribute_class(hid_t loc, const std::string& name, std::string_view path) {
  Attribute attribute = open_attribute(loc, name, path);
  const std::string where = fmt::format("{}@{}", path, name);
  Datatype type(H5Aget_type(attribute.get()), "H5Aget_type", where);
  return check(H5Tget_class(type.get()), "H5Tget_class", where);
}

double read_double_attribute(hid_t loc, const std::string& name, std::string_view path) {
  Attribute attribute = open_attribute(loc, name, path);
  require_class(attribute.get(), {H5T_FLOAT, H5T_INTEGER}, name, path);
  double value = 0;
  check(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value), "H5Aread",
        fmt::format("{}@{}", path, name));
  return value;
}

std::int64_t read_int_attribute(hid_t loc, const std::string& name, std::string_view path) {
  Attribute attribute = open_attribute(loc, name, path);
  require_class(attribute.get(), {H5T_INTEGER}, name, path);
  std::int64_t value = 0;
  check(H5Aread(attribute.get(), H5T_NATIVE_INT64, &value), "H5Aread",
        fmt::format("{}@{}", path, name));
  return value;
}

std::string read_string_attribute(hid_t loc, const std::string& name, std::string_view path) {
  Attribute attribute = open_attribute(loc, name, path);
  require_class(attribute.get(), {H5T_STRING}, name, path);
  const std::string where = fmt::format("{}@{}", path, name);
  Datatype file_type(H5Aget_type(attribute.get()), "H5Aget_type", where);
  const htri_t variable = check(H5Tis_variable_str(file_type.get()), "H5Tis_variable_str", where);
  if (variable > 0) {
    Datatype memory_type(H5Tcopy(H5T_C_S1), "H5Tcopy", where);
    check(H5Tset_cset(memory_type.get(), H5Tget_cset(file_type.get())), "H5Tset_cset", where);
    check(H5Tset_size(memory_type.get(), H5T_VARIABLE), "H5Tset_size", where);
    char* pointer = nullptr;
    check(H5Aread(attribute.get(), memory_type.get(), &pointer), "H5Aread", where);
    std::string value = pointer != nullptr ? pointer : "";
    H5free_memory(pointer);
    return value;
  }
  // Read the stored bytes as they are (memory type = file type) and strip the padding here:
  // a conversion to a C string of the same size keeps one byte for a NUL, which cuts the last
  // character of a string stored at its exact length (h5py's NULLPAD bytes, SPACEPAD).
  const std::size_t size = H5Tget_size(file_type.get());
  if (size == 0) fail("H5Tget_size", where);
  const H5T_str_t pad = H5Tget_strpad(file_type.get());
  if (pad == H5T_STR_ERROR) fail("H5Tget_strpad", where);
  std::string value(size, '\0');
  check(H5Aread(attribute.get(), file_type.get(), value.data()), "H5Aread", where);
  // NULLTERM and NULLPAD end at the first NUL (if any: some writers fill a NULLTERM string to
  // its full size); SPACEPAD pads with blanks.
  value.resize(std::min(value.find('\0'), value.size()));
  if (pad == H5T_STR_SPACEPAD) value.resize(value.find_last_not_of(' ') + 1);
  return value;
}

}  // namespace tables::h5
