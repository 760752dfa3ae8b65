#include "assembly/scenario_errors.h"

namespace nanoteleop::assembly {

std::string ScenarioOrigin(const config::Scenario& scenario) {
  for (const auto& spec : scenario.schema()) {
    const std::string& origin = scenario.Source(spec.key).origin;
    if (origin != "default" && origin != "--set") return origin.substr(0, origin.rfind(':'));
  }
  return "scenario";
}

void FailOnTheKeyOf(const config::Scenario& scenario, std::span<const FieldKey> keys, std::string_view message) {
  for (const FieldKey& entry : keys) {
    if (!message.starts_with(entry.field) || message.substr(entry.field.size(), 2) != " (") continue;
    const bool tied_instead = !entry.tied.empty() && scenario.IsDefault(entry.key) && !scenario.IsDefault(entry.tied);
    scenario.Fail(tied_instead ? entry.tied : entry.key, message);
  }
}

}  // namespace nanoteleop::assembly
