#pragma once
/// Names of the enums users write (docs/conventions.md, "Enumerations and their names"): one table of enumerator
/// and name pairs per enum gives its `XxxName` (NameOf) and `ParseXxx` (ParseName), and every ParseXxx refuses a
/// name it does not know with the same message, `<what> ("<name>") must be one of a, b, c` (MustBeOneOf).

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "common/error.h"

namespace nanoteleop::common {

/// `<what> ("<value>") must be one of a, b, c`, e.g. `fit.loss ("l3") must be one of none, huber, cauchy, soft_l1`.
std::string MustBeOneOf(std::string_view what, std::string_view value, std::span<const std::string_view> allowed);

template <typename Enum, std::size_t N>
using NameTable = std::array<std::pair<Enum, std::string_view>, N>;

/// The name of `value` in `table`; "unknown" for a value the table lacks (never for a complete table).
template <typename Enum, std::size_t N>
constexpr std::string_view NameOf(const NameTable<Enum, N>& table, Enum value) noexcept {
  for (const auto& [enumerator, name] : table) {
    if (enumerator == value) return name;
  }
  return "unknown";
}

/// The enumerator named `name`; nullopt for a name the table lacks.
template <typename Enum, std::size_t N>
constexpr std::optional<Enum> TryParseName(const NameTable<Enum, N>& table, std::string_view name) noexcept {
  for (const auto& [enumerator, known] : table) {
    if (known == name) return enumerator;
  }
  return std::nullopt;
}

/// The enumerator named `name`. Throws common::ValidationError(MustBeOneOf(what, name, the table's names)).
template <typename Enum, std::size_t N>
Enum ParseName(const NameTable<Enum, N>& table, std::string_view what, std::string_view name) {
  if (const std::optional<Enum> found = TryParseName(table, name)) return *found;
  std::array<std::string_view, N> names;
  for (std::size_t i = 0; i < N; ++i) names[i] = table[i].second;
  throw ValidationError(MustBeOneOf(what, name, names));
}

}  // namespace nanoteleop::common
