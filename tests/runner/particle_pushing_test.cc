// The particle_pushing reference experiment (experiments/particle_pushing.yaml, issue 5 item 5.5): its summary is
// checked against the pushing-mode model of contact/particle_pushing.h recomputed here from the scenario's
// materials, and against the geometry of the path; plus one refusal test per scenario rule of the kind.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "config/scenario_schema.h"
#include "contact/particle_pushing.h"
#include "nanophysics/materials.h"
#include "runner/particle_pushing.h"
#include "runner/runner.h"
#include "runner/teleoperation.h"
#include "tests/runner/run_directory_test.h"

namespace nanoteleop::runner {
namespace {

namespace fs = std::filesystem;

config::Scenario PushingScenario() {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlFile(std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/particle_pushing.yaml");
  return scenario;
}

// The model's thresholds for the scenario, built here from the material table (not through the runner).
contact::PushingThresholds ModelThresholds(const config::Scenario& scenario) {
  contact::ParticlePushingSetup setup;
  setup.tip = nanophysics::FindMaterial(scenario.GetText("tip.material"));
  setup.particle = nanophysics::FindMaterial(scenario.GetText("particle.material"));
  setup.substrate = nanophysics::FindMaterial(scenario.GetText("sample.material"));
  setup.tip_radius = scenario.GetQuantity("tip.radius");
  setup.particle_radius = scenario.GetQuantity("particle.radius");
  setup.lateral_stiffness = scenario.GetQuantity("pushing.lateral_stiffness");
  setup.tip_particle_shear_strength = scenario.GetQuantity("pushing.tip_particle_shear_strength");
  setup.particle_substrate_shear_strength = scenario.GetQuantity("pushing.particle_substrate_shear_strength");
  setup.capillary = scenario.GetBoolean("interaction.capillary.enabled");
  return contact::CalcPushingThresholds(contact::MakeParticlePushingParams(setup),
                                        scenario.GetQuantity("pushing.tip_height"));
}

class ParticlePushingExperimentTest : public test_support::RunDirectoryTest {
 protected:
  void SetUp() override {
    RunDirectoryTest::SetUp();
  }
  std::string ReadHeader(const std::string& name) {
    std::ifstream in(root_ / name / "log.csv");
    std::string header;
    std::getline(in, header);
    return header;
  }
};

// The reference run slides on both segments, as the model predicts at h = 3 nm with the 40 % RH meniscus
// (F_slide 1.41 nN < F_roll 2.2 nN < F_stick 2.9 nN), pushes at exactly the sliding threshold, and leaves the
// particle within 3 nm of the target (measured 2.0 nm): the residual is what the operator's lean on the felt push
// misses (its static hand stiffness is an estimate) plus the encoder quantum (0.055 mm × α_p = 0.55 nm) per axis;
// the bound is Sitti's "few nanometers" positioning (docs/models.md §4).
TEST_F(ParticlePushingExperimentTest, ReferenceRunSlidesAlongThePathToTheTarget) {
  const config::Scenario scenario = PushingScenario();
  const contact::PushingThresholds t = ModelThresholds(scenario);
  ASSERT_EQ(t.mode, contact::PushingMode::kSliding);
  const nlohmann::json summary = Run(scenario, "reference");
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["segment_modes"], nlohmann::json::array({"sliding", "sliding"}));
  EXPECT_EQ(summary["predicted_mode"], "sliding");
  // The summary's thresholds are the model's (same closed forms: relative 1e-12).
  EXPECT_NEAR(summary["sliding_force_N"].get<double>(), t.sliding_force, 1e-12 * t.sliding_force);
  EXPECT_NEAR(summary["rolling_force_N"].get<double>(), t.rolling_force, 1e-12 * t.rolling_force);
  EXPECT_NEAR(summary["sticking_force_N"].get<double>(), t.sticking_force, 1e-12 * t.sticking_force);
  EXPECT_NEAR(summary["critical_force_N"].get<double>(), t.sliding_force, 1e-12 * t.sliding_force);
  // The push saturates at the critical force of the actual gap (≈ h less the vdW deflection of ~0.1 nm, which
  // changes F_slide by < 1 %: it depends on the load only, not on h).
  const double max_push = summary["max_push_force_N"].get<double>();
  EXPECT_LE(max_push, t.sliding_force * (1 + 1e-9));
  EXPECT_GE(max_push, 0.99 * t.sliding_force);
  const double error = summary["final_particle_position_error_m"].get<double>();
  EXPECT_LT(error, 3e-9);
  // The particle travelled the 100 nm of the path (60 + 40 nm), up to the final error and the sideways drift.
  EXPECT_NEAR(summary["particle_travel_m"].get<double>(), 100e-9,
              error + 2.0 * summary["max_particle_path_deviation_m"].get<double>());
  EXPECT_EQ(summary["rolled_angle_rad"].get<double>(), 0.0);
  // The felt push α_f·F_slide = 0.14 N stays inside the 3 N device.
  EXPECT_LT(summary["max_master_force_N"].get<double>(), 3.0);
  EXPECT_EQ(ReadHeader("reference").rfind("sequence,time_s,master_x_m,master_y_m,tip_x_m,tip_y_m,particle_x_m,"
                                          "particle_y_m,push_force_N,master_force_x_N,master_force_y_N,"
                                          "pushing_mode,segment",
                                          0),
            0u);
}

// The fixture pulls the operator's 4 nm sideways miss back toward the path: with it the tip's rms deviation is
// smaller than without (the hand's 333 N/m against the felt 500 N/m fixture: 0.4× in the static limit; measured
// 0.81 vs 2.2 nm).
TEST_F(ParticlePushingExperimentTest, FixtureReducesThePathDeviation) {
  config::Scenario with = PushingScenario();
  config::Scenario without = PushingScenario();
  without.ApplySet("pushing.fixture=false");
  const nlohmann::json a = Run(with, "fixture");
  const nlohmann::json b = Run(without, "free");
  EXPECT_EQ(b["fixture"], false);
  const double rms_with = a["tip_path_deviation_rms_m"].get<double>();
  const double rms_without = b["tip_path_deviation_rms_m"].get<double>();
  EXPECT_LT(rms_with, 0.5 * rms_without);
  EXPECT_LT(a["tip_path_deviation_max_m"].get<double>(), b["tip_path_deviation_max_m"].get<double>());
}

// A strongly bonded particle–substrate interface (τ_ps = 300 MPa: F_slide 4.2 nN > F_roll) rolls the particle;
// the rolled angle is its travel over R_p (rolling without slip of the centre).
TEST_F(ParticlePushingExperimentTest, StronglyBondedParticleRolls) {
  config::Scenario scenario = PushingScenario();
  scenario.ApplySet("pushing.particle_substrate_shear_strength=300 MPa");
  const contact::PushingThresholds t = ModelThresholds(scenario);
  ASSERT_EQ(t.mode, contact::PushingMode::kRolling);
  const nlohmann::json summary = Run(scenario, "rolling");
  EXPECT_EQ(summary["segment_modes"], nlohmann::json::array({"rolling", "rolling"}));
  // F_roll depends on h: the actual gap is h less the vdW deflection (≈ 0.13 nm), +0.3 %; 1 % covers it.
  EXPECT_LE(summary["max_push_force_N"].get<double>(), t.rolling_force * 1.01);
  EXPECT_GE(summary["max_push_force_N"].get<double>(), t.rolling_force);
  const double travel = summary["particle_travel_m"].get<double>();
  EXPECT_NEAR(summary["rolled_angle_rad"].get<double>(), travel / 14e-9, 1e-9 * travel / 14e-9);
  EXPECT_LT(summary["final_particle_position_error_m"].get<double>(), 3e-9);
}

// Pushed high on its side (h = 18 nm: the tangential demand F·sin θ outgrows the tip–particle friction first) the
// tip slips over the particle, which stays where it was: the final error is the whole start-to-target distance
// |(60, 40) nm| = 72.1 nm.
TEST_F(ParticlePushingExperimentTest, HighPushSticksAndTheParticleStays) {
  config::Scenario scenario = PushingScenario();
  scenario.ApplySet("pushing.tip_height=18 nm");
  const contact::PushingThresholds t = ModelThresholds(scenario);
  ASSERT_EQ(t.mode, contact::PushingMode::kSticking);
  const nlohmann::json summary = Run(scenario, "sticking");
  EXPECT_EQ(summary["segment_modes"][0], "sticking");
  EXPECT_NEAR(summary["final_particle_position_error_m"].get<double>(), std::hypot(60e-9, 40e-9), 1e-15);
  EXPECT_EQ(summary["particle_travel_m"].get<double>(), 0.0);
  EXPECT_LE(summary["max_push_force_N"].get<double>(), t.sticking_force * 1.01);  // F_stick(h): as for rolling
}

// Same scenario and seed: byte-identical log.
TEST_F(ParticlePushingExperimentTest, RerunIsByteIdentical) {
  config::Scenario scenario = PushingScenario();
  scenario.ApplySet("pushing.path=0 nm 0 nm; 20 nm 0 nm");
  Run(scenario, "a");
  Run(scenario, "b");
  const auto read = [&](const std::string& name) {
    std::ifstream in(root_ / name / "log.csv", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = read("a");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, read("b"));
}

// Replay drives the pushing loop with the logged operator input and reproduces every logged column.
TEST_F(ParticlePushingExperimentTest, ReplayFromTheLoggedOperatorInputMatches) {
  config::Scenario scenario = PushingScenario();
  scenario.ApplySet("pushing.path=0 nm 0 nm; 20 nm 0 nm");
  Run(scenario, "a");
  const ReplayReport report = ReplayExperiment((root_ / "a").string());
  EXPECT_TRUE(report.match) << report.message;
  EXPECT_EQ(report.input, "re-simulated from the logged operator input");
}

// One refusal per rule of the kind, with the message checked.
std::string Refusal(const std::string& assignment) {
  config::Scenario scenario = PushingScenario();
  scenario.ApplySet(assignment);
  try {
    ValidateExperiment(scenario);
  } catch (const config::ScenarioError& error) {
    return error.what();
  }
  return "accepted";
}

TEST(ParticlePushingRefusalTest, EachRuleIsRefusedWithItsMessage) {
  EXPECT_EQ(Refusal("pushing.path=0 nm 0 nm"),
            "--set: pushing.path: 0 nm 0 nm: must have 2 to 6 vertices \"x y\" separated by ';' (has 1)");
  EXPECT_EQ(Refusal("pushing.path=0 nm 0 nm; 60 nm"),
            "--set: pushing.path: 0 nm 0 nm; 60 nm: vertex 2 (\"60 nm\") must be two lengths \"x y\", e.g. "
            "\"60 nm 0 nm\"");
  EXPECT_EQ(Refusal("pushing.path=0 nm 0 nm; 60 0 nm"),
            "--set: pushing.path: 0 nm 0 nm; 60 0 nm: vertex 2: \"60\" has no unit; expected a length (m), e.g. "
            "\"20 nm\"");
  EXPECT_EQ(Refusal("pushing.path=0 nm 0 nm; 0 nm 0 nm"),
            "--set: pushing.path: 0 nm 0 nm; 0 nm 0 nm: vertex 2 must differ from the vertex before it (a segment "
            "needs a length)");
  EXPECT_EQ(Refusal("pushing.path=0 nm 0 nm; 1 nm 0 nm; 2 nm 0 nm; 3 nm 0 nm; 4 nm 0 nm; 5 nm 0 nm; 6 nm 0 nm"),
            "--set: pushing.path: 0 nm 0 nm; 1 nm 0 nm; 2 nm 0 nm; 3 nm 0 nm; 4 nm 0 nm; 5 nm 0 nm; 6 nm 0 nm: must "
            "have 2 to 6 vertices \"x y\" separated by ';' (has 7)");
  EXPECT_EQ(Refusal("pushing.tip_height=28 nm"),
            "--set: pushing.tip_height: 28 nm: must be < 2·particle.radius (28 nm): the tip would pass above the "
            "particle");
  const std::string material = Refusal("particle.material=unobtainium");
  EXPECT_EQ(material.rfind("--set: particle.material: unobtainium: unknown material \"unobtainium\"; known: ", 0),
            0u)
      << material;
  const std::string load = Refusal("pushing.tip_vertical_load=1 uN");
  EXPECT_NE(load.find("particle_pushing.tip_vertical_load (1 µN) must be <= the tip–particle friction that holds "
                      "the tip on the particle's side"),
            std::string::npos)
      << load;
}

}  // namespace
}  // namespace nanoteleop::runner
