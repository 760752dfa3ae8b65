// Every scenario shipped under experiments/ loads, validates and gives finite forces.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "nanophysics/materials.h"

#include "apps/forces_table.h"
#include "assembly/interaction_setup.h"
#include "config/scenario_schema.h"

namespace nanoteleop::apps {
namespace {

using assembly::BuildInteractionSetup;
using assembly::InteractionSetup;

TEST(ShippedScenariosTest, EachLoadsAndEvaluates) {
  const std::filesystem::path root = std::filesystem::path(NANOTELEOP_SOURCE_DIR) / "experiments";
  int count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    config::Scenario scenario(config::ScenarioSchema());
    ASSERT_NO_THROW(scenario.LoadYamlFile(entry.path().string()));
    const InteractionSetup setup = BuildInteractionSetup(scenario);
    const contact::TipSampleContact model(setup.params);
    for (double gap : {0.0, 0.5e-9, 1e-9, 5e-9}) {
      const ForceRow row = EvaluateForceRow(model, gap);
      EXPECT_TRUE(std::isfinite(row.total_approach) && std::isfinite(row.total_retract));
      // Adhesion always pulls: on retract at contact the total force is attractive in every shipped scenario.
      if (gap == 0.5e-9) {
        EXPECT_LT(row.total_retract, 0.0);
      }
    }
  }
  EXPECT_GE(count, 1) << "no scenarios found under experiments/";
}

TEST(ShippedDocsTest, EveryMaterialHasARowInDocsMaterials) {
  std::ifstream file(std::string(NANOTELEOP_SOURCE_DIR) + "/docs/materials.md");
  std::stringstream buffer;
  buffer << file.rdbuf();
  for (const auto name : nanophysics::MaterialNames()) {
    EXPECT_NE(buffer.str().find("| `" + std::string(name) + "` |"), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace nanoteleop::apps
