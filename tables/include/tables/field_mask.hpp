#pragma once
// Names the 15 bridge quantities by index and selects subsets of them. The
// index of a Field is its position in kQuantities (fields.hpp), which is also
// the order of the datasets in a table file.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include "tables/fields.hpp"

namespace tables {

/// One quantity of BridgeQuantities; the value is its index in kQuantities.
enum class Field : std::uint8_t {
  kDelta1,
  kDelta2,
  kForce,
  kVolume,
  kAreaNw,
  kAreaSw1,
  kAreaSw2,
  kNeckRadius,
  kRuptureGap,
  kMuSswAxial,
  kMuSswTransverse,
  kMuSnwAxial,
  kMuSnwTransverse,
  kMuGammaAxial,
  kMuGammaTransverse,
};

/// Position of `field` in kQuantities.
constexpr std::size_t field_index(Field field) {
  return static_cast<std::size_t>(field);
}
/// Field at position `index` of kQuantities (index < kQuantityCount).
constexpr Field field_at(std::size_t index) {
  return static_cast<Field>(index);
}
/// Name of `field` as written in table files ("force", "volume", ...).
constexpr std::string_view field_name(Field field) {
  return kQuantities[field_index(field)].name;
}
/// Field named `name` (as in kQuantities), or nothing.
std::optional<Field> field_from_name(std::string_view name);

// The enum must follow kQuantities: a reordering there would silently swap data.
static_assert(kQuantityCount == 15);
static_assert(field_name(Field::kDelta1) == "delta1" && field_name(Field::kDelta2) == "delta2");
static_assert(field_name(Field::kForce) == "force" && field_name(Field::kVolume) == "volume");
static_assert(field_name(Field::kAreaNw) == "area_nw" && field_name(Field::kAreaSw1) == "area_sw1");
static_assert(field_name(Field::kAreaSw2) == "area_sw2");
static_assert(field_name(Field::kNeckRadius) == "neck_radius");
static_assert(field_name(Field::kRuptureGap) == "rupture_gap");
static_assert(field_name(Field::kMuSswAxial) == "mu_ssw_axial");
static_assert(field_name(Field::kMuSswTransverse) == "mu_ssw_transverse");
static_assert(field_name(Field::kMuSnwAxial) == "mu_snw_axial");
static_assert(field_name(Field::kMuSnwTransverse) == "mu_snw_transverse");
static_assert(field_name(Field::kMuGammaAxial) == "mu_gamma_axial");
static_assert(field_name(Field::kMuGammaTransverse) == "mu_gamma_transverse");

/// A set of fields (bit i = kQuantities[i]). Cheap to copy; usable in hot code.
class FieldMask {
 public:
  constexpr FieldMask() = default;
  constexpr FieldMask(std::initializer_list<Field> fields) {
    for (Field f : fields) bits_ |= bit_(f);
  }
  /// All 15 quantities.
  static constexpr FieldMask all() { return from_bits((1u << kQuantityCount) - 1u); }
  static constexpr FieldMask from_bits(std::uint32_t bits) {
    FieldMask m;
    m.bits_ = static_cast<std::uint16_t>(bits & ((1u << kQuantityCount) - 1u));
    return m;
  }
  /// Parses "all" or a comma-separated list of names ("force,volume").
  /// Throws std::invalid_argument naming the unknown entry and the valid names.
  static FieldMask parse(std::string_view list);

  constexpr bool contains(Field f) const { return (bits_ & bit_(f)) != 0; }
  /// True when every field of `other` is in this set.
  constexpr bool contains(FieldMask other) const { return (other.bits_ & ~bits_) == 0; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr int count() const { return std::popcount(bits_); }
  constexpr std::uint16_t bits() const { return bits_; }
  constexpr FieldMask with(Field f) const { return from_bits(bits_ | bit_(f)); }
  constexpr FieldMask without(Field f) const { return from_bits(bits_ & ~bit_(f)); }
  constexpr FieldMask operator|(FieldMask o) const { return from_bits(bits_ | o.bits_); }
  constexpr FieldMask operator&(FieldMask o) const { return from_bits(bits_ & o.bits_); }
  constexpr bool operator==(const FieldMask&) const = default;
  /// Comma-separated names in kQuantities order, as parse() reads them ("" when empty).
  std::string names() const;

 private:
  static constexpr std::uint16_t bit_(Field f) {
    return static_cast<std::uint16_t>(1u << field_index(f));
  }
  std::uint16_t bits_ = 0;
};

}  // namespace tables
