#include "assembly/scenario_errors.h"

namespace nanoteleop::assembly {

std::string ScenarioOrigin(const config::Scenario& scenario) {
  for (const auto& spec : scenario.schema()) {
    const std::string& origin = scenario.Source(spec.key).origin;
    if (origin != "default" && origin != "--set") return origin.substr(0, origin.rfind(':'));
  }
  return "scenario";
}

}  // namespace nanoteleop::assembly
