// The x and y columns of the teleoperation log (runner/teleoperation.cc, docs/run.md): each equals the x or y of
// the session sample of its tick, and the hand's x travels the touch script's lateral offset during the approach.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "assembly/teleoperation_setup.h"
#include "config/scenario_schema.h"
#include "runner/runner.h"
#include "session/session.h"

namespace nanoteleop::runner {
namespace {

config::Scenario Touch(double duration_s) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlFile(std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/teleoperated_touch.yaml");
  scenario.ApplySet("run.duration=" + std::to_string(duration_s) + " s");
  scenario.ApplySet("logging.every=1");
  return scenario;
}

// Every row of the new columns against a session stepped alongside from the same scenario: the logged doubles are
// the sample's x and y exactly (the log keeps them in memory as computed).
TEST(TeleoperationLog, XYColumnsAreTheSessionSamplesXY) {
  const config::Scenario scenario = Touch(2.0);
  const RunResult run = RunExperimentInMemory(scenario, RunOptions{});
  ASSERT_TRUE(run.ok) << run.message;
  session::Session session(assembly::BuildTeleoperationSetup(scenario).params);
  using Vector = std::array<double, 3> session::SessionSample::*;
  const std::vector<std::pair<std::string, Vector>> channels = {
      {"master_position", &session::SessionSample::p_MH},
      {"slave_position", &session::SessionSample::p_ST},
      {"slave_reference", &session::SessionSample::p_ST_reference},
      {"tip_force", &session::SessionSample::f_T_S},
      {"master_force", &session::SessionSample::f_H_M},
  };
  ASSERT_EQ(run.log.rows(), 2000u);
  for (std::size_t row = 0; row < run.log.rows(); ++row) {
    const session::SessionSample& sample = session.Step();
    for (const auto& [name, member] : channels) {
      const std::string unit = name.find("force") != std::string::npos ? "N" : "m";
      for (std::size_t axis = 0; axis < 2; ++axis) {
        const std::string column = name + (axis == 0 ? "_x_" : "_y_") + unit;
        const auto values = run.log.Numbers(column);
        ASSERT_TRUE(values.has_value()) << column;
        ASSERT_EQ((*values)[row], (sample.*member)[axis]) << column << " row " << row;
      }
    }
  }
}

// controller.force_feedback = local_model adds local_model_force_z_N and local_model_gradient_z_N_per_m after the
// kind's columns, before the link columns, each the sample's f̂_T_S.z and G_z; with the default (measured) they
// are absent, so a reference log keeps its columns.
TEST(TeleoperationLog, LocalModelColumnsOnlyWithTheLocalModel) {
  const RunResult measured = RunExperimentInMemory(Touch(0.5), RunOptions{});
  ASSERT_TRUE(measured.ok) << measured.message;
  EXPECT_FALSE(measured.log.Find("local_model_force_z_N").has_value());
  EXPECT_FALSE(measured.log.Find("local_model_gradient_z_N_per_m").has_value());

  config::Scenario scenario = Touch(2.0);
  scenario.ApplySet("controller.force_feedback=local_model");
  const RunResult run = RunExperimentInMemory(scenario, RunOptions{});
  ASSERT_TRUE(run.ok) << run.message;
  const std::optional<std::size_t> force = run.log.Find("local_model_force_z_N");
  ASSERT_TRUE(force.has_value());
  EXPECT_EQ(*force + 1, *run.log.Find("local_model_gradient_z_N_per_m"));
  EXPECT_EQ(*force + 2, *run.log.Find("link_command_sent"));
  EXPECT_EQ(*force, *measured.log.Find("link_command_sent"));
  session::Session session(assembly::BuildTeleoperationSetup(scenario).params);
  const auto forces = *run.log.Numbers("local_model_force_z_N");
  const auto gradients = *run.log.Numbers("local_model_gradient_z_N_per_m");
  ASSERT_EQ(run.log.rows(), 2000u);
  bool gradient_seen = false;
  for (std::size_t row = 0; row < run.log.rows(); ++row) {
    const session::SessionSample& sample = session.Step();
    ASSERT_EQ(forces[row], sample.f_T_S_model[2]) << "row " << row;
    ASSERT_EQ(gradients[row], sample.model_gradient[2]) << "row " << row;
    gradient_seen |= sample.model_gradient[2] != 0.0;
  }
  EXPECT_TRUE(gradient_seen);  // the approach and the jump-in give the fit a slope
}

// The touch script moves the intended hand 3 mm along x during the approach (0.2 s to 1 s) and holds it through
// the press; y stays 0. The handle ends 5 % short of the intention (2.85 mm logged),
// hence the 10 % tolerance; at α_p lateral = 1e-5 the stage follows by α_p times the handle's travel.
TEST(TeleoperationLog, HandXMovesByTheLateralOffsetOfTheApproach) {
  const RunResult run = RunExperimentInMemory(Touch(2.0), RunOptions{});
  ASSERT_TRUE(run.ok) << run.message;
  const auto x = *run.log.Numbers("master_position_x_m");
  const auto y = *run.log.Numbers("master_position_y_m");
  const auto stage_x = *run.log.Numbers("slave_position_x_m");
  const std::size_t start = 100;  // 0.1 s, in the initial hold
  const std::size_t pressed = 1900;  // 1.9 s, in the press
  EXPECT_NEAR(x[start], 0.0, 1e-5);
  EXPECT_NEAR(x[pressed] - x[start], 3e-3, 0.1 * 3e-3);
  EXPECT_NEAR(stage_x[pressed] - stage_x[start], 1e-5 * (x[pressed] - x[start]), 0.01 * 1e-5 * 3e-3);
  for (std::size_t row = 0; row < y.size(); ++row) ASSERT_NEAR(y[row], 0.0, 1e-9) << row;
}

// summary.json `transparency` (docs/run.md, session/force_transparency.h) recomputed from the log of the same run,
// for every controller: gain and normalized rms error from the logged z forces over the engaged contact ticks. The
// log holds the doubles as computed, so only the order of the sums differs: tolerance 1e-12 relative.
TEST(TeleoperationLog, TransparencyOfTheSummaryIsTheLogsForEveryController) {
  for (const std::string controller : {"force_reflecting", "position_position", "four_channel", "virtual_coupling"}) {
    SCOPED_TRACE(controller);
    config::Scenario scenario = Touch(3.0);
    scenario.ApplySet("controller.architecture=" + controller);
    const RunResult run = RunExperimentInMemory(scenario, RunOptions{});
    ASSERT_TRUE(run.ok) << run.message;
    const double alpha_f = scenario.GetQuantity("scaling.force");
    const auto tip = *run.log.Numbers("tip_force_N");
    const auto felt = *run.log.Numbers("master_force_N");
    const auto engaged = *run.log.Numbers("clutch_engaged");
    const auto contact = *run.log.Numbers("contact_state");
    const auto neck = *run.log.Numbers("neck_formed");
    double sum_xy = 0.0, sum_xx = 0.0, sum_error = 0.0;
    std::size_t ticks = 0;
    for (std::size_t i = 0; i < tip.size(); ++i) {
      if (engaged[i] == 0.0 || (contact[i] == 0.0 && neck[i] == 0.0)) continue;
      const double x = alpha_f * tip[i];
      sum_xy += x * felt[i];
      sum_xx += x * x;
      sum_error += (felt[i] - x) * (felt[i] - x);
      ++ticks;
    }
    ASSERT_GT(ticks, 100u);
    const nlohmann::json transparency = nlohmann::json::parse(run.summary_json)["transparency"];
    EXPECT_EQ(transparency["contact_ticks"].get<std::size_t>(), ticks);
    const double gain = sum_xy / sum_xx;
    EXPECT_NEAR(transparency["z"]["gain"].get<double>(), gain, 1e-12 * std::abs(gain));
    const double error = std::sqrt(sum_error / sum_xx);
    EXPECT_NEAR(transparency["z"]["normalized_rms_error"].get<double>(), error, 1e-12 * error);
    EXPECT_TRUE(transparency["z"]["correlation"].is_number());
    EXPECT_TRUE(transparency["x"]["gain"].is_null());  // flat sample: no lateral tip force
  }
}


// issue 13 item 7 in numbers: the four-channel touch's own transparency (3 s: approach, jump-in, press, hold). With
// the slave's disturbance observer the hand gets α_f·f_T_S (gain 1: measured 1.0007, r 0.945) and the run is
// passive; with the differentiator and no handle sensor the C_m spring and C2 each carry α_f·f_T_S at rest (gain 2:
// measured 1.999, r 0.53) and the encoder's acceleration spikes give energy away. Tolerances: 2 % on the gains
// (the tracking error's C_m force and the filter lag during the press), r on the side of 0.9 / 0.7.
TEST(TeleoperationLog, FourChannelObserverIsTransparentWhereTheDifferentiatorFeelsTwice) {
  const auto summary_of = [](const std::string& estimate) {
    config::Scenario scenario = Touch(3.0);
    scenario.ApplySet("controller.architecture=four_channel");
    scenario.ApplySet("controller.acceleration_estimate=" + estimate);
    const RunResult run = RunExperimentInMemory(scenario, RunOptions{});
    EXPECT_TRUE(run.ok) << run.message;
    return nlohmann::json::parse(run.summary_json);
  };
  const nlohmann::json with = summary_of("observer");
  EXPECT_NEAR(with["transparency"]["z"]["gain"].get<double>(), 1.0, 0.02);
  EXPECT_GT(with["transparency"]["z"]["correlation"].get<double>(), 0.9);
  EXPECT_TRUE(with["passive"].get<bool>());
  const nlohmann::json without = summary_of("differentiator");
  EXPECT_NEAR(without["transparency"]["z"]["gain"].get<double>(), 2.0, 0.04);
  EXPECT_LT(without["transparency"]["z"]["correlation"].get<double>(), 0.7);
  EXPECT_FALSE(without["passive"].get<bool>());
}

}  // namespace
}  // namespace nanoteleop::runner
