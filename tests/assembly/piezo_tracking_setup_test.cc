// assembly/piezo_tracking_setup.h: the piezo.z.* keys parse with their units into the z axis's fields (their
// defaults are the stage's), the piezo_tracking.* keys reach the command, and run.duration auto resolves to
// piezo_tracking.cycles periods.
#include "assembly/piezo_tracking_setup.h"

#include <gtest/gtest.h>

#include <string>

#include "actuators/piezo_stage.h"
#include "config/scenario_schema.h"

namespace nanoteleop::assembly {
namespace {

constexpr const char* kTracking = "experiment:\n  kind: piezo_tracking\n";

config::Scenario Load(const std::string& yaml) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlText(yaml, "s.yaml");
  return scenario;
}

TEST(PiezoTrackingSetup, DefaultsAreTheStageDefaults) {
  const actuators::PiezoAxisParams expected = actuators::MakeDefaultZAxisParams();
  const actuators::PiezoAxisParams z = BuildPiezoZAxisParams(Load(kTracking));
  // The defaults are written in decimal ("0.1 um/V"); parsing them is exact to 1 ulp.
  EXPECT_DOUBLE_EQ(z.hysteresis.piezo_gain, expected.hysteresis.piezo_gain);
  EXPECT_DOUBLE_EQ(z.hysteresis.a, expected.hysteresis.a);
  EXPECT_DOUBLE_EQ(z.hysteresis.b, expected.hysteresis.b);
  EXPECT_DOUBLE_EQ(z.hysteresis.gamma, expected.hysteresis.gamma);
  EXPECT_DOUBLE_EQ(z.creep.creep_factor, expected.creep.creep_factor);
  EXPECT_DOUBLE_EQ(z.creep.reference_time, expected.creep.reference_time);
  EXPECT_EQ(z.range_max, expected.range_max);
  EXPECT_EQ(z.dynamics.natural_frequency, expected.dynamics.natural_frequency);
}

TEST(PiezoTrackingSetup, KeysParseWithTheirUnitsIntoTheStageFields) {
  const actuators::PiezoAxisParams z = BuildPiezoZAxisParams(Load(std::string(kTracking) +
                                                            "piezo:\n  z:\n"
                                                            "    piezo_coefficient: 120 nm/V\n"
                                                            "    bouc_wen_a: 0.25\n"
                                                            "    bouc_wen_b: 30 1/kV\n"
                                                            "    bouc_wen_gamma: -0.004 1/V\n"
                                                            "    creep_factor: 2 %\n"
                                                            "    creep_reference_time: 50 ms\n"));
  // Unit conversions by powers of ten: a few ulps.
  EXPECT_DOUBLE_EQ(z.hysteresis.piezo_gain, 1.2e-7);
  EXPECT_DOUBLE_EQ(z.hysteresis.a, 0.25);
  EXPECT_DOUBLE_EQ(z.hysteresis.b, 0.03);
  EXPECT_DOUBLE_EQ(z.hysteresis.gamma, -0.004);
  EXPECT_DOUBLE_EQ(z.creep.creep_factor, 0.02);
  EXPECT_DOUBLE_EQ(z.creep.reference_time, 0.05);
}

TEST(PiezoTrackingSetup, CommandKeysReachTheSetupAndAutoDurationIsTheCycles) {
  const PiezoTrackingSetup setup = BuildPiezoTrackingSetup(
      Load(std::string(kTracking) + "piezo_tracking:\n  offset: 2 um\n  amplitude: 5 um\n  frequency: 2 Hz\n"
                                    "  cycles: 3\n  time_step: 200 us\n"));
  EXPECT_DOUBLE_EQ(setup.offset, 2e-6);
  EXPECT_DOUBLE_EQ(setup.amplitude, 5e-6);
  EXPECT_DOUBLE_EQ(setup.frequency, 2.0);
  EXPECT_DOUBLE_EQ(setup.time_step, 2e-4);
  EXPECT_DOUBLE_EQ(setup.duration_s, 1.5);  // 3 periods of 0.5 s
  EXPECT_EQ(setup.ticks, 7500);
  EXPECT_EQ(setup.stages.size(), 3u);
  config::Scenario given = Load(kTracking);
  given.ApplySet("run.duration=3 s");
  EXPECT_EQ(BuildPiezoTrackingSetup(given).duration_s, 3.0);
}

TEST(PiezoTrackingSetup, RefusalNamesTheKeyTheValueAndTheRule) {
  try {
    BuildPiezoTrackingSetup(Load(std::string(kTracking) + "piezo_tracking:\n  time_step: 10 ms\n"));
    ADD_FAILURE() << "a time step coarser than the command bins must be refused";
  } catch (const config::ScenarioError& error) {
    EXPECT_STREQ(error.what(), "s.yaml:4: piezo_tracking.time_step: 10 ms: must be at most 1/(200·frequency) (5 ms) "
                               "so that each branch covers the 100 command bins");
  }
}

}  // namespace
}  // namespace nanoteleop::assembly
