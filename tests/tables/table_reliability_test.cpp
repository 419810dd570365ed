// Reliability of table files (docs/reliability.md, "Tables"): writers sharing one path, killed
// writers, unfinished files, and corruption sweeps in the datasets' chunks.

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string_view>
#include <thread>

#include "atomic_file.hpp"
#include "tables/synthetic.hpp"
#include "tables/table_file.hpp"
#include "test_util.hpp"

namespace tables {
namespace {

using test::RawFile;
using test::ScratchDir;
using testing::HasSubstr;

const char* const kFields[] = {"delta1",
                               "delta2",
                               "force",
                               "volume",
                               "area_nw",
                               "area_sw1",
                               "area_sw2",
                               "neck_radius",
                               "rupture_gap",
                               "mu_ssw_axial",
                               "mu_ssw_transverse",
                               "mu_snw_axial",
                               "mu_snw_transverse",
                               "mu_gamma_axial",
                               "mu_gamma_transverse"};

TableSet small_set(double theta = 0.3) {
  TableSet set;
  set.add(synthetic::make_table(test::small_grid(6, 7, 5, theta)));
  set.provenance = {"test", "1", "abc", "2024-01-02T03:04:05Z"};
  return set;
}

int count_partials(const std::filesystem::path& dir) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    n += detail::is_partial_name(entry.path());
  return n;
}

// Runs `body` in a child process; returns its pid. The child exits 0 if body returns true.
template <class Body>
pid_t spawn(Body body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    bool ok = false;
    try {
      ok = body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child %d: %s\n", ::getpid(), e.what());
    }
    std::fflush(nullptr);
    ::_exit(ok ? 0 : 1);
  }
  return pid;
}

int wait_exit_code(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Three processes started together on one missing table: one generates it, the others wait and
// read it; every process gets the same table, no temporary file is left. CTest runs this with
// and without HDF5_USE_FILE_LOCKING=FALSE.
TEST(SharedTablePath, ThreeProcessesGenerateOnceAndAllReadTheTable) {
  const ScratchDir dir;
  const auto path = dir.file("shared.h5");
  const TableSet expected = small_set();
  std::vector<pid_t> children;
  for (int k = 0; k < 3; ++k) {
    children.push_back(spawn([&] {
      bool generated = false;
      const TableSet set = read_or_generate_table_file(
          path,
          [&] {
            // Long enough that the other processes arrive while this one generates.
            std::this_thread::sleep_for(std::chrono::milliseconds(400));
            std::ofstream(dir.file("generated." + std::to_string(::getpid())));
            return expected;
          },
          [](const std::string& m) { std::fprintf(stderr, "%s\n", m.c_str()); }, nullptr,
          &generated);
      return set == expected;
    }));
  }
  for (pid_t pid : children) EXPECT_EQ(wait_exit_code(pid), 0);
  int generated = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.file("")))
    generated += entry.path().filename().string().rfind("generated.", 0) == 0;
  EXPECT_EQ(generated, 1);
  EXPECT_TRUE(read_table_file(path) == expected);
  EXPECT_EQ(count_partials(dir.file("")), 0);
}

// Writers replacing one table over and over while a reader reads it: the reader only ever sees
// a complete table, one of those written.
TEST(SharedTablePath, ConcurrentReplacementsNeverShowAPartialFile) {
  const ScratchDir dir;
  const auto path = dir.file("replaced.h5");
  std::vector<TableSet> sets = {small_set(0.3), small_set(0.5), small_set(0.7)};
  write_table_file(path, sets[0]);
  std::vector<pid_t> writers;
  for (int k = 0; k < 3; ++k) {
    writers.push_back(spawn([&, k] {
      for (int i = 0; i < 8; ++i) write_table_file(path, sets[static_cast<std::size_t>(k)]);
      return true;
    }));
  }
  int reads = 0;
  std::vector<int> codes(writers.size(), -1);
  for (bool running = true; running;) {
    const TableSet back = read_table_file(path);  // throws on a partial or corrupt file
    EXPECT_TRUE(back == sets[0] || back == sets[1] || back == sets[2]);
    ++reads;
    running = false;
    for (std::size_t k = 0; k < writers.size(); ++k) {
      int status = 0;
      if (codes[k] < 0 && ::waitpid(writers[k], &status, WNOHANG) == writers[k])
        codes[k] = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
      running = running || codes[k] < 0;
    }
  }
  for (int code : codes) EXPECT_EQ(code, 0);
  EXPECT_GT(reads, 0);
  EXPECT_EQ(count_partials(dir.file("")), 0);
}

// A writer killed while generating leaves its lock (released by the kernel) and maybe a
// temporary file: neither blocks the next writer, which removes the temporary file.
TEST(SharedTablePath, KilledWriterBlocksNobody) {
  const ScratchDir dir;
  const auto path = dir.file("t.h5");
  const pid_t writer = spawn([&] {
    read_or_generate_table_file(path, [] {
      std::this_thread::sleep_for(std::chrono::seconds(60));
      return TableSet{};
    });
    return true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // it holds the lock now
  ::kill(writer, SIGKILL);
  EXPECT_EQ(wait_exit_code(writer), 128 + SIGKILL);
  // What a writer killed in the middle of its write leaves.
  test::write_bytes(dir.file("t.h5.partial.12345.abcdef"), {'\x89', 'H', 'D', 'F'});
  bool generated = false;
  const TableSet set = read_or_generate_table_file(
      path, [] { return small_set(); }, {}, nullptr, &generated);
  EXPECT_TRUE(generated);
  EXPECT_TRUE(set == small_set());
  EXPECT_EQ(count_partials(dir.file("")), 0);
}

TEST(UnfinishedTable, PartialFileSaysWhatItIs) {
  const ScratchDir dir;
  write_table_file(dir.file("t.h5"), small_set());
  for (const char* name : {"t.h5.partial", "t.h5.partial.4242.deadbeef"}) {
    std::filesystem::copy_file(dir.file("t.h5"), dir.file(name));
    EXPECT_THAT([&] { read_table_file(dir.file(name)); },
                testing::ThrowsMessage<std::runtime_error>(
                    HasSubstr("temporary file of a table generation that did not finish")));
  }
}

// An HDF5 writer that dies leaves the open-for-write mark in the superblock; HDF5 says "file is
// already open for write", the reader says what that means for a table.
TEST(UnfinishedTable, FileLeftOpenForWriteSaysWhatItIs) {
  const ScratchDir dir;
  const auto path = dir.file("t.h5");
  write_table_file(path, small_set());
  const pid_t writer = spawn([&] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    if (file < 0) return false;
    ::kill(::getpid(), SIGKILL);  // dies with the file open
    return false;
  });
  EXPECT_EQ(wait_exit_code(writer), 128 + SIGKILL);
  EXPECT_THAT([&] { read_table_file(path); }, testing::ThrowsMessage<std::runtime_error>(HasSubstr(
                                                  "an unfinished or abandoned table generation")));
}

// A full disk: the write fails with the OS error and leaves neither the table nor a temporary
// file. Needs a small tmpfs (mounting needs root: skipped otherwise; the CLI test
// bridgegen.table_full_disk also covers it with a write-failing shim).
TEST(FullDisk, WriteFailsCleanly) {
  const ScratchDir dir;
  const auto mount_point = dir.file("small");
  std::filesystem::create_directory(mount_point);
  if (::mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  TableSet set;
  set.add(synthetic::make_table(test::small_grid(8, 20, 10, 0.3)));  // ~400 kB
  EXPECT_THAT([&] { write_table_file(mount_point / "t.h5", set); },
              testing::ThrowsMessage<std::runtime_error>(HasSubstr("No space left on device")));
  EXPECT_FALSE(std::filesystem::exists(mount_point / "t.h5"));
  EXPECT_EQ(count_partials(mount_point), 0);
  ::umount(mount_point.c_str());
}

// --- Corruption sweeps: every change to the bytes of a dataset's chunk must be refused; a
// change anywhere else must be refused or leave the data as written. ---

struct Flip {
  const char* name;
  void (*apply)(std::vector<char>& bytes, std::size_t at);
};

void flip_bit(std::vector<char>& bytes, std::size_t at) {
  bytes[at] = static_cast<char>(bytes[at] ^ (1 << (at % 8)));
}
// The change Fletcher-32 misses: a 16-bit word 00 00 -> FF FF (its sums are mod 65535), any
// other word inverted.
void flip_word(std::vector<char>& bytes, std::size_t at) {
  if (at + 1 >= bytes.size()) at = bytes.size() - 2;
  bytes[at] = static_cast<char>(~bytes[at]);
  bytes[at + 1] = static_cast<char>(~bytes[at + 1]);
}

void PrintTo(const Flip& flip, std::ostream* os) {
  *os << flip.name;
}

class CorruptionSweep : public testing::TestWithParam<Flip> {};

TEST_P(CorruptionSweep, EveryChangeInADatasetIsRefused) {
  const ScratchDir dir;
  const auto good = dir.file("good.h5");
  const auto bad = dir.file("bad.h5");
  const TableSet set = small_set();
  write_table_file(good, set);
  std::vector<std::pair<haddr_t, hsize_t>> chunks;
  {
    RawFile raw(good);
    const std::string g = "/theta_17.1887deg";
    for (const char* axis : {"ratio", "suction", "w", "rupture_surface", "status"})
      chunks.push_back(raw.first_chunk(g + "/" + axis));
    for (const char* field : kFields) chunks.push_back(raw.first_chunk(g + "/quantities/" + field));
  }
  const std::vector<char> bytes = test::read_bytes(good);
  int refused = 0, by_digest = 0;
  for (const auto& [address, size] : chunks) {
    // 12 positions per chunk, the Fletcher-32 checksum at its end included, and every 16-bit
    // word of zeros (where 00 00 -> FF FF defeats Fletcher-32).
    std::vector<std::size_t> positions;
    for (int k = 0; k < 12; ++k) positions.push_back(address + (size - 1) * k / 11);
    for (std::size_t at = address; at + 1 < address + size; at += 2)
      if (bytes[at] == 0 && bytes[at + 1] == 0) positions.push_back(at);
    for (std::size_t at : positions) {
      std::vector<char> damaged = bytes;
      GetParam().apply(damaged, at);
      test::write_bytes(bad, damaged);
      try {
        read_table_file(bad);
        ADD_FAILURE() << "changed byte " << at << " in the chunk at " << address << " read";
      } catch (const std::runtime_error& e) {
        ++refused;
        // Changes that passed Fletcher-32: only the digest saw them.
        by_digest += std::string_view(e.what()).find("content digest") != std::string_view::npos;
      }
    }
  }
  // Elsewhere (headers, indexes, free space): refused, or the data are unchanged.
  int harmless = 0;
  const std::size_t step = (bytes.size() / 200) | 1;
  for (std::size_t at = 0; at < bytes.size(); at += step) {
    std::vector<char> damaged = bytes;
    GetParam().apply(damaged, at);
    test::write_bytes(bad, damaged);
    try {
      EXPECT_TRUE(read_table_file(bad) == set) << "byte " << at << " changed the data silently";
      ++harmless;
    } catch (const std::runtime_error&) {
      ++refused;
    }
  }
  RecordProperty("refused", refused);
  RecordProperty("refused_by_digest_only", by_digest);
  RecordProperty("harmless", harmless);
}

INSTANTIATE_TEST_SUITE_P(Flips, CorruptionSweep,
                         testing::Values(Flip{"Bit", flip_bit}, Flip{"Word", flip_word}),
                         [](const auto& tp) { return std::string(tp.param.name); });

// Refused files leave no HDF5 identifier open, and the process exits without HDF5's shutdown
// loop ("HDF5: infinite loop closing library" and a line of its interface names on stderr,
// which HDF5 1.10 prints after refusing an object header whose checksum fails). A child process
// reads a table file (two angles, as bridgegen writes them) with one byte changed at a time,
// then exits through exit(), as a program does; its stderr goes to a file.
TEST(CorruptFile, RefusedReadsLeaveNoHdf5ObjectOpenAndExitQuietly) {
  const ScratchDir dir;
  const auto good = dir.file("good.h5");
  const auto bad = dir.file("bad.h5");
  const auto log = dir.file("stderr.txt");
  TableSet set = small_set(0.2);
  set.add(synthetic::make_table(test::small_grid(6, 7, 5, 0.5)));
  write_table_file(good, set);
  const std::vector<char> bytes = test::read_bytes(good);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || ::dup2(fd, STDERR_FILENO) < 0) ::_exit(3);
    int refused = 0;
    bool leaked = false;
    for (std::size_t at = 0; at < bytes.size(); at += bytes.size() / 300) {
      std::vector<char> damaged = bytes;
      damaged[at] = static_cast<char>(damaged[at] ^ 0x5a);
      test::write_bytes(bad, damaged);
      try {
        read_table_file(bad);
      } catch (const std::runtime_error&) {
        ++refused;
      }
      if (H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) != 0) {
        std::fprintf(stderr, "byte %zu: HDF5 objects left open\n", at);
        leaked = true;
      }
    }
    std::fprintf(stderr, "refused %d\n", refused);
    std::exit(leaked ? 1 : refused > 0 ? 0 : 2);  // exit(): HDF5's shutdown runs
  }
  ASSERT_GT(pid, 0);
  EXPECT_EQ(wait_exit_code(pid), 0);
  std::ifstream in(log);
  const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(err, testing::Not(HasSubstr("infinite loop"))) << err.substr(0, 400);
  EXPECT_THAT(err, testing::Not(HasSubstr("left open"))) << err.substr(0, 400);
  EXPECT_THAT(err, testing::StartsWith("refused ")) << err.substr(0, 400);
}

// Older files have no digests: they still read, with a note.
TEST(Digests, FileWithoutDigestsReadsWithANote) {
  const ScratchDir dir;
  const auto path = dir.file("t.h5");
  const TableSet set = small_set();
  write_table_file(path, set);
  {
    RawFile raw(path);
    raw.remove_attribute("/", "content_digests");
    const std::string g = "/theta_17.1887deg";
    for (const char* axis : {"ratio", "suction", "w", "rupture_surface", "status"})
      raw.remove_attribute(g + "/" + axis, "xxh3_64");
    for (const char* field : kFields) raw.remove_attribute(g + "/quantities/" + field, "xxh3_64");
  }
  TableFileCheck check;
  EXPECT_TRUE(read_table_file(path, &check) == set);
  EXPECT_EQ(check.datasets_verified, 0);
  EXPECT_THAT(check.notes, testing::Contains(HasSubstr("no content digests")));
}

TEST(Digests, DatasetRewrittenThroughHdf5IsRefused) {
  const ScratchDir dir;
  const auto path = dir.file("t.h5");
  write_table_file(path, small_set());
  {
    RawFile raw(path);
    const std::string force = "/theta_17.1887deg/quantities/force";
    std::vector<double> v = raw.read_doubles(force);
    v[3] *= 1.0 + 1e-12;  // HDF5 recomputes Fletcher-32: only the digest sees it
    raw.write_doubles(force, v);
  }
  EXPECT_THAT([&] { read_table_file(path); },
              testing::ThrowsMessage<std::runtime_error>(
                  HasSubstr("quantities/force' does not match its content digest")));
}

}  // namespace
}  // namespace tables
