// Checked output files (output_file.hpp), the series writer's restart, the output-directory
// lock (output_lock.hpp) and the memory check (memory_check.hpp).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "dem/memory_check.hpp"
#include "dem/output.hpp"
#include "dem/output_file.hpp"
#include "dem/output_lock.hpp"
#include "dem/scene.hpp"
#include "dem/simulation.hpp"
#include "test_util.hpp"

namespace dem {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

fs::path temp_dir(const std::string& name) {
  return test::temp_dir("dem_output_file_", name);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(OutputFile, WriteErrorNamesTheFileAndTheOsError) {
  // /dev/full accepts open and fails every write with ENOSPC, as a full disk does.
  const auto file = OutputFile::create("/dev/full");
  file->stream() << "row\n";
  EXPECT_THAT([&] { file->flush(); },
              ThrowsMessage<FileError>(
                  AllOf(HasSubstr("could not write /dev/full"), HasSubstr("No space left"))));
  // The failure sticks: later checks report it too.
  EXPECT_THROW(file->check(), FileError);
  EXPECT_THROW(file->close(), FileError);
}

TEST(OutputFile, OpenErrorNamesTheFileAndTheOsError) {
  EXPECT_THAT([] { (void)OutputFile::create("/nonexistent-dir/series.csv"); },
              ThrowsMessage<FileError>(AllOf(HasSubstr("/nonexistent-dir/series.csv"),
                                             HasSubstr("No such file or directory"))));
}

TEST(OutputFile, ResumeKeepsTheFirstBytesAndAppends) {
  const fs::path dir = temp_dir("resume");
  write_text(dir / "f", "header\nrow1\nrow2-cut");
  const auto file = OutputFile::resume(dir / "f", 12);
  EXPECT_EQ(file->size(), 12u);
  file->stream() << "row2\n";
  file->close();
  EXPECT_EQ(test::read_file(dir / "f"), "header\nrow1\nrow2\n");
  fs::remove_all(dir);
}

// A kill between two write(2) calls must leave whole records (series rows): the bytes on the
// disk always end at a record boundary, also around records larger than the buffer (64 KiB).
TEST(OutputFile, RecordsReachTheFileWhole) {
  const fs::path dir = temp_dir("records");
  const auto file = OutputFile::create(dir / "f");
  std::set<std::uintmax_t> boundaries{0};
  std::string expected;
  int size_changes = 0;
  std::uintmax_t on_disk = 0;
  for (int k = 0; k < 6000; ++k) {
    const std::size_t length = k % 1500 == 1499 ? 100000 : 37 + static_cast<std::size_t>(k % 91);
    const std::string record = std::string(length, static_cast<char>('a' + k % 26)) + '\n';
    file->write_record(record);
    expected += record;
    boundaries.insert(expected.size());
    const std::uintmax_t now = fs::file_size(dir / "f");
    if (now != on_disk) ++size_changes;
    on_disk = now;
    ASSERT_TRUE(boundaries.contains(now))
        << "a record cut at byte " << now << " after record " << k;
  }
  EXPECT_GE(size_changes, 8);  // full buffers and records larger than one
  file->close();
  EXPECT_EQ(test::read_file(dir / "f"), expected);
  fs::remove_all(dir);
}

TEST(AtomicWrite, ReplacesTheFileAndLeavesNoTemporary) {
  const fs::path dir = temp_dir("atomic");
  write_text(dir / "state", "old");
  write_file_atomically(dir / "state", [](std::ostream& os) { os << "new"; });
  EXPECT_EQ(test::read_file(dir / "state"), "new");
  EXPECT_FALSE(fs::exists(dir / "state.tmp"));
  fs::remove_all(dir);
}

TEST(AtomicWrite, AFailedWriteKeepsTheOldFileAndNamesTheTarget) {
  const fs::path dir = temp_dir("atomic_full");
  write_text(dir / "final.state", "old");
  // The temporary on a full device: the write fails as on a full disk.
  fs::create_symlink("/dev/full", dir / "final.state.tmp");
  EXPECT_THAT(
      [&] {
        write_file_atomically(dir / "final.state",
                              [](std::ostream& os) { os << std::string(1 << 20, 'x'); });
      },
      ThrowsMessage<FileError>(AllOf(HasSubstr((dir / "final.state").string() + ":"),
                                     HasSubstr("No space left on device"))));
  EXPECT_EQ(test::read_file(dir / "final.state"), "old");
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir / "final.state.tmp")));
  // A writer's own exception propagates, and the old file stays.
  EXPECT_THROW(write_file_atomically(dir / "final.state",
                                     [](std::ostream&) { throw std::runtime_error("stop"); }),
               std::runtime_error);
  EXPECT_EQ(test::read_file(dir / "final.state"), "old");
  fs::remove_all(dir);
}

TEST(AtomicWrite, AStateThatCannotBeWrittenNamesTheFile) {
  const fs::path dir = temp_dir("state_full");
  fs::create_symlink("/dev/full", dir / "prep.state.tmp");
  const Simulation sim = test::random_gas(20, 0.2, 0.5, 0.05, 0.3, 0.1);
  EXPECT_THAT(
      [&] { write_file_atomically(dir / "prep.state", [&](std::ostream& os) { sim.save(os); }); },
      ThrowsMessage<FileError>(AllOf(HasSubstr("could not write " + (dir / "prep.state").string()),
                                     HasSubstr("No space left on device"))));
  fs::remove_all(dir);
}

SeriesColumn column(std::string name) {
  return SeriesColumn{std::move(name), "", "", [](const SeriesContext&) { return 0.0; }};
}

// A restart cuts the series back to the length its checkpoint recorded: rows after it, and a
// row cut by a kill, are dropped.
TEST(Series, ResumeCutsTheFileBackToTheCheckpoint) {
  const fs::path dir = temp_dir("series_resume");
  write_text(dir / "series.csv", "step,p\n0,10\n100,11\n200,12\n30");
  SeriesWriter writer({column("step"), column("p")});
  writer.resume(dir / "series.csv", 19, 2);
  EXPECT_EQ(writer.rows(), 2u);
  EXPECT_EQ(writer.bytes(), 19u);
  writer.close();
  EXPECT_EQ(test::read_file(dir / "series.csv"), "step,p\n0,10\n100,11\n");
  // Other columns (another dem version): the kept rows are rewritten in the current ones.
  write_text(dir / "series.csv", "step,p\n0,10\n100,11\n200,12\n");
  SeriesWriter other({column("step"), column("q"), column("p")});
  other.resume(dir / "series.csv", 19, 2);
  other.close();
  EXPECT_EQ(test::read_file(dir / "series.csv"), "step,q,p\n0,nan,10\n100,nan,11\n");
  fs::remove_all(dir);
}

// Rows of the width of a wet series (41 columns): the file on the disk holds whole rows after
// every row written.
TEST(Series, RowsReachTheFileWhole) {
  const fs::path dir = temp_dir("series_rows");
  std::vector<SeriesColumn> columns;
  std::uintmax_t header = 0;  // "c0,c1,...,c40\n"
  for (int k = 0; k < 41; ++k) {
    std::string name = "c";
    name += std::to_string(k);
    header += name.size() + 1;
    columns.push_back(
        SeriesColumn{std::move(name), "", "", [](const SeriesContext&) { return 1.0 / 3.0; }});
  }
  SeriesWriter writer(std::move(columns));
  writer.open(dir / "series.csv", -1);
  const Simulation sim = test::random_gas(8, 0.2, 0.5, 0.05, 0.3, 0.1);
  const Measurement m{};
  const SeriesContext ctx{sim, m};
  const std::uintmax_t row = 41 * 19;  // "0.3333333333333333" and ',' or '\n'
  std::set<std::uintmax_t> sizes;
  for (int k = 0; k < 500; ++k) {
    writer.write(ctx);
    const std::uintmax_t now = fs::file_size(dir / "series.csv");
    sizes.insert(now);
    ASSERT_TRUE(now == 0 || (now >= header && (now - header) % row == 0))
        << "a row cut at byte " << now << " after row " << k;
  }
  EXPECT_GT(sizes.size(), 3u);  // written out several times while the rows were added
  writer.close();
  EXPECT_EQ(fs::file_size(dir / "series.csv"), header + 500 * row);
  fs::remove_all(dir);
}

TEST(Series, ResumeRefusesAFileThatDoesNotMatchTheCheckpoint) {
  const fs::path dir = temp_dir("series_mismatch");
  write_text(dir / "series.csv", "step,p\n0,10\n");
  SeriesWriter writer({column("step"), column("p")});
  EXPECT_THAT([&] { writer.resume(dir / "series.csv", 19, 2); },
              ThrowsMessage<std::runtime_error>(HasSubstr("shortened or replaced")));
  write_text(dir / "series.csv", "step,p\n0,10\n100,11\n200,12\n");
  EXPECT_THROW(writer.resume(dir / "series.csv", 19, 3), std::runtime_error);  // row count
  EXPECT_THROW(writer.resume(dir / "series.csv", 18, 2), std::runtime_error);  // mid-row
  fs::remove_all(dir);
}

// flock locks belong to open files, so a second lock in this process conflicts as another
// process's would.
TEST(OutputLock, ASecondHolderIsRefusedWithTheDirectoryAndPid) {
  const fs::path dir = temp_dir("lock");
  {
    const OutputLock first(dir);
    EXPECT_EQ(test::read_file(dir / output_files::kLock), std::to_string(::getpid()) + "\n");
    EXPECT_THAT([&] { const OutputLock second(dir); },
                ThrowsMessage<OutputBusyError>(AllOf(HasSubstr(dir.string()),
                                                     HasSubstr("PID " + std::to_string(::getpid())),
                                                     HasSubstr("in use by another dem run"))));
  }
  EXPECT_NO_THROW(const OutputLock again(dir));  // released with its holder
  fs::remove_all(dir);
}

TEST(MemoryCheck, PairsPerSphereGrowWithTheListingReach) {
  // 6 contacts per sphere, half of them per sphere as pairs, at zero reach.
  EXPECT_DOUBLE_EQ(listed_pairs_per_sphere(0.0), 3.0);
  // Shell between D and 1.1 D at solid fraction 0.64: 8 * 0.64 * (1.1^3 - 1) centres.
  EXPECT_NEAR(listed_pairs_per_sphere(0.1), 3.0 + 0.5 * 8 * 0.64 * 0.331, 1e-12);
  const MemoryEstimate dry = estimate_memory(1000, 0.05, false);
  const MemoryEstimate wet = estimate_memory(1000, 0.05, true);
  EXPECT_GT(wet.bytes_per_pair, dry.bytes_per_pair);
  EXPECT_EQ(dry.bytes_per_sphere, wet.bytes_per_sphere);
  EXPECT_GE(dry.bytes_per_sphere, 5 * sizeof(Vec3) + 3 * sizeof(double));  // the particles
}

// The listed pairs of a dense packing (the prepared fixture, its Verlet skin) against the
// estimate's count: an upper value, within a factor 2. Most spheres of 250 touch a wall, with
// fewer neighbours than in the bulk; the bound is one-sided where it matters.
TEST(MemoryCheck, EstimateBoundsThePairsOfAPreparedPacking) {
  const fs::path state = fs::path(DEM_FIXTURE_DIR) / "prep.state";
  if (!fs::exists(state)) GTEST_SKIP() << "needs the prepared fixture (dem.prepare_small_packing)";
  std::ifstream in(state, std::ios::binary);
  const Simulation sim = Simulation::load(in);
  const double n = static_cast<double>(sim.particles().size());
  const double actual = static_cast<double>(sim.interactions().first.size()) / n;
  double d_mean = 0.0;
  for (double r : sim.particles().radius) d_mean += 2.0 * r / n;
  const double estimate = listed_pairs_per_sphere(sim.numerics().verlet_skin / d_mean);
  EXPECT_GE(estimate, actual);
  EXPECT_LE(estimate, 2.0 * actual);
}

TEST(MemoryCheck, AvailableMemoryIsPositiveAndFollowsTheAddressSpaceLimit) {
  const auto available = available_memory();
  ASSERT_TRUE(available.has_value());
  EXPECT_GT(available->bytes, 0.0);
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "AddressSanitizer's shadow memory does not fit under a lowered RLIMIT_AS";
#endif
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_AS, &old), 0);
  rlimit tight = old;
  tight.rlim_cur = std::uint64_t{64} << 30;  // 64 GiB of address space
  if (old.rlim_max != RLIM_INFINITY && old.rlim_max < tight.rlim_cur) GTEST_SKIP();
  ASSERT_EQ(::setrlimit(RLIMIT_AS, &tight), 0);
  const auto limited = available_memory();
  ASSERT_EQ(::setrlimit(RLIMIT_AS, &old), 0);
  ASSERT_TRUE(limited.has_value());
  EXPECT_LE(limited->bytes, 64.0 * (1 << 30));
}

TEST(MemoryCheck, AHugeSampleIsRefusedWithBothAmounts) {
  const MemoryEstimate huge = estimate_memory(std::uint64_t{1} << 40, 0.05, false);
  EXPECT_THAT(
      [&] { check_memory(huge, "the test"); },
      ThrowsMessage<MemoryError>(AllOf(HasSubstr("the test needs about"), HasSubstr("GB available"),
                                       HasSubstr("--ignore-memory-check"))));
  EXPECT_NO_THROW(check_memory(estimate_memory(100, 0.05, false), "a small sample"));
}

}  // namespace
}  // namespace dem
