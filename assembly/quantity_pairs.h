#pragma once
/// The one syntax of a list of quantity pairs in a scenario text key: pairs "a b" separated by ';', each quantity
/// with its unit ("0 nm 0 nm; 60 nm 40 nm" for pushing.path, "1 s 0.2 s; 3 s 50 ms" for link.outages).

#include <array>
#include <string_view>
#include <vector>

#include "common/quantity.h"
#include "config/scenario.h"

namespace nanoteleop::assembly {

/// How ParseQuantityPairs names an item in its messages.
struct QuantityPairsFormat {
  std::string_view item;      ///< "vertex", "outage": messages say "vertex 2 …"
  std::string_view expected;  ///< what an item must be: "two lengths \"x y\", e.g. \"60 nm 0 nm\""
};

/// The pairs of `key` (SI), each quantity of `dimension`. Throws config::ScenarioError (scenario.Fail on `key`)
/// naming the item's number and text for an item that is not two quantities, and the quantity for a bad one.
std::vector<std::array<double, 2>> ParseQuantityPairs(const config::Scenario& scenario, std::string_view key,
                                                      common::Dimension dimension, const QuantityPairsFormat& format);

}  // namespace nanoteleop::assembly
