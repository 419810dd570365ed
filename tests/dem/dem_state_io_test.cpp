// State files (dem/src/state_io.cpp): the XXH3-64 seal, checked before anything is parsed, so
// that every flipped bit, changed word and truncation is refused; older versions still load.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <xxhash.h>

#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include "dem/simulation.hpp"
#include "test_util.hpp"

namespace dem {
namespace {

using ::testing::HasSubstr;

// A small state with every part filled: 24 spheres after 200 steps of a dense gas, with pair
// and wall lists (their histories) and nonzero velocities.
const std::string& small_state() {
  static const std::string bytes = [] {
    Simulation sim = test::random_gas(24, 0.2, 0.5, 0.05, 0.3, 0.1, 11, 2.0);
    sim.run(200);
    return test::state_bytes(sim);
  }();
  return bytes;
}

// The error of loading `bytes`, or "" if they load.
std::string load_error(const std::string& bytes) {
  std::stringstream in(bytes);
  try {
    (void)Simulation::load(in);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(StateFile, EndsWithTheXxh3DigestOfItsOtherBytes) {
  const std::string& bytes = small_state();
  ASSERT_GT(bytes.size(), 2000u);
  std::uint64_t recorded = 0;
  std::memcpy(&recorded, bytes.data() + bytes.size() - 8, 8);
  EXPECT_EQ(recorded, XXH3_64bits(bytes.data(), bytes.size() - 8));
  EXPECT_EQ(load_error(bytes), "");
}

TEST(StateFile, EveryFlippedBitIsRefused) {
  const std::string& bytes = small_state();
  std::string flipped = bytes;
  std::size_t loaded = 0;
  for (std::size_t bit = 0; bit < 8 * bytes.size(); ++bit) {
    flipped[bit / 8] = static_cast<char>(bytes[bit / 8] ^ (1 << (bit % 8)));
    if (load_error(flipped).empty()) {
      ADD_FAILURE() << "bit " << bit << " flipped, the file loaded";
      if (++loaded > 10) break;
    }
    flipped[bit / 8] = bytes[bit / 8];
  }
}

// Changes that a weaker check (Fletcher-32, sums) can miss: a 00 00 word set to FF FF, and any
// 2-, 4- or 8-byte word complemented, at every byte offset.
TEST(StateFile, EveryChangedWordIsRefused) {
  const std::string& bytes = small_state();
  std::size_t loaded = 0;
  for (const std::size_t width : {2u, 4u, 8u}) {
    for (std::size_t at = 0; at + width <= bytes.size(); ++at) {
      std::string changed = bytes;
      for (std::size_t k = at; k < at + width; ++k)
        changed[k] = static_cast<char>(width == 2 && bytes[at] == 0 && bytes[at + 1] == 0
                                           ? 0xff
                                           : ~static_cast<unsigned char>(bytes[k]));
      if (load_error(changed).empty()) {
        ADD_FAILURE() << width << "-byte word at " << at << " changed, the file loaded";
        if (++loaded > 10) return;
      }
    }
  }
}

TEST(StateFile, EveryTruncationIsRefused) {
  const std::string& bytes = small_state();
  for (std::size_t n = 0; n < bytes.size(); ++n)
    ASSERT_NE(load_error(bytes.substr(0, n)), "") << "cut to " << n << " bytes";
}

TEST(StateFile, AChangedByteGivesAChecksumMismatch) {
  std::string bytes = small_state();
  bytes[bytes.size() / 2] ^= 0x10;
  EXPECT_THAT(load_error(bytes), HasSubstr("checksum mismatch"));
  EXPECT_THAT(load_error(bytes + "x"), HasSubstr("checksum mismatch"));
}

// Version 4 is version 5 without the digest; version 3 also without the six counters. Both
// load (unchecked) into the same state, which saves as the version 5 file again.
TEST(StateFile, OlderVersionsStillLoad) {
  const std::string& bytes = small_state();
  std::string v4 = bytes.substr(0, bytes.size() - 8);
  std::uint32_t version = 4;
  std::memcpy(v4.data() + 8, &version, sizeof version);  // after the 8-byte magic
  std::string v3 = v4.substr(0, v4.size() - 6 * sizeof(std::int64_t));
  version = 3;
  std::memcpy(v3.data() + 8, &version, sizeof version);
  {
    std::stringstream in(v4);
    EXPECT_EQ(test::state_bytes(Simulation::load(in)), bytes);
  }
  {
    std::stringstream in(v3);
    const Simulation sim = Simulation::load(in);
    EXPECT_EQ(sim.capillary_counters().created, 0);
    EXPECT_EQ(sim.step_count(), 200);
  }
  EXPECT_THAT(load_error(v4 + "junk"), HasSubstr("data after the end"));
}

TEST(StateFile, SphereCountIsReadFromTheHeader) {
  std::stringstream in(small_state());
  in.seekg(0);
  EXPECT_EQ(Simulation::peek_sphere_count(in), 24u);
  EXPECT_EQ(in.tellg(), 0);
  std::stringstream junk("not a state file at all, no");
  EXPECT_THROW(Simulation::peek_sphere_count(junk), std::runtime_error);
}

}  // namespace
}  // namespace dem
