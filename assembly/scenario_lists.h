#pragma once
/// The grid kinds' scenario text: the one syntax of a list in a text key, items separated by ','
/// ("force_reflecting, four_channel" for stability_map.controllers, "0 ms, 25 ms, 100 ms" for
/// delay_robustness.delays; surrounding blanks ignored), and the exact text of a cell's grid value.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/quantity.h"
#include "config/scenario.h"

namespace nanoteleop::assembly {

/// "%.17g" of `value`: the text with which a cell's scenario is given a grid value (ApplySet), so that it reads
/// back exactly that double.
std::string ExactNumberText(double value);

/// The names of `key` in the order given. Throws config::ScenarioError (scenario.Fail on `key`) for an empty list
/// or item, a name not in `known` ("names an unknown <noun> 'x' (expected some of a, b)") or a name given twice.
std::vector<std::string> ParseNameList(const config::Scenario& scenario, std::string_view key, std::string_view noun,
                                       std::span<const std::string> known);

/// The quantities of `key` (SI, each of `dimension`), strictly ascending. Throws config::ScenarioError naming the
/// item's number and text for an empty list or item, a bad quantity, or an item not above the one before.
std::vector<double> ParseQuantityList(const config::Scenario& scenario, std::string_view key, std::string_view noun,
                                      common::Dimension dimension);

}  // namespace nanoteleop::assembly
