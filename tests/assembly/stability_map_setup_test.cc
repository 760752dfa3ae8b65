// assembly/stability_map_setup.h: the stability_map.* keys reach the grid, a cell's scenario carries the cell's
// controller, scales and duration into its session, and refusals name the key, the value and the rule.
#include "assembly/stability_map_setup.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/assembly/scenario_of_kind.h"

namespace nanoteleop::assembly {
namespace {

config::Scenario Map(const std::vector<std::string>& sets = {}) {
  return test_support::ScenarioOfKind("stability_map", sets);
}

TEST(StabilityMapSetup, KeysReachTheGridAndTheCellSession) {
  const config::Scenario scenario =
      Map({"stability_map.controllers=virtual_coupling, force_reflecting", "stability_map.force_scale_min=1e7",
           "stability_map.force_scale_max=1e9", "stability_map.force_scale_count=3",
           "stability_map.position_scale_count=1", "stability_map.passivity_tolerance=2e-6 J",
           "stability_map.duration=1.5 s"});
  const StabilityMapGrid grid = BuildStabilityMapGrid(scenario);
  EXPECT_EQ(grid.controllers, (std::vector<std::string>{"virtual_coupling", "force_reflecting"}));
  ASSERT_EQ(grid.force_scales.size(), 3u);
  EXPECT_EQ(grid.force_scales.front(), 1e7);
  EXPECT_DOUBLE_EQ(grid.force_scales[1], 1e8);  // 1e7·100^(1/2): pow's rounding, a few ulps
  EXPECT_EQ(grid.force_scales.back(), 1e9);
  ASSERT_EQ(grid.position_scales.size(), 1u);

  const config::Scenario cell =
      MakeStabilityMapCellScenario(scenario, "virtual_coupling", 1e9, grid.position_scales[0], grid.cell_duration_s);
  const session::SessionParams params = BuildStabilityMapCellParams(cell, grid);
  EXPECT_EQ(params.controller.kind, teleop::ControllerKind::kVirtualCoupling);
  EXPECT_EQ(params.scaling.scale_factors.master_newtons_per_tip_newton.z(), 1e9);
  EXPECT_EQ(params.duration_s, 1.5);
  EXPECT_EQ(params.passivity_tolerance_J, 2e-6);
  EXPECT_EQ(DescribeStabilityMapCell("virtual_coupling", 1e9, 1e-6),
            "stability_map cell virtual_coupling, α_f = 1000000000, α_p = 9.9999999999999995e-07");
}

TEST(StabilityMapSetup, RefusalsNameTheKeyTheValueAndTheRule) {
  const auto refusal = [](const config::Scenario& scenario) -> std::string {
    try {
      BuildStabilityMapGrid(scenario);
    } catch (const config::ScenarioError& error) {
      return error.what();
    }
    return "";
  };
  EXPECT_EQ(refusal(Map({"stability_map.controllers=force_reflecting, teleport"})),
            "--set: stability_map.controllers: force_reflecting, teleport: names an unknown controller 'teleport' "
            "(expected some of force_reflecting, position_position, four_channel, virtual_coupling)");
  EXPECT_EQ(refusal(Map({"run.duration=2 s"})),
            "--set: run.duration: 2 s: must be auto for experiment.kind = stability_map (stability_map.duration sets "
            "each cell's duration)");
}

}  // namespace
}  // namespace nanoteleop::assembly
