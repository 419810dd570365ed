#pragma once
// Thin RAII layer over the HDF5 C API (private to tables/). Every call whose
// result matters goes through check(), which turns a negative return into a
// std::runtime_error naming the HDF5 call, the object path and the messages of
// the HDF5 error stack.

#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tables::h5 {

/// Throws std::runtime_error("<call> failed on '<object>': <HDF5 error stack>").
[[noreturn]] void fail(std::string_view call, std::string_view object);

/// Returns `result` unless it is negative (HDF5's failure convention).
template <class T>
T check(T result, std::string_view call, std::string_view object) {
  if (result < 0) fail(call, object);
  return result;
}

/// Turns off HDF5's printing of its error stack to stderr for the lifetime of
/// the guard (we report the stack in exceptions instead), restoring it after.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

/// Keeps HDF5's library shutdown at process exit from printing "HDF5: infinite loop closing
/// library" and a line of its interface names. HDF5 1.10 leaks free-list blocks of its metadata
/// cache when an object header fails its checksum (every identifier is closed: the count of
/// open objects is 0), and its shutdown then loops on them and prints that, unless the error
/// stack's automatic printing is off. Call after a refused read: registers (once) an exit
/// handler, run before HDF5's own, that turns the printing off.
void quiet_shutdown_after_failure();

/// Owns one HDF5 id and closes it with `Close`.
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(hid_t id, std::string_view call, std::string_view object) : id_(check(id, call, object)) {}
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  /// Closes now and reports a failure (a file's close flushes: it can fail).
  void close(std::string_view call, std::string_view object) {
    const hid_t id = std::exchange(id_, H5I_INVALID_HID);
    if (id >= 0) check(Close(id), call, object);
  }
  void reset() noexcept {
    if (id_ >= 0) Close(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using File = Handle<H5Fclose>;
using Group = Handle<H5Gclose>;
using Dataset = Handle<H5Dclose>;
using Dataspace = Handle<H5Sclose>;
using Attribute = Handle<H5Aclose>;
using Datatype = Handle<H5Tclose>;
using PropertyList = Handle<H5Pclose>;

/// "/parent/name" (for messages and paths).
std::string join(std::string_view parent, std::string_view name);

// --- Objects. `path` is the object's path in the file, for messages. ---
bool link_exists(hid_t loc, const std::string& name, std::string_view path);
Group create_group(hid_t loc, const std::string& name, std::string_view path);
/// Throws "missing group '<path>'" when absent.
Group open_group(hid_t loc, const std::string& name, std::string_view path);
/// Throws "missing dataset '<path>'" when absent.
Dataset open_dataset(hid_t loc, const std::string& name, std::string_view path);
/// Names of the links directly under `group`, in name order.
std::vector<std::string> link_names(hid_t group, std::string_view path);
bool is_group(hid_t loc, const std::string& name, std::string_view path);

// --- Datasets (row-major, chunked with a Fletcher-32 checksum; writers add the content digest
// attribute xxh3_64, digest.hpp). ---
void write_doubles(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                   const double* data, std::string_view path);
void write_int8(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                const std::int8_t* data, std::string_view path);
std::vector<hsize_t> dimensions(hid_t dataset, std::string_view path);
/// Checks the type class (floating point) and shape, then reads as double.
std::vector<double> read_doubles(hid_t dataset, const std::vector<hsize_t>& dims,
                                 std::string_view path);
/// Checks the type class (integer) and shape, then reads as int8.
std::vector<std::int8_t> read_int8(hid_t dataset, const std::vector<hsize_t>& dims,
                                   std::string_view path);

// --- Attributes (scalar double, int64 or fixed-length UTF-8 string; readers
// also accept other writers' strings: variable-length, or fixed-length with any
// padding, NUL-terminated or not). ---
void write_attribute(hid_t loc, const std::string& name, double value, std::string_view path);
void write_attribute(hid_t loc, const std::string& name, std::int64_t value, std::string_view path);
void write_attribute(hid_t loc, const std::string& name, std::string_view value,
                     std::string_view path);
bool has_attribute(hid_t loc, const std::string& name, std::string_view path);
std::vector<std::string> attribute_names(hid_t loc, std::string_view path);
/// The type class of an attribute (H5T_FLOAT, H5T_INTEGER, H5T_STRING, ...).
H5T_class_t attribute_class(hid_t loc, const std::string& name, std::string_view path);
/// Readers throw "missing attribute '<name>' on '<path>'" or a type mismatch.
double read_double_attribute(hid_t loc, const std::string& name, std::string_view path);
std::int64_t read_int_attribute(hid_t loc, const std::string& name, std::string_view path);
std::string read_string_attribute(hid_t loc, const std::string& name, std::string_view path);

}  // namespace tables::h5
