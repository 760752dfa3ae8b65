#pragma once
/// Quantities with units, as users write them in scenario files and on the command line:
/// "20 nm", "6.5e-20 J", "13 kHz", "40 %", "20 deg", "0.2 N/m", "2 N·s/m", "25 °C".
///
/// Grammar:   quantity := number [unit]      unit := term {('*' | '·' | '/') term}
///            term     := [prefix] symbol ['^' integer | '²' | '³']
/// Everything after a '/' is in the denominator ("J/mol/K" = "J/(mol·K)"); parentheses are allowed after '/'.
/// Prefixes: y z a f p n u µ m c d k M G T. Symbols: m g s A K mol rad deg N J Pa Hz V C F W Ohm eV L M(molar)
/// min h %, and °C / degC (an offset, allowed only as the whole unit of a temperature).
///
/// Dimensions are checked: angle counts as its own dimension (so "20" for an angle is refused rather than
/// silently read as radians), percent is dimensionless.

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "common/error.h"

namespace nanoteleop::common {

/// Exponents of the SI base dimensions plus plane angle.
struct Dimension {
  // m, kg, s, A, K, mol, rad
  std::array<std::int8_t, 7> exponents{};

  constexpr bool operator==(const Dimension&) const = default;
  constexpr Dimension operator*(const Dimension& other) const {
    Dimension result;
    for (std::size_t i = 0; i < exponents.size(); ++i) {
      result.exponents[i] = static_cast<std::int8_t>(exponents[i] + other.exponents[i]);
    }
    return result;
  }
  constexpr Dimension Inverse() const {
    Dimension result;
    for (std::size_t i = 0; i < exponents.size(); ++i) {
      result.exponents[i] = static_cast<std::int8_t>(-exponents[i]);
    }
    return result;
  }
  constexpr Dimension operator/(const Dimension& other) const { return *this * other.Inverse(); }
  constexpr Dimension Pow(int power) const {
    Dimension result;
    for (std::size_t i = 0; i < exponents.size(); ++i) {
      result.exponents[i] = static_cast<std::int8_t>(exponents[i] * power);
    }
    return result;
  }
  constexpr bool IsDimensionless() const { return *this == Dimension{}; }
};

namespace dimensions {
inline constexpr Dimension kDimensionless{};
inline constexpr Dimension kLength{{1, 0, 0, 0, 0, 0, 0}};
inline constexpr Dimension kMass{{0, 1, 0, 0, 0, 0, 0}};
inline constexpr Dimension kTime{{0, 0, 1, 0, 0, 0, 0}};
inline constexpr Dimension kCurrent{{0, 0, 0, 1, 0, 0, 0}};
inline constexpr Dimension kTemperature{{0, 0, 0, 0, 1, 0, 0}};
inline constexpr Dimension kAmount{{0, 0, 0, 0, 0, 1, 0}};
inline constexpr Dimension kAngle{{0, 0, 0, 0, 0, 0, 1}};
inline constexpr Dimension kFrequency = kTime.Inverse();
inline constexpr Dimension kVelocity = kLength / kTime;
inline constexpr Dimension kForce = kMass * kLength / kTime.Pow(2);
inline constexpr Dimension kEnergy = kForce * kLength;
inline constexpr Dimension kPower = kEnergy / kTime;
inline constexpr Dimension kPressure = kForce / kLength.Pow(2);
inline constexpr Dimension kStiffness = kForce / kLength;          ///< also surface tension, J/m²
inline constexpr Dimension kDamping = kForce / kVelocity;          ///< N·s/m
inline constexpr Dimension kViscosity = kPressure * kTime;         ///< Pa·s
inline constexpr Dimension kDensity = kMass / kLength.Pow(3);
inline constexpr Dimension kCharge = kCurrent * kTime;
inline constexpr Dimension kVoltage = kPower / kCurrent;
inline constexpr Dimension kSurfaceChargeDensity = kCharge / kLength.Pow(2);
inline constexpr Dimension kMolarVolume = kLength.Pow(3) / kAmount;
inline constexpr Dimension kConcentration = kAmount / kLength.Pow(3);
inline constexpr Dimension kArea = kLength.Pow(2);
}  // namespace dimensions

/// A human-readable name of a dimension with its SI unit: "length (m)", "stiffness or surface tension (N/m)".
std::string DescribeDimension(const Dimension& dimension);
/// The SI unit symbol used in messages for a dimension: "m", "N/m", "kg·m^-3".
std::string SiUnitSymbol(const Dimension& dimension);

/// A parsed quantity: `value` in SI units of `dimension`; `has_unit` is false for a bare number.
struct Quantity {
  double value = 0.0;
  Dimension dimension{};
  bool has_unit = false;
};

/// Thrown when text is not a quantity or has the wrong dimension. Message is one line, user-facing.
class QuantityError : public ValidationError {
 public:
  using ValidationError::ValidationError;
};

/// Parses "number [unit]" into SI. Throws QuantityError with the reason (not prefixed by a field name).
Quantity ParseQuantity(std::string_view text);

/// Why `quantity` cannot stand for a value of dimension `expected`, or an empty string if it can:
/// `has no unit; expected a length (m), e.g. "20 nm"` or `is a force (N); expected a length (m), e.g. "20 nm"`.
std::string DimensionMismatch(const Quantity& quantity, const Dimension& expected);

/// Parses `text` and requires `expected`; returns the SI value. A bare number is accepted only when `expected`
/// is dimensionless. Errors read: `tip.radius: "20" has no unit; expected a length (m), e.g. "20 nm"`.
double ParseQuantityAs(std::string_view text, const Dimension& expected, std::string_view field_name);

}  // namespace nanoteleop::common
