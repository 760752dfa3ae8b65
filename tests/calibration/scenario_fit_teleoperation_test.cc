// The scenario fit against a teleoperation log, matched by time (issue 6: "e.g. a `nanoteleop run` log"): the
// reference teleoperated touch (experiments/teleoperated_touch.yaml), shortened to its approach, press and hold,
// is run once as the data; the fit starts from offset keys and must recover them.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include "calibration/log_table.h"
#include "calibration/scenario_fit.h"
#include "config/scenario_schema.h"
#include "runner/runner.h"
#include "runner/teleoperation.h"
#include "tests/calibration/exact_log.h"

namespace nanoteleop::calibration {
namespace {

namespace fs = std::filesystem;

// The reference touch up to the end of the press hold (hold 0.2 s, approach 0.8 s, press 1.5 s, hold 0.5 s:
// session/touch_scenario.h), i.e. 3 000 ticks at 1 kHz instead of 16 000. The capillary neck is off so that the
// approach and the jump-in are the van der Waals force of the Hamaker constant alone.
config::Scenario ShortTouch() {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlFile(std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/teleoperated_touch.yaml");
  scenario.ApplySet("run.duration=3 s");
  scenario.ApplySet("interaction.capillary.enabled=false");
  // The master's Coulomb friction and encoder quantisation (0.055 mm) make the loop, and so the log, step where
  // a key change moves the handle across a quantum or out of sticking: finite differences of a 1e-4 step then see
  // those steps, not the slope, and a noiseless fit stalls (measured: scaling.force alone 0.2 % off; with the
  // Hamaker constant too, 50 % off and not converged). An ideal device keeps the log
  // smooth in the keys. The 16-bit ADC of the force sensor stays: its steps do not stall the fit (both keys are
  // recovered to < 1e-8 relative, measured).
  scenario.ApplySet("master.coulomb_friction=0 N");
  scenario.ApplySet("master.encoder_resolution=1 nm");
  return scenario;
}

class ScenarioFitTeleoperationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / ("calibration_teleop_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // The run's log, written exactly (tests/calibration/exact_log.h).
  std::string TruthLog(const config::Scenario& scenario) {
    return test_support::WriteExactLog(scenario, (root_ / "log.csv").string());
  }

  fs::path root_;
};

// What reaches the tip force (runner/teleoperation.h): the script presses to a felt F_press = 0.2 N with the
// felt stiffness α_f·α_p·k_c, so the held tip force is F_press/α_f — scaling.force is identified by the press
// (k_c cancels there); the Hamaker constant sets the van der Waals pull on the approach, −A·R/(6d²), and where
// the tip snaps in (k_c = A·R/(3d³)).
TEST_F(ScenarioFitTeleoperationTest, RecoversForceScalingAndHamakerFromTipForceByTime) {
  const config::Scenario scenario = ShortTouch();
  ScenarioFitOptions options;
  options.data_path = TruthLog(scenario);
  options.free.push_back(FreeKey{"scaling.force", "", 1.2e8, 5e7, 2e8});
  options.free.push_back(FreeKey{"interaction.van_der_waals.hamaker_constant", "J", 5.5e-20, 1e-20, 3e-19});
  options.matches.push_back(MatchSpec{"tip_force_N", "tip_force_N", "", 1.0, std::nullopt});  // by time_s (the default)
  const ScenarioFitResult result = FitScenario(scenario, options);
  EXPECT_TRUE(result.fit.converged) << result.fit.termination;
  // Noiseless: the data are the run's own values written exactly and the fit reads its simulations' exact doubles,
  // so at the true keys every residual is exactly 0; the fit ends where LM's parameter tolerance (1e-8 in θ,
  // relative for these log-scaled keys) stops it: measured 1.2e-10 (α_f) and 9.0e-9 (A); 5e-8 is that tolerance
  // with a factor 5 of margin. (The 12 printed digits of a log.csv on both sides were budgeted as 1e-6.)
  EXPECT_NEAR(result.fit.Value("scaling.force") / 1e8, 1.0, 5e-8);
  EXPECT_NEAR(result.fit.Value("interaction.van_der_waals.hamaker_constant") / 6.5e-20, 1.0, 5e-8);
  EXPECT_LT(result.rms_residual[0], 1e-15);  // N; ≪ the 1.9 nN held force
  EXPECT_TRUE(result.warnings.empty());
  // Every logged tick is a matched point (3 000 of them, none outside the simulated time range).
  EXPECT_EQ(result.series.size(), 3000u);
}

}  // namespace
}  // namespace nanoteleop::calibration
