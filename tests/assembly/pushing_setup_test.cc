// assembly/pushing_setup.h: the pushing keys reach the session (path, particle plant, fixture, stage height), the
// touch script's keys do not (the pushing session has its own script and no clutch), and a refusal names the key,
// the value and the rule.
#include "assembly/pushing_setup.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/assembly/scenario_of_kind.h"

namespace nanoteleop::assembly {
namespace {

config::Scenario Pushing(const std::vector<std::string>& sets = {}) {
  return test_support::ScenarioOfKind("particle_pushing", sets);
}

TEST(PushingSetup, KeysReachTheSession) {
  const PushingSetup setup = BuildPushingSetup(
      Pushing({"pushing.path=0 nm 0 nm; 50 nm 0 nm", "pushing.tip_height=4 nm", "pushing.fixture_stiffness=0.8 N/m",
               "particle.radius=10 nm"}));
  ASSERT_EQ(setup.plan.particle_path.size(), 2u);
  EXPECT_DOUBLE_EQ(setup.plan.particle_path[1].x(), 50e-9);
  EXPECT_EQ(setup.params.slave.particle.initial_p_PS, setup.plan.particle_path[0]);
  EXPECT_TRUE(setup.params.slave.particle.enabled);
  EXPECT_DOUBLE_EQ(setup.params.slave.particle.model.particle_radius, 10e-9);
  EXPECT_DOUBLE_EQ(setup.stage_height, 4e-9);
  EXPECT_DOUBLE_EQ(setup.params.initial_p_ST.z(), 4e-9);
  EXPECT_DOUBLE_EQ(setup.params.master.path_fixture.stiffness, 0.8);
  EXPECT_TRUE(setup.params.master.path_fixture_enabled);
  // The script starts and ends with its holds; auto run.duration resolves to its length.
  EXPECT_EQ(setup.duration_s, setup.params.intention.duration());
  EXPECT_EQ(setup.params.duration_s, 0.0);
}

TEST(PushingSetup, TheTouchScriptKeysDoNotApply) {
  const PushingSetup reference = BuildPushingSetup(Pushing());
  const PushingSetup touch_keys =
      BuildPushingSetup(Pushing({"operator.touch.retract_strokes=7", "operator.touch.stroke_duration=9 s"}));
  EXPECT_TRUE(touch_keys.params.master.clutch.empty());
  EXPECT_EQ(touch_keys.duration_s, reference.duration_s);
}

TEST(PushingSetup, RefusalsNameTheKeyTheValueAndTheRule) {
  try {
    BuildPushingSetup(Pushing({"pushing.path=0 nm 0 nm; 60 nm"}));
    ADD_FAILURE() << "a vertex with one coordinate must be refused";
  } catch (const config::ScenarioError& error) {
    EXPECT_STREQ(error.what(),
                 "--set: pushing.path: 0 nm 0 nm; 60 nm: vertex 2 (\"60 nm\") must be two lengths \"x y\", e.g. "
                 "\"60 nm 0 nm\"");
  }
  try {
    BuildPushingSetup(Pushing({"particle.radius=1 nm"}));
    ADD_FAILURE() << "a tip height above the particle must be refused";
  } catch (const config::ScenarioError& error) {
    EXPECT_STREQ(error.what(), "default: pushing.tip_height: 3 nm: must be < 2·particle.radius (2 nm): the tip would "
                               "pass above the particle");
  }
  // A rule of the particle plant the schema does not imply is refused on the key that sets the field.
  try {
    BuildPushingSetup(Pushing({"pushing.tip_vertical_load=1 uN"}));
    ADD_FAILURE() << "a load that pushes the tip off the particle's side must be refused";
  } catch (const config::ScenarioError& error) {
    const std::string expected =
        "--set: pushing.tip_vertical_load: 1 uN: particle_pushing.tip_vertical_load (1 µN) must be <= the "
        "tip–particle friction";
    EXPECT_EQ(std::string(error.what()).substr(0, expected.size()), expected);
  }
}

}  // namespace
}  // namespace nanoteleop::assembly
