#pragma once
/// How the builders of assembly/ (and the experiment kinds running their models) report a model's own validation
/// error (common::ValidationError: a parameter rule, an unknown material, …) found while building from a scenario:
/// as one config::ScenarioError line that names the scenario file, e.g.
/// `touch.yaml: cantilever.stiffness (-0.2 N/m) must be > 0`.

#include <string>

#include "common/error.h"
#include "config/scenario.h"

namespace nanoteleop::assembly {

/// The file the scenario's first given key came from ("touch.yaml"), else "scenario" (defaults and --set only).
std::string ScenarioOrigin(const config::Scenario& scenario);

/// Returns build(); a ScenarioError passes through, any other common::ValidationError becomes
/// ScenarioError("<origin>: <message>").
template <typename Build>
auto AsScenarioError(const config::Scenario& scenario, Build&& build) {
  try {
    return build();
  } catch (const config::ScenarioError&) {
    throw;
  } catch (const common::ValidationError& error) {
    throw config::ScenarioError(ScenarioOrigin(scenario) + ": " + error.what());
  }
}

}  // namespace nanoteleop::assembly
