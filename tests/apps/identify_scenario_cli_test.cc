// `nanoteleop identify scenario` end to end, closing the loop simulate → log → identify → simulate: a force curve
// is run, its log fitted for the Hamaker constant from a wrong start, and the fitted scenario run again must give
// the original pull-off. Plus the option refusals of the scenario model (one stderr line each).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/apps/cli_runner.h"

namespace nanoteleop {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using Result = testing::CliResult;
using testing::ReadFile;

class IdentifyScenarioCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("identify_scenario_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    // A short quasi-static force curve without the meniscus: jump-in and pull-off set by van der Waals + DMT-M.
    std::ofstream(root_ / "curve.yaml") << "experiment:\n  kind: force_curve\n"
                                           "interaction:\n  capillary:\n    enabled: false\n"
                                           "force_curve:\n  start: 20 nm\n  end: -2 nm\n  retract_end: 60 nm\n";
  }
  void TearDown() override { fs::remove_all(root_); }

  Result Run(const std::string& arguments) const { return testing::RunCli(arguments); }
  std::string Path(const std::string& name) const { return (root_ / name).string(); }

  fs::path root_;
};

TEST_F(IdentifyScenarioCliTest, FitsTheHamakerConstantAndTheFittedScenarioReproducesTheRun) {
  ASSERT_EQ(Run("run " + Path("curve.yaml") + " --out " + Path("truth") + " --no-plot -q").exit_code, 0);
  const Result fit = Run("identify scenario " + Path("truth/log.csv") + " --scenario " + Path("curve.yaml") +
                         " --free interaction.van_der_waals.hamaker_constant=\"8e-20 J:1e-20 J:3e-19 J\"" +
                         " --match force_N=force_N --fitted-scenario " + Path("fitted.yaml") + " --json -q");
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const nlohmann::json result = nlohmann::json::parse(fit.out);
  // The data are the model's own noiseless output, so the fit returns the true value to the finite-difference
  // and solver tolerance (1e-6 relative measured; 1e-4 leaves room for platform rounding).
  const double hamaker = result.at("interaction.van_der_waals.hamaker_constant_J").get<double>();
  EXPECT_NEAR(hamaker, 6.5e-20, 1e-4 * 6.5e-20);
  EXPECT_TRUE(result.at("converged").get<bool>());
  EXPECT_TRUE(result.contains("interaction.van_der_waals.hamaker_constant_J_stderr"));

  ASSERT_EQ(Run("run " + Path("fitted.yaml") + " --out " + Path("again") + " --no-plot -q").exit_code, 0);
  const nlohmann::json truth = nlohmann::json::parse(ReadFile((root_ / "truth/summary.json").string()));
  const nlohmann::json again = nlohmann::json::parse(ReadFile((root_ / "again/summary.json").string()));
  // Pull-off ∝ A (2πRW, W = A/(12π a0²)): the same 1e-4 relative.
  EXPECT_NEAR(again.at("pull_off_force_N").get<double>(), truth.at("pull_off_force_N").get<double>(),
              1e-4 * truth.at("pull_off_force_N").get<double>());
}

TEST_F(IdentifyScenarioCliTest, RefusesOptionsOfTheOtherModelsInOneLine) {
  const Result foreign = Run("identify scenario " + Path("curve.yaml") + " --free tip.radius=\"20 nm\"" +
                             " --match force_N=force_N --tip-radius \"20 nm\"");
  EXPECT_NE(foreign.exit_code, 0);
  EXPECT_THAT(foreign.err, HasSubstr("scenario takes --scenario"));
  EXPECT_EQ(std::count(foreign.err.begin(), foreign.err.end(), '\n'), 1) << foreign.err;

  const Result misplaced = Run("identify hertz-paraboloid " + Path("curve.yaml") + " --free tip.radius=\"20 nm\"");
  EXPECT_NE(misplaced.exit_code, 0);
  EXPECT_THAT(misplaced.err, HasSubstr("apply to the scenario model, not to hertz-paraboloid"));
  EXPECT_EQ(std::count(misplaced.err.begin(), misplaced.err.end(), '\n'), 1) << misplaced.err;

  const Result unknown_key = Run("identify scenario " + Path("curve.yaml") + " --free tip.radiu=\"20 nm\"" +
                                 " --match force_N=force_N");
  EXPECT_NE(unknown_key.exit_code, 0);
  EXPECT_THAT(unknown_key.err, HasSubstr("tip.radiu"));
  EXPECT_EQ(std::count(unknown_key.err.begin(), unknown_key.err.end(), '\n'), 1) << unknown_key.err;
}

// The library names the fit's options by field (calibration/scenario_fit.cc); the command prints its flags.
TEST_F(IdentifyScenarioCliTest, RefusalsNameTheFlags) {
  const Result twice = Run("identify scenario " + Path("curve.yaml") + " --scenario " + Path("curve.yaml") +
                           " --free tip.radius=\"20 nm\" --free tip.radius=\"21 nm\" --match force_N=force_N");
  EXPECT_NE(twice.exit_code, 0);
  EXPECT_THAT(twice.err, HasSubstr("--free tip.radius: given twice"));
  EXPECT_THAT(twice.err, Not(HasSubstr("ScenarioFitOptions")));
}

}  // namespace
}  // namespace nanoteleop
