#include "runner/experiment_kinds.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "config/scenario_schema.h"

namespace nanoteleop::runner {
namespace {


// The schema's choice list of experiment.kind and the registry name the same kinds in the same order, and every
// kind has all of its parts.
TEST(ExperimentKindsTest, RegistryMatchesTheSchemaChoices) {
  std::vector<std::string> schema_kinds;
  for (const config::KeySpec& spec : config::ScenarioSchema()) {
    if (spec.key == "experiment.kind") schema_kinds = spec.choices;
  }
  std::vector<std::string> registry_kinds;
  std::set<std::string> plot_files;
  for (const ExperimentKind& kind : ExperimentKinds()) {
    registry_kinds.emplace_back(kind.name);
    EXPECT_NE(kind.validate, nullptr) << kind.name;
    EXPECT_NE(kind.run, nullptr) << kind.name;
    EXPECT_NE(kind.describe_derived_values, nullptr) << kind.name;
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(NANOTELEOP_SOURCE_DIR) / "scripts" / "plots" /
                                        std::string(kind.plot_script)))
        << kind.plot_script;
    plot_files.emplace(kind.plot_file);
  }
  EXPECT_EQ(registry_kinds, schema_kinds);
  EXPECT_EQ(plot_files.size(), registry_kinds.size());  // no two kinds overwrite each other's plot
}

// Each shipped experiment file is found in the registry under its own kind, validates, and its derived values
// include the cantilever stiffness when it runs the slave plant (piezo_tracking does not).
TEST(ExperimentKindsTest, ShippedExperimentsDispatchToTheirKind) {
  std::set<std::string> seen;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(NANOTELEOP_SOURCE_DIR) /
                                                               "experiments")) {
    if (entry.path().extension() != ".yaml") continue;
    config::Scenario scenario(config::ScenarioSchema());
    scenario.LoadYamlFile(entry.path().string());
    const ExperimentKind& kind = FindExperimentKind(scenario);
    EXPECT_EQ(kind.name, scenario.GetChoice("experiment.kind")) << entry.path();
    kind.validate(scenario);
    DerivedValueNotes notes;
    kind.describe_derived_values(scenario, notes);
    const bool plant = kind.name != "piezo_tracking";
    EXPECT_EQ(notes.count("cantilever.stiffness") == 1, plant && scenario.GetRawText("cantilever.stiffness") == "auto")
        << entry.path();
    seen.emplace(kind.name);
  }
  EXPECT_EQ(seen.size(), ExperimentKinds().size());  // every kind has a shipped experiment
}

}  // namespace
}  // namespace nanoteleop::runner
