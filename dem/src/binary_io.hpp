#pragma once
// Internal: the raw fields of dem's binary files (state files, checkpoints). Native byte order,
// each value as its bytes, each array as (uint64 count, raw elements): the files move between
// runs of one build family, not between architectures. A file (or a state inside a checkpoint)
// is sealed by the XXH3-64 digest of all its bytes before the digest, checked before any field
// is parsed, so that no flipped bit reaches a count or a value.

#include <cstdint>
#include <istream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace dem::binary {

template <class T>
void put(std::ostream& os, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  os.write(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <class T>
void put_vec(std::ostream& os, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put<std::uint64_t>(os, v.size());
  os.write(reinterpret_cast<const char*>(v.data()),
           static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void get(std::istream& is, T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  is.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!is) throw std::runtime_error("file truncated");
}
template <class T>
void get_vec(std::istream& is, std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::uint64_t count = 0;
  get(is, count);
  if (count > (std::uint64_t{1} << 36) / sizeof(T))
    throw std::runtime_error("file corrupt (array too large)");
  v.resize(count);
  is.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(count * sizeof(T)));
  if (!is) throw std::runtime_error("file truncated");
}

/// An output stream that passes every byte on to `target` and digests it (XXH3-64).
class SealingStream {
 public:
  explicit SealingStream(std::ostream& target);
  SealingStream(const SealingStream&) = delete;
  SealingStream& operator=(const SealingStream&) = delete;
  ~SealingStream();
  std::ostream& stream() { return stream_; }
  /// Appends the digest of everything written so far to `target` (as 8 bytes, not digested).
  void seal();

 private:
  class Buffer;
  std::unique_ptr<Buffer> buffer_;
  std::ostream stream_;
  std::ostream& target_;
};

/// XXH3-64 of `size` bytes.
std::uint64_t digest(const void* data, std::size_t size);

/// Checks that the `size` bytes from the stream's position end with the XXH3-64 digest of the
/// ones before them (reading, not allocating by any count in them); the stream is left where it
/// was. Throws std::runtime_error ("truncated", or a checksum mismatch with both digests).
void verify_seal(std::istream& is, std::uint64_t size);

/// Bytes from the stream's position to its end (a seekable stream).
std::uint64_t remaining_bytes(std::istream& is);

}  // namespace dem::binary
