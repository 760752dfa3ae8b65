#include "common/quantity.h"

#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "common/physical_constants.h"
#include "common/text.h"

namespace nanoteleop::common {
namespace {

namespace d = dimensions;

struct UnitSymbol {
  std::string_view symbol;
  double factor;  // SI value of one unit
  Dimension dimension;
  bool takes_prefix;
};

constexpr double kDegree = kPi / 180.0;

const std::vector<UnitSymbol>& UnitTable() {
  static const std::vector<UnitSymbol> table = {
      {"m", 1.0, d::kLength, true},
      {"g", 1e-3, d::kMass, true},
      {"s", 1.0, d::kTime, true},
      {"min", 60.0, d::kTime, false},
      {"h", 3600.0, d::kTime, false},
      {"A", 1.0, d::kCurrent, true},
      {"K", 1.0, d::kTemperature, true},
      {"mol", 1.0, d::kAmount, true},
      {"rad", 1.0, d::kAngle, true},
      {"deg", kDegree, d::kAngle, false},
      {"°", kDegree, d::kAngle, false},
      {"N", 1.0, d::kForce, true},
      {"J", 1.0, d::kEnergy, true},
      {"eV", kElementaryCharge, d::kEnergy, true},
      {"W", 1.0, d::kPower, true},
      {"Pa", 1.0, d::kPressure, true},
      {"Hz", 1.0, d::kFrequency, true},
      {"V", 1.0, d::kVoltage, true},
      {"C", 1.0, d::kCharge, true},
      {"F", 1.0, d::kCharge / d::kVoltage, true},
      {"Ohm", 1.0, d::kVoltage / d::kCurrent, true},
      {"L", 1e-3, d::kLength.Pow(3), true},
      {"M", 1e3, d::kConcentration, true},  // molar, mol/L (mM, uM)
      {"%", 1e-2, d::kDimensionless, false},
      {"1", 1.0, d::kDimensionless, false},
  };
  return table;
}

struct Prefix {
  std::string_view symbol;
  double factor;
};

constexpr Prefix kPrefixes[] = {{"y", 1e-24}, {"z", 1e-21}, {"a", 1e-18}, {"f", 1e-15}, {"p", 1e-12},
                                {"n", 1e-9},  {"u", 1e-6},  {"m", 1e-3},  {"c", 1e-2},  {"d", 1e-1},
                                {"k", 1e3},   {"M", 1e6},   {"G", 1e9},   {"T", 1e12}};

// Maps the Unicode spellings users type to the ASCII grammar. Built by scanning rather than
// std::string::replace, which trips GCC 12's -Wrestrict false positive (PR 105651).
std::string Normalise(std::string_view unit) {
  static constexpr std::pair<std::string_view, std::string_view> kSpellings[] = {
      {"\xC2\xB7", "*"},                 // ·
      {"\xE2\x8B\x85", "*"},            // ⋅
      {"\xE2\x81\xBB\xC2\xB9", "^-1"},  // ⁻¹
      {"\xE2\x81\xBB\xC2\xB2", "^-2"},  // ⁻²
      {"\xE2\x81\xBB\xC2\xB3", "^-3"},  // ⁻³
      {"\xC2\xB2", "^2"},                // ²
      {"\xC2\xB3", "^3"},                // ³
      {"\xC2\xB5", "u"},                 // µ (micro sign)
      {"\xCE\xBC", "u"},                 // μ (Greek mu)
      {"\xCE\xA9", "Ohm"},               // Ω
  };
  std::string text;
  text.reserve(unit.size() + 8);
  std::size_t i = 0;
  while (i < unit.size()) {
    bool replaced = false;
    for (const auto& [from, to] : kSpellings) {
      if (unit.substr(i, from.size()) == from) {
        text.append(to);
        i += from.size();
        replaced = true;
        break;
      }
    }
    if (!replaced) text.push_back(unit[i++]);
  }
  return text;
}

std::optional<UnitSymbol> LookUpSymbol(std::string_view symbol) {
  for (const auto& unit : UnitTable()) {
    if (unit.symbol == symbol) return unit;
  }
  for (const auto& prefix : kPrefixes) {
    if (symbol.size() > prefix.symbol.size() && symbol.substr(0, prefix.symbol.size()) == prefix.symbol) {
      const auto rest = symbol.substr(prefix.symbol.size());
      for (const auto& unit : UnitTable()) {
        if (unit.takes_prefix && unit.symbol == rest) {
          UnitSymbol scaled = unit;
          scaled.factor *= prefix.factor;
          return scaled;
        }
      }
    }
  }
  return std::nullopt;
}

[[noreturn]] void Fail(std::string message) { throw QuantityError(std::move(message)); }

// Parses a unit expression; returns (factor to SI, dimension).
std::pair<double, Dimension> ParseUnit(std::string_view original) {
  const std::string unit = Normalise(original);
  double factor = 1.0;
  Dimension dimension{};
  bool in_denominator = false;
  std::size_t i = 0;
  bool expect_term = true;
  while (i < unit.size()) {
    const char c = unit[i];
    if (c == ' ' || c == '*' || c == '(' || c == ')') {
      ++i;
      continue;
    }
    if (c == '/') {
      in_denominator = true;
      expect_term = true;
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < unit.size() && unit[end] != ' ' && unit[end] != '*' && unit[end] != '/' && unit[end] != '^' &&
           unit[end] != '(' && unit[end] != ')') {
      ++end;
    }
    const std::string_view symbol(unit.data() + i, end - i);
    int power = 1;
    if (end < unit.size() && unit[end] == '^') {
      std::size_t exponent_end = end + 1;
      if (exponent_end < unit.size() && (unit[exponent_end] == '-' || unit[exponent_end] == '+')) ++exponent_end;
      while (exponent_end < unit.size() && unit[exponent_end] >= '0' && unit[exponent_end] <= '9') ++exponent_end;
      const char* first = unit.data() + end + 1;
      if (*first == '+') ++first;
      const auto [ptr, ec] = std::from_chars(first, unit.data() + exponent_end, power);
      if (ec != std::errc() || ptr != unit.data() + exponent_end) {
        Fail("bad exponent in unit \"" + std::string(original) + "\"");
      }
      end = exponent_end;
    }
    const auto found = LookUpSymbol(symbol);
    if (!found) Fail("unknown unit \"" + std::string(symbol) + "\"");
    const int signed_power = in_denominator ? -power : power;
    factor *= std::pow(found->factor, signed_power);
    dimension = dimension * found->dimension.Pow(signed_power);
    expect_term = false;
    i = end;
  }
  if (expect_term) Fail("incomplete unit \"" + std::string(original) + "\"");
  return {factor, dimension};
}

struct NamedDimension {
  Dimension dimension;
  std::string_view name;
  std::string_view unit;
  std::string_view example;
};

const std::vector<NamedDimension>& NamedDimensions() {
  static const std::vector<NamedDimension> names = {
      {d::kDimensionless, "dimensionless number", "", "0.4"},
      {d::kLength, "length", "m", "20 nm"},
      {d::kMass, "mass", "kg", "1 ng"},
      {d::kTime, "time", "s", "1 ms"},
      {d::kTemperature, "temperature", "K", "298 K"},
      {d::kAngle, "angle", "rad", "20 deg"},
      {d::kFrequency, "frequency", "Hz", "13 kHz"},
      {d::kVelocity, "velocity", "m/s", "100 nm/s"},
      {d::kForce, "force", "N", "1 nN"},
      {d::kEnergy, "energy", "J", "6.5e-20 J"},
      {d::kPower, "power", "W", "1 mW"},
      {d::kPressure, "pressure or modulus", "Pa", "72 GPa"},
      {d::kStiffness, "stiffness or surface tension", "N/m", "0.2 N/m"},
      {d::kDamping, "damping", "N*s/m", "2 N*s/m"},
      {d::kViscosity, "viscosity", "Pa*s", "1 mPa*s"},
      {d::kDensity, "density", "kg/m^3", "2330 kg/m^3"},
      {d::kVoltage, "voltage", "V", "1 V"},
      {d::kCharge, "charge", "C", "1e-19 C"},
      {d::kSurfaceChargeDensity, "surface charge density", "C/m^2", "0.01 C/m^2"},
      {d::kMolarVolume, "molar volume", "m^3/mol", "18e-6 m^3/mol"},
      {d::kConcentration, "concentration", "mol/m^3", "10 mM"},
      {d::kArea, "area", "m^2", "1 um^2"},
      {d::kCurrent, "current", "A", "1 mA"},
      {d::kAmount, "amount of substance", "mol", "1 mol"},
      {d::kAngle.Inverse(), "per angle", "1/rad", "1 1/rad"},
      {d::kVoltage.Inverse(), "per volt", "1/V", "0.01 1/V"},
      {d::kLength / d::kVoltage, "length per volt", "m/V", "0.1 um/V"},
  };
  return names;
}

const NamedDimension* FindNamed(const Dimension& dimension) {
  for (const auto& named : NamedDimensions()) {
    if (named.dimension == dimension) return &named;
  }
  return nullptr;
}

}  // namespace

std::string SiUnitSymbol(const Dimension& dimension) {
  if (const auto* named = FindNamed(dimension)) return std::string(named->unit);
  static constexpr std::string_view kBase[] = {"m", "kg", "s", "A", "K", "mol", "rad"};
  std::string text;
  for (std::size_t i = 0; i < dimension.exponents.size(); ++i) {
    const int exponent = dimension.exponents[i];
    if (exponent == 0) continue;
    if (!text.empty()) text += "*";
    text += kBase[i];
    if (exponent != 1) {
      text.push_back('^');
      text.append(std::to_string(exponent));
    }
  }
  return text;
}

std::string DescribeDimension(const Dimension& dimension) {
  if (const auto* named = FindNamed(dimension)) {
    if (named->unit.empty()) return std::string(named->name);
    return std::string(named->name) + " (" + std::string(named->unit) + ")";
  }
  return "quantity in " + SiUnitSymbol(dimension);
}

Quantity ParseQuantity(std::string_view text) {
  const std::string_view trimmed = Trim(text);
  if (trimmed.empty()) Fail("empty value; expected a number with a unit");
  const char* first = trimmed.data();
  const char* last = trimmed.data() + trimmed.size();
  if (*first == '+') ++first;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) Fail("number out of range in \"" + std::string(trimmed) + "\"");
  if (ec != std::errc() || ptr == first) Fail("\"" + std::string(trimmed) + "\" is not a number with a unit");
  if (!std::isfinite(value)) Fail("\"" + std::string(trimmed) + "\" is not a finite number");
  const std::string_view unit = Trim(std::string_view(ptr, static_cast<std::size_t>(last - ptr)));
  if (unit.empty()) return Quantity{value, Dimension{}, false};
  if (unit == "\xC2\xB0" "C" || unit == "degC") {
    return Quantity{value + kZeroCelsius, d::kTemperature, true};
  }
  try {
    const auto [factor, dimension] = ParseUnit(unit);
    return Quantity{value * factor, dimension, true};
  } catch (const QuantityError& error) {
    Fail(std::string(error.what()) + " in \"" + std::string(trimmed) + "\"");
  }
}

std::string DimensionMismatch(const Quantity& quantity, const Dimension& expected) {
  const auto* named = FindNamed(expected);
  const std::string expectation =
      "expected " +
      (expected.IsDimensionless() ? std::string("a dimensionless number") : "a " + DescribeDimension(expected)) +
      (named ? ", e.g. \"" + std::string(named->example) + "\"" : std::string());
  if (!quantity.has_unit && !expected.IsDimensionless()) return "has no unit; " + expectation;
  if (quantity.dimension != expected) return "is a " + DescribeDimension(quantity.dimension) + "; " + expectation;
  return {};
}

double ParseQuantityAs(std::string_view text, const Dimension& expected, std::string_view field_name) {
  const std::string field(field_name);
  Quantity quantity;
  try {
    quantity = ParseQuantity(text);
  } catch (const QuantityError& error) {
    Fail(field + ": " + error.what());
  }
  const std::string mismatch = DimensionMismatch(quantity, expected);
  if (!mismatch.empty()) Fail(field + ": \"" + std::string(Trim(text)) + "\" " + mismatch);
  return quantity.value;
}

}  // namespace nanoteleop::common
