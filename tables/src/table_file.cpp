#include "tables/table_file.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <numbers>
#include <optional>
#include <pendular/version.hpp>
#include <set>
#include <span>
#include <stdexcept>
#include <system_error>

#include "atomic_file.hpp"
#include "digest.hpp"
#include "hdf5_util.hpp"
#include "tables/self_check.hpp"
#include "text.hpp"

namespace tables {

using detail::concat;

namespace {

// Names of the layout (tables/README.md documents them for h5py users).
constexpr const char* kTablePrefix = "theta_";
constexpr std::array<std::string_view, 7> kRootReserved = {
    "schema",     "schema_version", "generator",      "generator_version",
    "git_commit", "created",        "content_digests"};
constexpr std::array<std::string_view, 5> kTableReserved = {"theta", "theta_deg", "gap_min",
                                                            "overlap_factor", "gap_coordinate"};
constexpr const char* kGapCoordinate =
    "w = sqrt((d_rupt - d) / span), d = D/R1; span = d_rupt + depth, depth = -gap_min if "
    "overlap_factor = 0, else g k d_rupt / (g + k d_rupt) with g = -gap_min, k = overlap_factor";
constexpr const char* kStatusCodes =
    "0 ok, 1 solver failure, 2 filling-angle limit, 3 not computed";

bool is_reserved(std::string_view name, std::span<const std::string_view> reserved) {
  return std::find(reserved.begin(), reserved.end(), name) != reserved.end();
}

// Compares each dataset read with the digest stored beside it. Mismatches are reported after
// the structural checks (finish()), so that a file a foreign writer got wrong still gets the
// message that says how.
class DigestCheck {
 public:
  explicit DigestCheck(bool declared) : declared_(declared) {}

  template <class T>
  void verify(hid_t dataset, const std::vector<T>& values, const std::string& where) {
    if (!h5::has_attribute(dataset, detail::kDigestAttribute, where)) {
      if (declared_ && missing_.empty()) missing_ = where;
      ++absent_;
      return;
    }
    const std::string stored = h5::read_string_attribute(dataset, detail::kDigestAttribute, where);
    if (stored == detail::digest_text(std::span<const T>(values))) {
      ++verified_;
    } else if (mismatch_.empty()) {
      mismatch_ = where;
    }
  }

  void finish() const {
    if (!mismatch_.empty()) {
      throw std::runtime_error(concat(
          "dataset '", mismatch_, "' does not match its content digest (", detail::kDigestAttribute,
          "): the data were corrupted or modified after generation"));
    }
    if (!missing_.empty()) {
      throw std::runtime_error(concat("dataset '", missing_, "' has no content digest (",
                                      detail::kDigestAttribute,
                                      ") although the file declares one for every dataset"));
    }
  }
  int verified() const { return verified_; }
  int absent() const { return absent_; }

 private:
  bool declared_;
  int verified_ = 0;
  int absent_ = 0;
  std::string mismatch_;
  std::string missing_;
};

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm parts{};
  gmtime_r(&now, &parts);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &parts);
  return text;
}

void check_attribute_names(const Attributes& attributes, std::span<const std::string_view> reserved,
                           std::string_view where) {
  for (const auto& [name, value] : attributes) {
    if (name.empty() || is_reserved(name, reserved)) {
      throw std::invalid_argument(
          concat("attribute name '", name, "' on ", where, " is empty or reserved by the schema"));
    }
  }
}

void write_attributes(hid_t loc, const Attributes& attributes, std::string_view path) {
  for (const auto& [name, value] : attributes) {
    if (const double* number = std::get_if<double>(&value)) {
      h5::write_attribute(loc, name, *number, path);
    } else {
      h5::write_attribute(loc, name, std::string_view(std::get<std::string>(value)), path);
    }
  }
}

Attributes read_attributes(hid_t loc, std::span<const std::string_view> reserved,
                           std::string_view path) {
  Attributes attributes;
  for (const std::string& name : h5::attribute_names(loc, path)) {
    if (is_reserved(name, reserved)) continue;
    const H5T_class_t type_class = h5::attribute_class(loc, name, path);
    if (type_class == H5T_STRING) {
      attributes.emplace(name, h5::read_string_attribute(loc, name, path));
    } else if (type_class == H5T_FLOAT || type_class == H5T_INTEGER) {
      attributes.emplace(name, h5::read_double_attribute(loc, name, path));
    } else {
      throw std::runtime_error(
          concat("attribute '", name, "' on '", path, "' is neither a number nor a string"));
    }
  }
  return attributes;
}

void write_axis(hid_t group, const std::string& name, const Axis& axis, std::string_view units,
                std::string_view path) {
  const std::string where = h5::join(path, name);
  h5::write_doubles(group, name, {static_cast<hsize_t>(axis.size())}, axis.values().data(), where);
  h5::Dataset dataset = h5::open_dataset(group, name, where);
  h5::write_attribute(dataset.get(), "mapping", to_string(axis.mapping()), where);
  h5::write_attribute(dataset.get(), "offset", axis.offset(), where);
  h5::write_attribute(dataset.get(), "units", units, where);
  h5::write_attribute(dataset.get(), "description",
                      std::string_view(axis.mapping() == AxisMapping::kLog
                                           ? "nodes uniform in x = ln(value + offset)"
                                           : "nodes uniform in value"),
                      where);
}

Axis read_axis(hid_t group, const std::string& name, std::string_view path, DigestCheck& digests) {
  const std::string where = h5::join(path, name);
  h5::Dataset dataset = h5::open_dataset(group, name, where);
  const std::vector<hsize_t> dims = h5::dimensions(dataset.get(), where);
  if (dims.size() != 1) {
    throw std::runtime_error(concat("axis dataset '", where, "' must be one-dimensional"));
  }
  std::vector<double> nodes = h5::read_doubles(dataset.get(), dims, where);
  digests.verify(dataset.get(), nodes, where);
  const std::string mapping_text = h5::read_string_attribute(dataset.get(), "mapping", where);
  const std::optional<AxisMapping> mapping = axis_mapping_from_string(mapping_text);
  if (!mapping) {
    throw std::runtime_error(concat("axis '", where, "' has unknown mapping '", mapping_text,
                                    "' (expected linear or log)"));
  }
  const double offset = h5::read_double_attribute(dataset.get(), "offset", where);
  return Axis::from_nodes(where, *mapping, offset, std::move(nodes));
}

void write_table(hid_t file, const std::string& name, const BridgeTable& table) {
  const std::string path = "/" + name;
  h5::Group group = h5::create_group(file, name, path);
  const hid_t g = group.get();
  h5::write_attribute(g, "theta", table.theta(), path);
  h5::write_attribute(g, "theta_deg", table.theta() * 180 / std::numbers::pi, path);
  h5::write_attribute(g, "gap_min", table.gap_min(), path);
  h5::write_attribute(g, "overlap_factor", table.overlap_factor(), path);
  h5::write_attribute(g, "gap_coordinate", std::string_view(kGapCoordinate), path);
  write_attributes(g, table.attributes(), path);

  write_axis(g, "ratio", table.ratio_axis(), "R2/R1", path);
  write_axis(g, "suction", table.suction_axis(), "u_c R1/gamma", path);
  write_axis(g, "w", table.w_axis(), "1", path);

  const auto n_r = static_cast<hsize_t>(table.ratio_size());
  const auto n_s = static_cast<hsize_t>(table.suction_size());
  const auto n_w = static_cast<hsize_t>(table.w_size());
  {
    const std::string where = path + "/rupture_surface";
    h5::write_doubles(g, "rupture_surface", {n_r, n_s}, table.rupture_surface().data(), where);
    h5::Dataset dataset = h5::open_dataset(g, "rupture_surface", where);
    h5::write_attribute(dataset.get(), "normalisation", std::string_view("D/R1"), where);
    h5::write_attribute(dataset.get(), "description",
                        std::string_view("rupture gap d_rupt(r, s); NaN where its search failed"),
                        where);
  }
  {
    const std::string where = path + "/status";
    static_assert(sizeof(NodeStatus) == sizeof(std::int8_t));
    std::vector<std::int8_t> codes(table.node_count());
    std::transform(table.statuses().begin(), table.statuses().end(), codes.begin(),
                   [](NodeStatus s) { return static_cast<std::int8_t>(s); });
    h5::write_int8(g, "status", {n_r, n_s, n_w}, codes.data(), where);
    h5::Dataset dataset = h5::open_dataset(g, "status", where);
    h5::write_attribute(dataset.get(), "codes", std::string_view(kStatusCodes), where);
  }
  h5::Group quantities = h5::create_group(g, "quantities", path + "/quantities");
  std::vector<double> buffer(table.node_count());
  for (const QuantityInfo& q : kQuantities) {
    const std::string field(q.name);
    const std::string where = h5::join(path + "/quantities", field);
    std::transform(table.nodes().begin(), table.nodes().end(), buffer.begin(),
                   [&q](const BridgeQuantities& node) { return node.*q.member; });
    h5::write_doubles(quantities.get(), field, {n_r, n_s, n_w}, buffer.data(), where);
    h5::Dataset dataset = h5::open_dataset(quantities.get(), field, where);
    h5::write_attribute(dataset.get(), "normalisation", q.normalisation, where);
  }
}

BridgeTable read_table(hid_t file, const std::string& name, DigestCheck& digests) {
  const std::string path = "/" + name;
  h5::Group group = h5::open_group(file, name, path);
  const hid_t g = group.get();
  TableGrid grid;
  grid.theta = h5::read_double_attribute(g, "theta", path);
  grid.gap_min = h5::read_double_attribute(g, "gap_min", path);
  grid.overlap_factor = h5::read_double_attribute(g, "overlap_factor", path);
  grid.ratio = read_axis(g, "ratio", path, digests);
  grid.suction = read_axis(g, "suction", path, digests);
  grid.w = read_axis(g, "w", path, digests);
  try {
    grid.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(concat("group '", path, "': ", e.what()));
  }
  const auto n_r = static_cast<hsize_t>(grid.ratio.size());
  const auto n_s = static_cast<hsize_t>(grid.suction.size());
  const auto n_w = static_cast<hsize_t>(grid.w.size());

  std::vector<double> rupture;
  {
    const std::string where = path + "/rupture_surface";
    h5::Dataset dataset = h5::open_dataset(g, "rupture_surface", where);
    rupture = h5::read_doubles(dataset.get(), {n_r, n_s}, where);
    digests.verify(dataset.get(), rupture, where);
  }
  std::vector<NodeStatus> status;
  {
    const std::string where = path + "/status";
    h5::Dataset dataset = h5::open_dataset(g, "status", where);
    const std::vector<std::int8_t> codes = h5::read_int8(dataset.get(), {n_r, n_s, n_w}, where);
    digests.verify(dataset.get(), codes, where);
    status.resize(codes.size());
    std::transform(codes.begin(), codes.end(), status.begin(),
                   [](std::int8_t c) { return static_cast<NodeStatus>(c); });
  }
  std::vector<BridgeQuantities> nodes(static_cast<std::size_t>(n_r * n_s * n_w));
  h5::Group quantities = h5::open_group(g, "quantities", path + "/quantities");
  for (const QuantityInfo& q : kQuantities) {
    const std::string field(q.name);
    const std::string where = h5::join(path + "/quantities", field);
    h5::Dataset dataset = h5::open_dataset(quantities.get(), field, where);
    const std::vector<double> values = h5::read_doubles(dataset.get(), {n_r, n_s, n_w}, where);
    digests.verify(dataset.get(), values, where);
    for (std::size_t i = 0; i < nodes.size(); ++i) nodes[i].*q.member = values[i];
  }
  Attributes attributes = read_attributes(g, kTableReserved, path);
  try {
    return BridgeTable::assemble(std::move(grid), std::move(rupture), std::move(status),
                                 std::move(nodes), std::move(attributes));
  } catch (const std::exception& e) {
    throw std::runtime_error(concat("group '", path, "': ", e.what()));
  }
}

std::string read_optional_string(hid_t loc, const std::string& name) {
  return h5::has_attribute(loc, name, "/") ? h5::read_string_attribute(loc, name, "/") : "";
}

}  // namespace

std::string table_group_name(double theta) {
  char text[64];
  std::snprintf(text, sizeof text, "%s%.4fdeg", kTablePrefix, theta * 180 / std::numbers::pi);
  return text;
}

namespace {

void validate_for_writing(const TableSet& set) {
  if (set.empty()) throw std::invalid_argument("write_table_file: the table set is empty");
  check_attribute_names(set.attributes, kRootReserved, "the file root");
  std::set<std::string> names;
  for (const BridgeTable& table : set.tables()) {
    check_attribute_names(table.attributes(), kTableReserved, "a table group");
    if (!names.insert(table_group_name(table.theta())).second) {
      throw std::invalid_argument(concat("two tables map to the group name '",
                                         table_group_name(table.theta()),
                                         "' (contact angles closer than 1e-4 deg)"));
    }
    table.validate();
  }
}

// Keeps the core driver's buffer when HDF5 frees it at H5Fclose: the complete file, after the
// library's own close (which clears the superblock's open-for-write flags and updates its
// checksum; H5Fget_file_image on an open file clears the flags without the checksum).
struct ImageCapture {
  std::size_t allocated = 0;
  std::vector<std::byte> image;
  bool failed = false;
};

extern "C" {
static void* image_malloc(std::size_t size, H5FD_file_image_op_t, void* udata) {
  static_cast<ImageCapture*>(udata)->allocated = size;
  return std::malloc(size);
}
static void* image_memcpy(void* dest, const void* src, std::size_t size, H5FD_file_image_op_t,
                          void*) {
  return std::memcpy(dest, src, size);
}
static void* image_realloc(void* ptr, std::size_t size, H5FD_file_image_op_t, void* udata) {
  void* grown = std::realloc(ptr, size);
  if (grown != nullptr) static_cast<ImageCapture*>(udata)->allocated = size;
  return grown;
}
static herr_t image_free(void* ptr, H5FD_file_image_op_t op, void* udata) {
  auto* capture = static_cast<ImageCapture*>(udata);
  if (op == H5FD_FILE_IMAGE_OP_FILE_CLOSE && ptr != nullptr) {
    try {  // no C++ exception may cross into HDF5
      const auto* bytes = static_cast<const std::byte*>(ptr);
      capture->image.assign(bytes, bytes + capture->allocated);
    } catch (...) {
      capture->failed = true;
    }
  }
  std::free(ptr);
  return 0;
}
static void* udata_copy(void* udata) {
  return udata;
}
static herr_t udata_free(void*) {
  return 0;
}
}

// The whole file, built in memory by HDF5's core driver. The bytes reach the disk through
// detail::replace_file alone: a full disk or an I/O error is then an ordinary write error, and
// HDF5 never holds a file whose flush failed (which it retries, and crashes on, at exit).
std::vector<std::byte> file_image(const TableSet& set, const std::string& name) {
  const h5::QuietErrors quiet;
  ImageCapture capture;
  {
    h5::PropertyList fapl(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate", name);
    // The 1.10 object format checksums the superblock, every object header
    // and every chunk index (1.8 leaves chunk B-tree keys unprotected: a
    // flipped bit there silently moves or unfilters data). With the
    // Fletcher-32 data checksums, a corrupted file fails to read instead of
    // giving wrong numbers. Readable by HDF5 >= 1.10 (any current h5py).
    h5::check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_LATEST),
              "H5Pset_libver_bounds", name);
    h5::check(H5Pset_fapl_core(fapl.get(), std::size_t{1} << 20, false), "H5Pset_fapl_core", name);
    H5FD_file_image_callbacks_t callbacks = {image_malloc, image_memcpy, image_realloc, image_free,
                                             udata_copy,   udata_free,   &capture};
    h5::check(H5Pset_file_image_callbacks(fapl.get(), &callbacks), "H5Pset_file_image_callbacks",
              name);
    h5::File file(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "H5Fcreate",
                  name);
    const hid_t root = file.get();
    const Provenance& p = set.provenance;
    h5::write_attribute(root, "schema", kSchemaName, "/");
    h5::write_attribute(root, "schema_version", std::int64_t{kSchemaVersion}, "/");
    h5::write_attribute(root, "generator", std::string_view(p.generator), "/");
    h5::write_attribute(
        root, "generator_version",
        std::string_view(p.generator_version.empty() ? pendular::kVersion : p.generator_version),
        "/");
    h5::write_attribute(
        root, "git_commit",
        std::string_view(p.git_commit.empty() ? pendular::kGitCommit : p.git_commit), "/");
    h5::write_attribute(root, "created",
                        std::string_view(p.created.empty() ? utc_now() : p.created), "/");
    h5::write_attribute(root, detail::kDigestsAttribute, detail::kDigestAlgorithm, "/");
    write_attributes(root, set.attributes, "/");
    for (const BridgeTable& table : set.tables())
      write_table(root, table_group_name(table.theta()), table);
    h5::check(H5Fflush(root, H5F_SCOPE_GLOBAL), "H5Fflush", name);
    file.close("H5Fclose", name);
  }
  if (capture.failed) {
    throw std::runtime_error(
        concat("could not keep the in-memory image of '", name, "' (out of memory)"));
  }
  // The driver's buffer is rounded up to its increment: the file ends at the end-of-file
  // address of the superblock (version 2 or 3 with 8-byte addresses, as H5F_LIBVER_V110 writes:
  // signature, 4 bytes of versions, sizes and flags, then base, extension and end-of-file
  // addresses, little-endian).
  std::vector<std::byte>& image = capture.image;
  if (image.size() < 48 || !(image[8] == std::byte{2} || image[8] == std::byte{3}) ||
      image[9] != std::byte{8}) {
    throw std::runtime_error(concat("unexpected superblock in the image of '", name, "'"));
  }
  std::uint64_t end = 0;
  for (int i = 7; i >= 0; --i) end = end << 8 | static_cast<std::uint64_t>(image[28 + i]);
  if (end < 48 || end > image.size()) {
    throw std::runtime_error(
        concat("the image of '", name, "' ends at ", end, ", beyond its ", image.size(), " bytes"));
  }
  image.resize(static_cast<std::size_t>(end));
  return std::move(image);
}

void write_locked(const std::filesystem::path& path, const TableSet& set) {
  try {
    const std::vector<std::byte> image = file_image(set, path.string() + " (in memory)");
    detail::replace_file(path, image);
  } catch (const std::exception& e) {
    throw std::runtime_error(
        concat("cannot write bridge table file '", path.string(), "': ", e.what()));
  }
}

}  // namespace

void write_table_file(const std::filesystem::path& path, const TableSet& set,
                      const TableFileMessages& say) {
  validate_for_writing(set);
  std::optional<detail::WriterLock> lock;
  try {
    lock.emplace(path, [&](long pid) {
      if (say) say(waiting_message(path, pid));
    });
  } catch (const std::exception& e) {
    throw std::runtime_error(
        concat("cannot write bridge table file '", path.string(), "': ", e.what()));
  }
  write_locked(path, set);
}

std::string waiting_message(const std::filesystem::path& path, long pid) {
  return concat("waiting for ", pid > 0 ? concat("process ", pid) : std::string("another process"),
                ", which is writing ", path.string(), " (lock ", detail::lock_path(path).string(),
                ")");
}

TableSet read_or_generate_table_file(const std::filesystem::path& path,
                                     const std::function<TableSet()>& generate,
                                     const TableFileMessages& say, TableFileCheck* check,
                                     bool* generated) {
  if (generated != nullptr) *generated = false;
  std::error_code error;
  if (std::filesystem::exists(path, error)) return read_table_file(path, check);
  bool waited = false;
  std::optional<detail::WriterLock> lock;
  try {
    lock.emplace(path, [&](long pid) {
      waited = true;
      if (say) say(waiting_message(path, pid));
    });
  } catch (const std::exception& e) {
    throw std::runtime_error(
        concat("cannot write bridge table file '", path.string(), "': ", e.what()));
  }
  if (std::filesystem::exists(path, error)) {
    if (say) {
      say(concat("using ", path.string(),
                 waited ? ", written by the process waited for"
                        : ", written by another process meanwhile"));
    }
    lock.reset();
    return read_table_file(path, check);
  }
  TableSet set = generate();
  validate_for_writing(set);
  write_locked(path, set);
  lock.reset();
  if (generated != nullptr) *generated = true;
  // Read back: what later runs will read, checked the same way.
  return read_table_file(path, check);
}

TableSet read_table_file(const std::filesystem::path& path, TableFileCheck* check) {
  const std::string file_text = path.string();
  try {
    // HDF5 would say no more than "unable to open file" for all of these.
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(path, error);
    if (status.type() == std::filesystem::file_type::not_found) {
      throw std::runtime_error("no such file");
    }
    if (error) throw std::runtime_error(error.message());  // e.g. permission denied
    if (std::filesystem::is_directory(status)) {
      throw std::runtime_error("is a directory, not a table file");
    }
    if (!std::filesystem::is_regular_file(status)) {
      throw std::runtime_error("not a regular file (a device, FIFO or socket), not a table file");
    }
    if (detail::is_partial_name(path)) {
      throw std::runtime_error(
          "is the temporary file of a table generation that did not finish (its writer was "
          "killed, failed, or is still running), not a table: delete it, or generate the table "
          "again");
    }
    const h5::QuietErrors quiet;
    if (H5Fis_hdf5(file_text.c_str()) <= 0) {
      throw std::runtime_error("not an HDF5 file (no HDF5 signature: corrupted or another format)");
    }
    h5::PropertyList fapl(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate", file_text);
    // Closing the file closes whatever HDF5 may still hold open inside it after
    // a failed read of a damaged file, so nothing lingers until exit.
    h5::check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "H5Pset_fclose_degree",
              file_text);
    h5::File file;
    try {
      file = h5::File(H5Fopen(file_text.c_str(), H5F_ACC_RDONLY, fapl.get()), "H5Fopen", file_text);
    } catch (const std::runtime_error& e) {
      // HDF5 marks a file open for writing in its superblock; a writer that died leaves the mark.
      if (std::string_view(e.what()).find("already open for write") == std::string_view::npos)
        throw;
      throw std::runtime_error(
          "was left marked as open for writing by an HDF5 writer: an unfinished or abandoned "
          "table generation (or a file another process is writing), not a complete table");
    }
    const hid_t root = file.get();
    if (!h5::has_attribute(root, "schema", "/")) {
      throw std::runtime_error("missing attribute 'schema' on '/': not a pendular bridge table");
    }
    const std::string schema = h5::read_string_attribute(root, "schema", "/");
    if (schema != kSchemaName) {
      throw std::runtime_error(concat("schema is '", schema, "', expected '", kSchemaName, "'"));
    }
    const std::int64_t version = h5::read_int_attribute(root, "schema_version", "/");
    if (version != kSchemaVersion) {
      throw std::runtime_error(concat("schema version ", version, " is not supported (this build ",
                                      version > kSchemaVersion ? "is older; it " : "",
                                      "reads version ", kSchemaVersion, ")"));
    }
    TableFileCheck report;
    TableSet set;
    set.provenance.generator = read_optional_string(root, "generator");
    set.provenance.generator_version = read_optional_string(root, "generator_version");
    set.provenance.git_commit = read_optional_string(root, "git_commit");
    set.provenance.created = read_optional_string(root, "created");
    set.attributes = read_attributes(root, kRootReserved, "/");
    DigestCheck digests(h5::has_attribute(root, detail::kDigestsAttribute, "/"));
    for (const std::string& name : h5::link_names(root, "/")) {
      if (name.rfind(kTablePrefix, 0) != 0) continue;
      BridgeTable table = read_table(root, name, digests);
      if (set.find(table.theta(), 1e-12) != nullptr) {
        throw std::runtime_error(concat("two groups hold theta = ", table.theta(), " rad"));
      }
      set.add(std::move(table));
    }
    if (set.empty()) {
      throw std::runtime_error(concat("no table group '", kTablePrefix, "*' in the file"));
    }
    file.close("H5Fclose", file_text);
    digests.finish();
    report.datasets_verified = digests.verified();
    if (digests.verified() == 0) {
      report.notes.push_back(
          "the file has no content digests (written by an older version): its data are "
          "checked by HDF5's Fletcher-32 checksums and the physics self-check only");
    }
    for (const BridgeTable& table : set.tables()) {
      const std::string group = concat("/", table_group_name(table.theta()));
      const auto synthetic = table.attributes().find(kSyntheticAttribute);
      if (synthetic != table.attributes().end()) {
        report.notes.push_back(concat("group '", group, "' is a synthetic stand-in (attribute ",
                                      kSyntheticAttribute,
                                      "), not bridges: no physics self-check"));
        continue;
      }
      const SelfCheck physics = self_check(table);
      report.nodes_self_checked += physics.nodes;
      report.identity_max = std::max(report.identity_max, physics.identity);
      report.contact_force_max = std::max(report.contact_force_max, physics.contact_force);
      if (!physics.passed()) {
        char tolerance[32];
        std::snprintf(tolerance, sizeof tolerance, "%.3g", physics.tolerance);
        throw std::runtime_error(concat(
            "group '", group, "' fails the physics self-check: ", physics.worst,
            " is above the tolerance ", tolerance,
            " that the solver's bridges meet: the table's values are not those of bridges (a "
            "corrupted or altered file)"));
      }
    }
    if (check != nullptr) *check = std::move(report);
    return set;
  } catch (const std::exception& e) {
    h5::quiet_shutdown_after_failure();
    throw std::runtime_error(concat("cannot read bridge table file '", file_text, "': ", e.what()));
  }
}

}  // namespace tables
