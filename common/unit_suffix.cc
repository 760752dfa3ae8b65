#include "common/unit_suffix.h"

#include <vector>

#include "common/text.h"

namespace nanoteleop::common {
namespace {

struct Factor {
  std::string symbol;
  int power = 1;
};

// "m^2", "m²", "s^-1", "V" → symbol and power; the power's sign says which side of the quotient it stands on.
Factor ParseFactor(std::string_view text) {
  Factor factor;
  if (const std::size_t caret = text.find('^'); caret != std::string_view::npos) {
    factor.symbol = std::string(text.substr(0, caret));
    factor.power = static_cast<int>(ParseInteger(text.substr(caret + 1)).value_or(1));
    return factor;
  }
  if (text.size() >= 2 && text.substr(text.size() - 2) == "\xC2\xB2") {
    factor.power = 2;
    text.remove_suffix(2);
  } else if (text.size() >= 2 && text.substr(text.size() - 2) == "\xC2\xB3") {
    factor.power = 3;
    text.remove_suffix(2);
  }
  factor.symbol = std::string(text);
  return factor;
}

// The factors of a product: separated by '*', '·' (U+00B7) or spaces.
std::vector<std::string_view> SplitProduct(std::string_view text) {
  std::vector<std::string_view> factors;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const bool end = i == text.size();
    const bool middle_dot = !end && text.substr(i, 2) == "\xC2\xB7";
    if (end || text[i] == '*' || text[i] == ' ' || middle_dot) {
      if (i > start) factors.push_back(text.substr(start, i - start));
      if (middle_dot) ++i;
      start = i + 1;
    }
  }
  return factors;
}

std::string Join(const std::vector<Factor>& factors) {
  std::string out;
  for (const Factor& f : factors) {
    if (!out.empty()) out.push_back('_');
    out.append(f.symbol);
    if (f.power != 1) out.append(std::to_string(f.power));
  }
  return out;
}

}  // namespace

std::string UnitSuffix(std::string_view unit) {
  unit = Trim(unit);
  std::vector<Factor> numerator;
  std::vector<Factor> denominator;
  bool below = false;  // after a '/'
  for (const std::string_view part : SplitFields(unit, '/')) {
    for (const std::string_view text : SplitProduct(part)) {
      Factor factor = ParseFactor(text);
      if (factor.symbol == "1") continue;
      const bool inverse = below != (factor.power < 0);
      if (factor.power < 0) factor.power = -factor.power;
      (inverse ? denominator : numerator).push_back(std::move(factor));
    }
    below = true;
  }
  if (numerator.empty() && denominator.empty()) return "";
  std::string suffix;
  if (!numerator.empty()) suffix.append("_").append(Join(numerator));
  if (!denominator.empty()) suffix.append("_per_").append(Join(denominator));
  return suffix;
}

}  // namespace nanoteleop::common
