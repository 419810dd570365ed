#pragma once
// Content digests of table datasets (private to tables/): XXH3-64 (xxHash) of a dataset's
// elements as stored, little-endian in C order, kept as a 16-hex-digit string attribute on the
// dataset. Fletcher-32 (per chunk, checked by HDF5) misses some multi-byte changes; the digest
// does not, and it also catches data rewritten through HDF5 (e.g. with h5py), which recomputes
// Fletcher-32.

#include <bit>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace tables::detail {

static_assert(std::endian::native == std::endian::little,
              "the digests are defined on little-endian element bytes (the file's byte order)");

/// Name of the dataset attribute holding the digest.
inline constexpr const char* kDigestAttribute = "xxh3_64";
/// Root attribute that says every dataset carries a digest (its value names the algorithm).
inline constexpr const char* kDigestsAttribute = "content_digests";
inline constexpr std::string_view kDigestAlgorithm =
    "xxh3_64: XXH3_64bits (seed 0) of each dataset's little-endian elements in C order, as 16 "
    "hex digits in the dataset attribute xxh3_64";

/// XXH3_64bits of the bytes, as 16 lower-case hex digits.
std::string digest_text(std::span<const std::byte> bytes);

template <class T>
std::string digest_text(std::span<const T> values) {
  return digest_text(std::as_bytes(values));
}

}  // namespace tables::detail
