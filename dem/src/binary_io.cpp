#include "binary_io.hpp"

#include <fmt/format.h>
#include <xxhash.h>

#include <array>
#include <streambuf>

namespace dem::binary {

namespace {
struct FreeState {
  void operator()(XXH3_state_t* state) const { XXH3_freeState(state); }
};
using StatePtr = std::unique_ptr<XXH3_state_t, FreeState>;

void check_xxh(XXH_errorcode code, const char* call) {
  if (code != XXH_OK) throw std::runtime_error(fmt::format("xxHash: {} failed", call));
}

StatePtr new_state() {
  StatePtr state(XXH3_createState());
  if (!state) throw std::bad_alloc();
  check_xxh(XXH3_64bits_reset(state.get()), "XXH3_64bits_reset");
  return state;
}
}  // namespace

std::uint64_t digest(const void* data, std::size_t size) {
  return XXH3_64bits(data, size);
}

class SealingStream::Buffer : public std::streambuf {
 public:
  explicit Buffer(std::streambuf* target) : target_(target), state_(new_state()) {}
  std::uint64_t digest() const { return XXH3_64bits_digest(state_.get()); }

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    check_xxh(XXH3_64bits_update(state_.get(), s, static_cast<std::size_t>(n)),
              "XXH3_64bits_update");
    return target_->sputn(s, n);
  }
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    return xsputn(&ch, 1) == 1 ? c : traits_type::eof();
  }
  int sync() override { return target_->pubsync(); }

 private:
  std::streambuf* target_;
  StatePtr state_;
};

SealingStream::SealingStream(std::ostream& target)
    : buffer_(std::make_unique<Buffer>(target.rdbuf())), stream_(buffer_.get()), target_(target) {}

SealingStream::~SealingStream() = default;

void SealingStream::seal() {
  if (!stream_) target_.setstate(std::ios::badbit);
  put(target_, buffer_->digest());
}

std::uint64_t remaining_bytes(std::istream& is) {
  const std::istream::pos_type start = is.tellg();
  is.seekg(0, std::ios::end);
  const std::istream::pos_type end = is.tellg();
  is.seekg(start);
  if (start < 0 || end < 0 || !is) throw std::runtime_error("not a seekable stream");
  return static_cast<std::uint64_t>(end - start);
}

void verify_seal(std::istream& is, std::uint64_t size) {
  if (size < sizeof(std::uint64_t)) throw std::runtime_error("file truncated");
  const std::istream::pos_type start = is.tellg();
  const StatePtr state = new_state();
  std::array<char, 1 << 16> chunk;
  for (std::uint64_t left = size - sizeof(std::uint64_t); left > 0;) {
    const auto n = static_cast<std::streamsize>(std::min<std::uint64_t>(left, chunk.size()));
    is.read(chunk.data(), n);
    if (!is) throw std::runtime_error("file truncated");
    check_xxh(XXH3_64bits_update(state.get(), chunk.data(), static_cast<std::size_t>(n)),
              "XXH3_64bits_update");
    left -= static_cast<std::uint64_t>(n);
  }
  std::uint64_t recorded = 0;
  get(is, recorded);
  const std::uint64_t actual = XXH3_64bits_digest(state.get());
  if (actual != recorded)
    throw std::runtime_error(fmt::format(
        "checksum mismatch: the file is corrupt or was altered (the XXH3-64 digest of its bytes "
        "is {:016x}, it records {:016x})",
        actual, recorded));
  is.seekg(start);
}

}  // namespace dem::binary
