#include "assembly/scenario_lists.h"

#include <algorithm>
#include <cstdio>

#include "common/text.h"

namespace nanoteleop::assembly {
namespace {

// The trimmed items of `key` between ','; an empty list or item is refused naming `noun` and what the items are
// (`items_are`: "controller names").
std::vector<std::string> SplitItems(const config::Scenario& scenario, std::string_view key, std::string_view noun,
                                    std::string_view items_are) {
  const std::string& text = scenario.GetText(key);
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    items.emplace_back(common::Trim(std::string_view(text).substr(start, end - start)));
    start = end + 1;
  }
  if (items.size() == 1 && items.front().empty()) scenario.Fail(key, "must name at least one " + std::string(noun));
  if (std::find(items.begin(), items.end(), "") != items.end()) {
    scenario.Fail(key, "must be a comma-separated list of " + std::string(items_are) + " without empty entries");
  }
  return items;
}

}  // namespace

std::string ExactNumberText(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::vector<std::string> ParseNameList(const config::Scenario& scenario, std::string_view key, std::string_view noun,
                                       std::span<const std::string> known) {
  std::vector<std::string> names;
  for (std::string& name : SplitItems(scenario, key, noun, std::string(noun) + " names")) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string expected;
      for (std::size_t i = 0; i < known.size(); ++i) expected += (i ? ", " : "") + known[i];
      scenario.Fail(key, "names an unknown " + std::string(noun) + " '" + name + "' (expected some of " + expected +
                             ")");
    }
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      scenario.Fail(key, "names the " + std::string(noun) + " '" + name + "' twice");
    }
    names.push_back(std::move(name));
  }
  return names;
}

std::vector<double> ParseQuantityList(const config::Scenario& scenario, std::string_view key, std::string_view noun,
                                      common::Dimension dimension) {
  std::vector<double> values;
  for (const std::string& item : SplitItems(scenario, key, noun, std::string(noun) + " values")) {
    const std::string label = std::string(noun) + " " + std::to_string(values.size() + 1) + " (\"" + item + "\")";
    std::string reason;
    double value = 0.0;
    try {
      const common::Quantity q = common::ParseQuantity(item);
      reason = common::DimensionMismatch(q, dimension);
      value = q.value;
    } catch (const common::QuantityError& error) {
      reason = error.what();
    }
    if (!reason.empty()) scenario.Fail(key, label + " " + reason);
    if (!values.empty() && !(value > values.back())) {
      scenario.Fail(key, label + " must be above the one before (the list is strictly ascending)");
    }
    values.push_back(value);
  }
  return values;
}

}  // namespace nanoteleop::assembly
