#include "liveview/run_frames.h"

#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "config/scenario.h"
#include "config/scenario_schema.h"
#include "runner/runner.h"

namespace nanoteleop::liveview {
namespace {

namespace fs = std::filesystem;

// Runs experiments/<name>.yaml into a fresh directory, as `nanoteleop run` does; returns the run.
runner::RunResult RunInto(const std::string& name, const fs::path& dir) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlFile(std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/" + name + ".yaml");
  runner::RunOptions options;
  options.out_dir = dir.string();
  return runner::RunExperiment(scenario, options);
}

class RunFramesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nanoteleop-run-frames-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// log.csv writes 12 significant digits: a frame holds the run's value to that.
void ExpectLogged(double logged_text_value, double exact) {
  EXPECT_NEAR(logged_text_value, exact, 1e-11 * std::abs(exact) + 1e-300);
}

TEST_F(RunFramesTest, ATouchRunBecomesOneFramePerLoggedRowWithItsScene) {
  const runner::RunResult run = RunInto("teleoperated_touch", dir_ / "touch");
  const RunFrames frames = ReadRunFrames((dir_ / "touch").string());
  const std::vector<live::LiveFrame>& f = frames.recorded.frames;
  ASSERT_EQ(static_cast<long>(f.size()), run.rows);
  const auto gap = *run.log.Numbers("gap_m");
  const auto tip = *run.log.Numbers("tip_force_N");
  const auto felt = *run.log.Numbers("master_force_N");
  const auto hand_x = *run.log.Numbers("master_position_x_m");
  const auto energy = *run.log.Numbers("energy_observed_J");
  const auto contact = *run.log.Numbers("contact_state");
  bool jumped = false, contact_seen = false, attractive = false;
  for (std::size_t i = 0; i < f.size(); i += 97) {
    ExpectLogged(f[i].sample.gap_m, gap[i]);
    ExpectLogged(f[i].sample.f_T_S[2], tip[i]);
    ExpectLogged(f[i].sample.f_H_M[2], felt[i]);
    ExpectLogged(f[i].sample.p_MH[0], hand_x[i]);
    ExpectLogged(f[i].sample.energy_observed_J[2], energy[i]);
    EXPECT_EQ(f[i].sample.in_contact, contact[i] != 0.0);
  }
  for (const live::LiveFrame& frame : f) {
    jumped |= frame.contact == live::ContactState::kJumped;
    contact_seen |= frame.contact == live::ContactState::kContact;
    attractive |= frame.contact == live::ContactState::kAttractive;
  }
  EXPECT_TRUE(jumped && contact_seen && attractive);  // the touch jumps in, presses and pulls off
  EXPECT_TRUE(f.back().finished);
  EXPECT_FALSE(f.front().finished);
  EXPECT_EQ(frames.scene.title, "teleoperated_touch");
  EXPECT_DOUBLE_EQ(frames.scene.tip_radius_m, 20e-9);
  EXPECT_GT(frames.scene.cantilever_stiffness_N_per_m, 0.0);
  EXPECT_TRUE(frames.scene.fixture_path_m.empty());
  EXPECT_DOUBLE_EQ(f[0].force_scale, 1e8);
}

TEST_F(RunFramesTest, APushingRunCarriesTheParticleAndTheFixturePath) {
  const runner::RunResult run = RunInto("particle_pushing", dir_ / "push");
  const RunFrames frames = ReadRunFrames((dir_ / "push").string());
  ASSERT_EQ(static_cast<long>(frames.recorded.frames.size()), run.rows);
  const auto particle_x = *run.log.Numbers("particle_x_m");
  const live::LiveFrame& last = frames.recorded.frames.back();
  ExpectLogged(last.sample.p_PS[0], particle_x.back());
  EXPECT_GT(frames.scene.particle_radius_m, 0.0);
  EXPECT_GE(frames.scene.fixture_path_m.size(), 2u);
}

TEST_F(RunFramesTest, ARunWithoutAGapIsRefusedNamingTheColumn) {
  RunInto("piezo_hysteresis", dir_ / "piezo");
  try {
    ReadRunFrames((dir_ / "piezo").string());
    FAIL() << "expected a refusal";
  } catch (const common::ValidationError& error) {
    EXPECT_NE(std::string(error.what()).find("log.csv: column gap_m is missing"), std::string::npos) << error.what();
  }
  EXPECT_THROW(ReadRunFrames((dir_ / "absent").string()), common::IoError);
}

}  // namespace
}  // namespace nanoteleop::liveview
