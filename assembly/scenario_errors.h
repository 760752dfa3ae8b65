#pragma once
/// How the builders of assembly/ (and the experiment kinds running their models) report a model's own validation
/// error (common::ValidationError: a parameter rule, an unknown material, …) found while building from a scenario:
/// as one config::ScenarioError line that names the scenario file, e.g.
/// `touch.yaml: cantilever.stiffness (-0.2 N/m) must be > 0`.

#include <span>
#include <string>
#include <string_view>

#include "common/error.h"
#include "config/scenario.h"

namespace nanoteleop::assembly {

/// The file the scenario's first given key came from ("touch.yaml"), else "scenario" (defaults and --set only).
std::string ScenarioOrigin(const config::Scenario& scenario);

/// A parameter field a model's validation message starts with ("bouc_wen.b (…) must be …") and the scenario key that
/// sets it. `tied`: a second key the field's rule compares with, named instead when only it was given.
struct FieldKey {
  std::string_view field;
  std::string_view key;
  std::string_view tied = {};
};

/// When `message` starts with "<field> (" of an entry, throws scenario.Fail(key, message) (`<origin>: <key>:
/// <value>: <the model's message>`); returns otherwise.
void FailOnTheKeyOf(const config::Scenario& scenario, std::span<const FieldKey> keys, std::string_view message);

/// Returns build(); a ScenarioError passes through, a common::ValidationError about a field of `keys` becomes the
/// ScenarioError of its key (FailOnTheKeyOf), any other ScenarioError("<origin>: <message>").
template <typename Build>
auto AsScenarioError(const config::Scenario& scenario, Build&& build, std::span<const FieldKey> keys = {}) {
  try {
    return build();
  } catch (const config::ScenarioError&) {
    throw;
  } catch (const common::ValidationError& error) {
    FailOnTheKeyOf(scenario, keys, error.what());
    throw config::ScenarioError(ScenarioOrigin(scenario) + ": " + error.what());
  }
}

}  // namespace nanoteleop::assembly
