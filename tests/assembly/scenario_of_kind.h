#pragma once
// The default scenario of one experiment kind with some `--set` overrides, for the assembly tests.

#include <string>
#include <vector>

#include "config/scenario.h"
#include "config/scenario_schema.h"

namespace nanoteleop::assembly::test_support {

inline config::Scenario ScenarioOfKind(const std::string& kind, const std::vector<std::string>& sets = {}) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.ApplySet("experiment.kind=" + kind);
  for (const std::string& set : sets) scenario.ApplySet(set);
  return scenario;
}

}  // namespace nanoteleop::assembly::test_support
