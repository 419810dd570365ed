// HDF5 round trip and the clear errors of damaged or foreign files.

#include "tables/table_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <pendular/version.hpp>

#include "tables/synthetic.hpp"
#include "test_util.hpp"

namespace tables {
namespace {

using testing::AllOf;
using testing::HasSubstr;
using testing::StartsWith;
using testing::ThrowsMessage;

using test::RawFile;
using test::ScratchDir;

// θ = 0.3 rad is written as this group.
std::string group() {
  return "/theta_17.1887deg";
}

TableSet sample_set() {
  TableSet set;
  BridgeTable a = synthetic::make_table(test::small_grid(6, 7, 5, 0.3));
  a.attributes()["solver.rel_tol"] = 1e-12;
  a.attributes()["solver.method"] = std::string("CVODES BDF");
  // A failed node and a failed column hold NaN: both must survive bit-exactly.
  a.node_quantities(2, 3, 1).force = std::numeric_limits<double>::quiet_NaN();
  a.set_node_status(2, 3, 1, NodeStatus::kFillingAngleLimit);
  a.set_column_failed(4, 5);
  set.add(std::move(a));
  set.add(synthetic::make_table(test::small_grid(5, 4, 6, 0.9)));
  set.provenance = {"bridgegen table", "9.9.9", "abcdef123456", "2024-01-02T03:04:05Z"};
  set.attributes["command"] = std::string("bridgegen table --theta 17.19,51.57");
  set.attributes["resolution_factor"] = 2.0;
  return set;
}

TEST(TableFile, RoundTripIsBitExact) {
  const ScratchDir dir;
  const TableSet set = sample_set();
  write_table_file(dir.file("t.h5"), set);
  const TableSet back = read_table_file(dir.file("t.h5"));
  EXPECT_TRUE(back == set);  // tables (bit-exact, NaN included), provenance, attributes
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(std::isnan(back.tables()[0].node_quantities(2, 3, 1).force));
  EXPECT_EQ(back.tables()[0].failed_node_count(), set.tables()[0].failed_node_count());
  EXPECT_FALSE(std::filesystem::exists(dir.file("t.h5.partial")));
}

TEST(TableFile, FillsProvenanceFromTheBuild) {
  const ScratchDir dir;
  TableSet set = sample_set();
  set.provenance = {};
  write_table_file(dir.file("t.h5"), set);
  const TableSet back = read_table_file(dir.file("t.h5"));
  EXPECT_EQ(back.provenance.generator_version, pendular::kVersion);
  EXPECT_EQ(back.provenance.git_commit, pendular::kGitCommit);
  // "YYYY-MM-DDThh:mm:ssZ"
  const std::string& created = back.provenance.created;
  const std::string shape = "dddd-dd-ddTdd:dd:ddZ";
  ASSERT_EQ(created.size(), shape.size()) << created;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (shape[i] == 'd') {
      EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(created[i]))) << created;
    } else {
      EXPECT_EQ(created[i], shape[i]) << created;
    }
  }
}

// What tables/README.md promises an h5py user, checked with the raw C API.
TEST(TableFile, LayoutIsReadableWithoutOurCode) {
  const ScratchDir dir;
  const TableSet set = sample_set();
  write_table_file(dir.file("t.h5"), set);
  const BridgeTable& table = set.tables()[0];
  RawFile raw(dir.file("t.h5"));
  EXPECT_EQ(raw.dims(group() + "/quantities/force"), (std::vector<hsize_t>{6, 7, 5}));
  EXPECT_EQ(raw.dims(group() + "/rupture_surface"), (std::vector<hsize_t>{6, 7}));
  EXPECT_EQ(raw.dims(group() + "/status"), (std::vector<hsize_t>{6, 7, 5}));
  EXPECT_EQ(raw.read_doubles(group() + "/suction"), table.suction_axis().values());
  const std::vector<double> force = raw.read_doubles(group() + "/quantities/force");
  const std::vector<double> rupture = raw.read_doubles(group() + "/rupture_surface");
  const std::vector<double> w = raw.read_doubles(group() + "/w");
  // force[i_r, i_s, i_w] in C order; the gap of a node from the documented formula.
  EXPECT_EQ(force[(1 * 7 + 2) * 5 + 3], table.node_quantities(1, 2, 3).force);
  const double d_rupt = rupture[1 * 7 + 2];
  EXPECT_NEAR(d_rupt - w[3] * w[3] * (d_rupt + 0.05), table.gap_at(1, 2, 3), 1e-15);
  for (const QuantityInfo& q : kQuantities) {
    const std::string path = group() + "/quantities/" + std::string(q.name);
    EXPECT_GT(H5Aexists_by_name(raw.id(), path.c_str(), "normalisation", H5P_DEFAULT), 0) << path;
  }
  for (const char* name : {"theta", "theta_deg", "gap_min", "gap_coordinate", "solver.rel_tol"}) {
    EXPECT_GT(H5Aexists_by_name(raw.id(), group().c_str(), name, H5P_DEFAULT), 0) << name;
  }
  for (const char* name : {"schema", "schema_version", "generator", "generator_version",
                           "git_commit", "created", "command"}) {
    EXPECT_GT(H5Aexists_by_name(raw.id(), "/", name, H5P_DEFAULT), 0) << name;
  }
}

// Strings as other writers store them (h5py: np.bytes_ as fixed-length NULLPAD of exactly the
// text's length, str as variable-length UTF-8) read back whole, padding removed; exact-size
// ones keep their last character.
TEST(TableFile, ReadsStringsOfOtherWriters) {
  const ScratchDir dir;
  const auto path = dir.file("t.h5");
  write_table_file(path, sample_set());
  {
    RawFile raw(path);
    raw.set_fixed_string_attribute("/", "generator", "h5py fixed", 10, H5T_STR_NULLPAD);
    raw.set_variable_string_attribute("/", "command", "h5py variable-length");
    raw.set_fixed_string_attribute("/", "null_padded", "padded", 12, H5T_STR_NULLPAD);
    raw.set_fixed_string_attribute("/", "space_padded", "spaced", 12, H5T_STR_SPACEPAD);
    raw.set_fixed_string_attribute("/", "space_exact", "exact", 5, H5T_STR_SPACEPAD);
    // NULLTERM without room for the NUL: out of the format's rules, but written by some tools.
    raw.set_fixed_string_attribute("/", "null_term_full", "full", 4, H5T_STR_NULLTERM);
    raw.set_fixed_string_attribute("/", "null_term", "short", 9, H5T_STR_NULLTERM);
    raw.set_fixed_string_attribute(group(), "solver.method", "CVODES BDF", 10, H5T_STR_NULLPAD);
  }
  const TableSet set = read_table_file(path);
  EXPECT_EQ(set.provenance.generator, "h5py fixed");
  const Attributes expected = {{"command", std::string("h5py variable-length")},
                               {"null_padded", std::string("padded")},
                               {"space_padded", std::string("spaced")},
                               {"space_exact", std::string("exact")},
                               {"null_term_full", std::string("full")},
                               {"null_term", std::string("short")},
                               {"resolution_factor", 2.0}};
  EXPECT_EQ(set.attributes, expected);
  EXPECT_EQ(set.tables()[0].attributes().at("solver.method"),
            AttributeValue(std::string("CVODES BDF")));
}

// The schema name and an axis mapping, compared as text, from the same writers.
TEST(TableFile, ReadsSchemaAndMappingOfOtherWriters) {
  const ScratchDir dir;
  const auto path = dir.file("t.h5");
  const TableSet set = sample_set();
  write_table_file(path, set);
  {
    RawFile raw(path);
    raw.set_fixed_string_attribute("/", "schema", std::string(kSchemaName), kSchemaName.size(),
                                   H5T_STR_NULLPAD);
    raw.set_variable_string_attribute(group() + "/ratio", "mapping", "linear");
    raw.set_fixed_string_attribute(group() + "/suction", "mapping", "log", 3, H5T_STR_NULLPAD);
  }
  const TableSet back = read_table_file(path);
  EXPECT_TRUE(back.tables() == set.tables());
}

TEST(TableFile, WriteRejectsBadInput) {
  const ScratchDir dir;
  TableSet set = sample_set();
  EXPECT_THROW(write_table_file(dir.file("t.h5"), TableSet{}), std::invalid_argument);
  set.attributes["schema_version"] = 3.0;
  EXPECT_THROW(write_table_file(dir.file("t.h5"), set), std::invalid_argument);
  set = sample_set();
  set.tables()[1].node_quantities(0, 0, 0).volume = std::nan("");  // ok node, not finite
  EXPECT_THROW(write_table_file(dir.file("t.h5"), set), std::runtime_error);
  EXPECT_THAT([&] { write_table_file(dir.file("no/such/dir/t.h5"), sample_set()); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("No such file or directory"), HasSubstr("no/such/dir/t.h5"))));
}

// --- Damaged and foreign files: each case edits a good file, then expects a
// std::runtime_error that starts with the path and says what is wrong. ---

struct BadFileCase {
  std::string name;
  std::function<void(const std::filesystem::path&)> damage;
  std::string expected;  // substring of the message
};

void PrintTo(const BadFileCase& c, std::ostream* os) {
  *os << c.name;
}

class BadFile : public ::testing::TestWithParam<BadFileCase> {};

TEST_P(BadFile, GivesClearError) {
  const ScratchDir dir;
  const auto path = dir.file("t.h5");
  write_table_file(path, sample_set());
  GetParam().damage(path);
  EXPECT_THAT([&] { read_table_file(path); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(StartsWith("cannot read bridge table file '" + path.string() + "'"),
                        HasSubstr(GetParam().expected))));
}

void truncate_to(const std::filesystem::path& path, double fraction) {
  std::vector<char> bytes = test::read_bytes(path);
  bytes.resize(static_cast<std::size_t>(fraction * static_cast<double>(bytes.size())));
  test::write_bytes(path, bytes);
}

std::vector<BadFileCase> bad_file_cases() {
  using P = const std::filesystem::path&;
  return {
      {"Missing", [](P p) { std::filesystem::remove(p); }, "no such file"},
      // Neither is "no such file".
      {"Directory",
       [](P p) {
         std::filesystem::remove(p);
         std::filesystem::create_directory(p);
       },
       "is a directory, not a table file"},
      {"Fifo",
       [](P p) {
         std::filesystem::remove(p);
         ASSERT_EQ(mkfifo(p.c_str(), 0600), 0);
       },
       "not a regular file"},
      {"NotHdf5",
       [](P p) {
         test::write_bytes(p, {'f', 'o', 'r', 'c', 'e', '\n'});
       },
       "not an HDF5 file"},
      {"TruncatedToHalf", [](P p) { truncate_to(p, 0.5); }, "truncated"},
      {"TruncatedNearEnd", [](P p) { truncate_to(p, 0.98); }, "truncated"},
      {"TruncatedToHeader", [](P p) { truncate_to(p, 0.002); }, "HDF5"},
      {"CorruptedSuperblock",
       [](P p) {
         std::vector<char> bytes = test::read_bytes(p);
         bytes[20] = static_cast<char>(bytes[20] ^ 0x5a);
         test::write_bytes(p, bytes);
       },
       "HDF5"},
      {"CorruptedForceData",
       [](P p) {
         std::pair<haddr_t, hsize_t> chunk;
         {
           RawFile raw(p);
           chunk = raw.first_chunk(group() + "/quantities/force");
         }
         std::vector<char> bytes = test::read_bytes(p);
         bytes[chunk.first + chunk.second / 2] ^= 0x01;  // one flipped bit in a double
         test::write_bytes(p, bytes);
       },
       "Fletcher32"},
      {"WrongSchemaName",
       [](P p) { RawFile(p).set_string_attribute("/", "schema", "yade-capillary-file"); },
       "schema is 'yade-capillary-file'"},
      {"NewerSchemaVersion", [](P p) { RawFile(p).set_int_attribute("/", "schema_version", 3); },
       "schema version 3 is not supported"},
      {"SchemaVersionIsText",
       [](P p) { RawFile(p).set_string_attribute("/", "schema_version", "1"); },
       "has type string, expected integer"},
      {"NoSchemaAttribute", [](P p) { RawFile(p).remove_attribute("/", "schema"); },
       "missing attribute 'schema'"},
      {"MissingField", [](P p) { RawFile(p).remove_link(group() + "/quantities/volume"); },
       "missing dataset '" + group() + "/quantities/volume'"},
      {"MissingStatus", [](P p) { RawFile(p).remove_link(group() + "/status"); },
       "missing dataset '" + group() + "/status'"},
      {"MissingRuptureSurface", [](P p) { RawFile(p).remove_link(group() + "/rupture_surface"); },
       "missing dataset '" + group() + "/rupture_surface'"},
      {"MissingQuantitiesGroup", [](P p) { RawFile(p).remove_link(group() + "/quantities"); },
       "missing group '" + group() + "/quantities'"},
      {"MissingTheta", [](P p) { RawFile(p).remove_attribute(group(), "theta"); },
       "missing attribute 'theta' on '" + group() + "'"},
      {"NoTables",
       [](P p) {
         RawFile raw(p);
         raw.remove_link(group());
         raw.remove_link("/theta_51.5662deg");
       },
       "no table group"},
      {"NonMonotonicRatio",
       [](P p) {
         RawFile raw(p);
         std::vector<double> r = raw.read_doubles(group() + "/ratio");
         std::swap(r[2], r[3]);
         raw.write_doubles(group() + "/ratio", r);
       },
       "axis '" + group() + "/ratio' is not strictly increasing: node 3"},
      {"NonUniformSuction",
       [](P p) {
         RawFile raw(p);
         std::vector<double> s = raw.read_doubles(group() + "/suction");
         s[3] *= 1.001;
         raw.write_doubles(group() + "/suction", s);
       },
       "is not uniform in its log mapping: node 3"},
      {"UnknownMapping",
       [](P p) { RawFile(p).set_string_attribute(group() + "/ratio", "mapping", "cubic"); },
       "unknown mapping 'cubic'"},
      {"WrongShape",
       [](P p) {
         RawFile(p).replace_dataset(group() + "/quantities/force", H5T_IEEE_F64LE, {6, 7, 4});
       },
       "has shape (6, 7, 4), expected (6, 7, 5)"},
      {"WrongType",
       [](P p) {
         RawFile(p).replace_dataset(group() + "/quantities/force", H5T_STD_I32LE, {6, 7, 5});
       },
       "has type integer, expected floating point"},
      {"NanAtOkNode",
       [](P p) {
         RawFile raw(p);
         std::vector<double> v = raw.read_doubles(group() + "/quantities/area_nw");
         v[(1 * 7 + 2) * 5 + 3] = std::nan("");
         raw.write_doubles(group() + "/quantities/area_nw", v);
       },
       "'area_nw' at node (i_r = 1, i_s = 2, i_w = 3)"},
      {"UnknownStatusCode",
       [](P p) {
         RawFile raw(p);
         std::vector<signed char> codes(std::size_t{6 * 7 * 5}, 0);
         codes[7] = 9;
         raw.write_int8(group() + "/status", codes);
       },
       "unknown code 9"},
      {"RuptureGapMismatch",
       [](P p) {
         RawFile raw(p);
         std::vector<double> v = raw.read_doubles(group() + "/rupture_surface");
         v[0] += 1e-6;
         raw.write_doubles(group() + "/rupture_surface", v);
       },
       "but the rupture surface of its column is"},
      {"RuptureBelowGapMin", [](P p) { RawFile(p).set_int_attribute(group(), "gap_min", 5); },
       "must be finite and > gap_min"},
  };
}

INSTANTIATE_TEST_SUITE_P(Damage, BadFile, ::testing::ValuesIn(bad_file_cases()),
                         [](const auto& tp) { return tp.param.name; });

// Flipping any single byte must give either a clear error or the same data:
// never a crash, never silently different numbers (checksums on metadata and data).
TEST(TableFile, AnyFlippedByteIsDetectedOrHarmless) {
  const ScratchDir dir;
  const auto good = dir.file("good.h5");
  const auto bad = dir.file("bad.h5");
  const TableSet set = sample_set();
  write_table_file(good, set);
  const std::vector<char> bytes = test::read_bytes(good);
  int detected = 0;
  int harmless = 0;
  // ~500 positions with an odd stride (so they fall at varied offsets within
  // structures); a full sweep of every byte was run once by hand, with the same result.
  const std::size_t step = (bytes.size() / 500) | 1;
  for (std::size_t at = 0; at < bytes.size(); at += step) {
    std::vector<char> damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
    test::write_bytes(bad, damaged);
    try {
      const TableSet back = read_table_file(bad);
      EXPECT_TRUE(back == set) << "byte " << at << " changed the data silently";
      ++harmless;
    } catch (const std::runtime_error&) {
      ++detected;
    }
  }
  RecordProperty("detected", detected);
  RecordProperty("harmless", harmless);
  EXPECT_GT(detected, harmless / 4);  // most of the file is checksummed content
}

}  // namespace
}  // namespace tables
