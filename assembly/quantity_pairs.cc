#include "assembly/quantity_pairs.h"

#include <algorithm>
#include <sstream>
#include <string>

#include "common/text.h"

namespace nanoteleop::assembly {
namespace {

// "60 nm 40 nm" → {"60 nm", "40 nm"}: a token starting a number opens a new quantity, others are its unit.
std::vector<std::string> SplitQuantities(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string token;
  while (in >> token) {
    const char c = token.front();
    const bool starts_number = (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
    if (starts_number || out.empty()) {
      out.push_back(token);
    } else {
      out.back() += " " + token;
    }
  }
  return out;
}

}  // namespace

std::vector<std::array<double, 2>> ParseQuantityPairs(const config::Scenario& scenario, std::string_view key,
                                                      common::Dimension dimension, const QuantityPairsFormat& format) {
  const std::string& text = scenario.GetText(key);
  std::vector<std::array<double, 2>> pairs;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(';', start), text.size());
    const std::string item(common::Trim(std::string_view(text).substr(start, end - start)));
    const std::string label = std::string(format.item) + " " + std::to_string(pairs.size() + 1);
    const std::vector<std::string> parts = SplitQuantities(item);
    if (parts.size() != 2) {
      scenario.Fail(key, label + " (\"" + item + "\") must be " + std::string(format.expected));
    }
    std::array<double, 2> pair{};
    for (std::size_t i = 0; i < 2; ++i) {
      std::string reason;
      try {
        const common::Quantity q = common::ParseQuantity(parts[i]);
        reason = common::DimensionMismatch(q, dimension);
        pair[i] = q.value;
      } catch (const common::QuantityError& error) {
        reason = error.what();
      }
      if (!reason.empty()) scenario.Fail(key, label + ": \"" + parts[i] + "\" " + reason);
    }
    pairs.push_back(pair);
    start = end + 1;
  }
  return pairs;
}

}  // namespace nanoteleop::assembly
