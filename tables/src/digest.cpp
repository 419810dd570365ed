#include "digest.hpp"

#include <xxhash.h>

#include <cstdio>

namespace tables::detail {

std::string digest_text(std::span<const std::byte> bytes) {
  const XXH64_hash_t hash = XXH3_64bits(bytes.data(), bytes.size());
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace tables::detail
