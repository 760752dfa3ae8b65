// The scenario fit: simulate → log → identify → simulate round trips (noiseless and seeded noise), and the
// refusals of its options and data with the message checked (the parsing of --free/--match is
// tests/apps/scenario_fit_arguments_test.cc).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <optional>
#include <string>

#include "calibration/log_table.h"
#include "calibration/scenario_fit.h"
#include "common/quantity.h"
#include "common/random.h"
#include "common/validation.h"
#include "config/scenario_schema.h"
#include "runner/runner.h"
#include "tests/calibration/exact_log.h"

namespace nanoteleop::calibration {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kTrueHamaker = 6.5e-20;   // J
constexpr double kTrueStiffness = 0.2;     // N/m
// SI per data unit of the lab CSV's columns, as the command line's unit parser gives them.
const double kNanometre = common::ParseQuantity("1 nm").value;
const double kNanonewton = common::ParseQuantity("1 nN").value;

// A short quasi-static force curve without the capillary neck: van der Waals approach, jump-in at ≈ 1.9 nm,
// DMT contact, pull-off at ≈ A·R/(6·a0²·k_c) ≈ 40 nm, 0.2 nm per logged sample (≈ 900 rows, a few ms per run).
config::Scenario TruthScenario() {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.ApplySet("experiment.name=fit_truth");
  scenario.ApplySet("interaction.capillary.enabled=false");
  scenario.ApplySet("interaction.van_der_waals.hamaker_constant=6.5e-20 J");
  scenario.ApplySet("cantilever.stiffness=0.2 N/m");
  scenario.ApplySet("force_curve.start=40 nm");
  scenario.ApplySet("force_curve.end=-5 nm");
  scenario.ApplySet("force_curve.retract_end=55 nm");
  scenario.ApplySet("force_curve.output_interval=0.2 ms");  // 0.2 nm at 1 um/s
  return scenario;
}

class ScenarioFitTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("calibration_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Runs the truth scenario and returns the path of its log, written exactly (tests/calibration/exact_log.h).
  std::string SimulatedLog() { return test_support::WriteExactLog(TruthScenario(), (root_ / "log.csv").string()); }

  // The truth log with N(0, σ) added to force_N, written as a lab CSV: Z (nm), F (nN), seg (0/1).
  std::string NoisyLabCsv(double sigma_N, std::uint64_t seed) {
    const LogTable log = ReadCsvTable(SimulatedLog(), "segment");
    const std::size_t z = *log.Find("piezo_position_m");
    const std::size_t f = *log.Find("force_N");
    common::RandomGenerator random(seed);
    const std::string path = (root_ / "lab.csv").string();
    std::ofstream out(path);
    out << "# lab export\nZ,F,seg\n";
    char line[128];
    for (std::size_t r = 0; r < log.rows(); ++r) {
      std::snprintf(line, sizeof line, "%.12g,%.12g,%d\n", log.numeric[z][r] * 1e9,
                    (log.numeric[f][r] + random.Normal(0.0, sigma_N)) * 1e9, log.text[r] == "retract" ? 1 : 0);
      out << line;
    }
    return path;
  }

  ScenarioFitOptions TwoKeyOptions(const std::string& data) {
    ScenarioFitOptions options;
    options.data_path = data;
    options.free.push_back(FreeKey{"interaction.van_der_waals.hamaker_constant", "J", 8e-20, 1e-20, 3e-19});
    options.free.push_back(FreeKey{"cantilever.stiffness", "N/m", 0.17, 0.05, 1.0});
    return options;
  }

  fs::path root_;
};

TEST_F(ScenarioFitTest, NoiselessRoundTripRecoversTheKeys) {
  const config::Scenario scenario = TruthScenario();
  ScenarioFitOptions options = TwoKeyOptions(SimulatedLog());
  options.matches.push_back(MatchSpec{"force_N", "force_N", "", 1.0, std::nullopt});
  const ScenarioFitResult result = FitScenario(scenario, options);
  // The data are the simulation's own values, written exactly, and the fit reads its simulations' exact doubles
  // (no %.12g text on either side): at the true keys every residual is exactly 0, so the fit ends where LM's
  // parameter tolerance (1e-10 in θ, relative for these log-scaled keys) stops it — measured 1e-14 (A) and 1e-16
  // (k_c); 1e-11 is that tolerance with a factor 10 of margin. (With the data and the simulations read from
  // %.12g text the end was 3e-12, and the bar 1e-6.)
  EXPECT_TRUE(result.fit.converged) << result.fit.termination;
  EXPECT_NEAR(result.fit.Value("interaction.van_der_waals.hamaker_constant") / kTrueHamaker, 1.0, 1e-11);
  EXPECT_NEAR(result.fit.Value("cantilever.stiffness") / kTrueStiffness, 1.0, 1e-11);
  EXPECT_EQ(result.fit.Get("cantilever.stiffness").unit, "N/m");
  EXPECT_EQ(result.fit.Get("interaction.van_der_waals.hamaker_constant").unit, "J");
  EXPECT_GT(result.evaluations, 3);
  ASSERT_EQ(result.rms_residual.size(), 1u);
  EXPECT_LT(result.rms_residual[0], 1e-15);  // N; 1e-6 nN, far below any force of the curve
  EXPECT_EQ(result.fit.correlation.rows(), 2);

  // The fitted scenario reproduces: loading its YAML gives the fitted values bit for bit.
  config::Scenario reloaded(config::ScenarioSchema());
  reloaded.LoadYamlText(result.fitted_yaml, "fitted.yaml");
  EXPECT_EQ(reloaded.GetQuantity("cantilever.stiffness"), result.fit.Value("cantilever.stiffness"));
  EXPECT_EQ(reloaded.GetQuantity("interaction.van_der_waals.hamaker_constant"),
            result.fit.Value("interaction.van_der_waals.hamaker_constant"));
}

TEST_F(ScenarioFitTest, NoisyLabCsvByPiezoPositionRecoversWithinThreeSigma) {
  const config::Scenario scenario = TruthScenario();
  constexpr double kSigma = 0.03e-9;  // N: the thermal force noise of a 0.2 N/m lever, √(k_B·T·k_c) ≈ 0.03 nN
  ScenarioFitOptions options = TwoKeyOptions(NoisyLabCsv(kSigma, 20261214));
  options.abscissa = AbscissaSpec{"piezo_position_m", "Z", kNanometre};
  options.segment_column = "seg";
  options.matches.push_back(MatchSpec{"force_N", "F", "nN", kNanonewton, 0.03 * kNanonewton});
  const ScenarioFitResult result = FitScenario(scenario, options);
  EXPECT_TRUE(result.fit.converged) << result.fit.termination;
  EXPECT_TRUE(result.fit.noise_known);
  EXPECT_TRUE(result.fit.covariance_ok);
  const auto& hamaker = result.fit.Get("interaction.van_der_waals.hamaker_constant");
  const auto& stiffness = result.fit.Get("cantilever.stiffness");
  // 3 reported σ: a true parameter falls outside with probability 0.3 % (Gaussian estimator).
  EXPECT_LT(std::abs(hamaker.value - kTrueHamaker), 3.0 * hamaker.stderr_);
  EXPECT_LT(std::abs(stiffness.value - kTrueStiffness), 3.0 * stiffness.stderr_);
  EXPECT_GT(hamaker.stderr_, 0.0);
  EXPECT_GT(stiffness.stderr_, 0.0);
  // With the true σ given, χ²_red ~ 1 ± √(2/N) (N ≈ 500): 0.75–1.25 is a ≥ 5σ band.
  EXPECT_GT(result.fit.reduced_chi_square, 0.75);
  EXPECT_LT(result.fit.reduced_chi_square, 1.25);
  EXPECT_EQ(result.sigma[0], kSigma);
  // N counts the used points and one residual per data jump (here the pull-off).
  EXPECT_EQ(result.series.size() + result.jumps.size(),
            static_cast<std::size_t>(result.fit.num_points + result.masked_points));
  // The pull-off (8 nN, far above the noise) is the data's one jump; at the solution the simulated pull-off is
  // its partner, so no warning is raised.
  ASSERT_EQ(result.jumps.size(), 1u);
  EXPECT_EQ(result.jumps[0].segment, "retract");
  EXPECT_TRUE(std::isfinite(result.jumps[0].simulated_position));
  EXPECT_TRUE(result.warnings.empty());
}

// --- refusals ---

class ScenarioFitRefusalTest : public ScenarioFitTest {};

std::string FitError(const config::Scenario& scenario, const ScenarioFitOptions& options) {
  try {
    FitScenario(scenario, options);
  } catch (const common::ValidationError& error) {  // config::ScenarioError is one
    return error.what();
  }
  return "no error";
}

TEST_F(ScenarioFitRefusalTest, MissingDataColumn) {
  const config::Scenario scenario = TruthScenario();
  ScenarioFitOptions options = TwoKeyOptions(SimulatedLog());
  options.matches.push_back(MatchSpec{"force_N", "F", "nN", kNanonewton, std::nullopt});
  EXPECT_THAT(FitError(scenario, options), HasSubstr("log.csv: no column 'F' for ScenarioFitOptions.matches force_N=F; its columns: sequence, time_s"));
}

TEST_F(ScenarioFitRefusalTest, SimulatedColumnAbsent) {
  const config::Scenario scenario = TruthScenario();
  ScenarioFitOptions options = TwoKeyOptions(SimulatedLog());
  options.matches.push_back(MatchSpec{"tip_force_N", "force_N", "", 1.0, std::nullopt});
  EXPECT_THAT(FitError(scenario, options),
              HasSubstr("ScenarioFitOptions.matches tip_force_N=force_N: the simulated log has no column 'tip_force_N'; its columns:"));
}

TEST_F(ScenarioFitRefusalTest, NoOverlapOfAbscissae) {
  const config::Scenario scenario = TruthScenario();
  const std::string path = (root_ / "late.csv").string();
  {
    std::ofstream out(path);
    out << "t,F\n";
    for (int i = 0; i < 20; ++i) out << 10.0 + i << "," << 1e-10 << "\n";  // 10–29 s; the run lasts ≈ 0.1 s
  }
  ScenarioFitOptions options = TwoKeyOptions(path);
  options.abscissa = AbscissaSpec{"time_s", "t", 1.0};
  options.matches.push_back(MatchSpec{"force_N", "F", "", 1.0, std::nullopt});
  EXPECT_THAT(FitError(scenario, options), HasSubstr("late.csv: no overlap: none of the 20 data points lies within the simulated time_s range"));
}

TEST_F(ScenarioFitRefusalTest, PartialOverlapIsNotExtrapolated) {
  const config::Scenario scenario = TruthScenario();
  const std::string path = (root_ / "long.csv").string();
  {
    std::ofstream out(path);
    out << "t,F\n";
    for (int i = 0; i < 20; ++i) out << 0.01 * i << "," << 1e-10 << "\n";  // 0–0.19 s, the run ends at ≈ 0.1 s
  }
  ScenarioFitOptions options = TwoKeyOptions(path);
  options.abscissa = AbscissaSpec{"time_s", "t", 1.0};
  options.matches.push_back(MatchSpec{"force_N", "F", "", 1.0, std::nullopt});
  EXPECT_THAT(FitError(scenario, options), HasSubstr("data points lie outside the simulated time_s range"));
}

// --- the pieces of FitScenario ---

std::string OptionsError(const ScenarioFitOptions& options) {
  try {
    ValidateScenarioFitOptions(TruthScenario(), options);
  } catch (const common::ValidationError& error) {
    return error.what();
  }
  return "no error";
}

TEST(ScenarioFitPiecesTest, OptionChecksBeforeAnyData) {
  ScenarioFitOptions options;
  EXPECT_THAT(OptionsError(options), HasSubstr("give at least one ScenarioFitOptions.free"));
  options.free.push_back(FreeKey{"cantilever.stiffness", "N/m", 0.17, std::nullopt, std::nullopt});
  EXPECT_THAT(OptionsError(options), HasSubstr("give at least one ScenarioFitOptions.matches"));
  options.matches.push_back(MatchSpec{"force_N", "F", "", 1.0, std::nullopt});
  EXPECT_EQ(OptionsError(options), "no error");
  ScenarioFitOptions twice = options;
  twice.free.push_back(options.free[0]);
  EXPECT_THAT(OptionsError(twice), HasSubstr("ScenarioFitOptions.free cantilever.stiffness: given twice"));
  ScenarioFitOptions choice = options;
  choice.free[0].key = "slave.model";
  EXPECT_THAT(OptionsError(choice), HasSubstr("ScenarioFitOptions.free slave.model: not a quantity key"));
  ScenarioFitOptions segment = options;
  segment.segment = "both";
  EXPECT_THAT(OptionsError(segment), HasSubstr("ScenarioFitOptions.segment both: must be approach or retract"));
  ScenarioFitOptions range = options;
  range.range_low = 2e-9;
  range.range_high = 1e-9;
  EXPECT_THAT(OptionsError(range), HasSubstr("the lower end must be below the upper end"));
  ScenarioFitOptions loss = options;
  loss.loss = identification::RobustLoss::kHuber;
  loss.loss_scale_sigmas = 0.0;
  EXPECT_THAT(OptionsError(loss), HasSubstr("ScenarioFitOptions.loss_scale_sigmas: the scale must be > 0"));
}

TEST(ScenarioFitPiecesTest, DataSegmentLabels) {
  const LogTable simulated = ParseCsvTable(
      "time_s,piezo_position_m,segment\n0,3,approach\n1,2,approach\n2,1,retract\n3,2,retract\n", "sim", "segment");
  ScenarioFitOptions by_position;
  by_position.abscissa = AbscissaSpec{"piezo_position_m", "Z", 1.0};
  // The data's own column wins; its labels are read case-blind in every accepted spelling.
  const LogTable labelled = ParseCsvTable("Z,F,seg\n5,0,extend\n4,0,0\n3,0,Retract\n2,0,1\n", "lab", "seg");
  const std::vector<double>& z = labelled.numeric[0];
  EXPECT_EQ(LabelDataSegments(labelled, z, simulated, by_position), (std::vector<int>{0, 0, 1, 1}));
  // No column, matched by position: approach up to the lowest abscissa (inclusive), retract after it.
  const LogTable unlabelled = ParseCsvTable("Z,F\n5,0\n4,0\n3,0\n4,0\n6,0\n", "lab", "seg");
  EXPECT_EQ(LabelDataSegments(unlabelled, unlabelled.numeric[0], simulated, by_position),
            (std::vector<int>{0, 0, 0, 1, 1}));
  // Matched by time: the simulated segment nearest in time (data in ms: factor 1e-3).
  ScenarioFitOptions by_time;
  by_time.abscissa = AbscissaSpec{"time_s", "t", 1e-3};
  const LogTable timed = ParseCsvTable("t,F\n0,0\n1400,0\n1600,0\n9000,0\n", "lab", "seg");
  EXPECT_EQ(LabelDataSegments(timed, timed.numeric[0], simulated, by_time), (std::vector<int>{0, 0, 1, 1}));
  // No segments anywhere: unknown.
  const LogTable plain = ParseCsvTable("time_s,piezo_position_m\n0,3\n1,2\n", "sim", "segment");
  EXPECT_EQ(LabelDataSegments(unlabelled, unlabelled.numeric[0], plain, by_position), (std::vector<int>(5, -1)));
  const LogTable bad = ParseCsvTable("Z,F,seg\n5,0,approach\n4,0,sideways\n", "lab.csv", "seg");
  try {
    LabelDataSegments(bad, bad.numeric[0], simulated, by_position);
    ADD_FAILURE() << "no refusal";
  } catch (const common::ValidationError& error) {
    EXPECT_THAT(error.what(), HasSubstr("lab.csv: data row 2: segment 'sideways' is not approach or retract"));
  }
}

TEST(ScenarioFitPiecesTest, MatchedPointsAndTheirSigma) {
  // F in nN; the NaN row drops out of F's match only.
  const LogTable data = ParseCsvTable("Z,F,G,seg\n5,1,2,approach\n4,2,nan,approach\n3,4,8,retract\n"
                                      "4,5,6,retract\n",
                                      "lab.csv", "seg");
  ScenarioFitOptions options;
  options.abscissa = AbscissaSpec{"piezo_position_m", "Z", 1e-9};
  options.matches = {MatchSpec{"force_N", "F", "nN", 1e-9, std::nullopt},
                     MatchSpec{"tip_force_N", "G", "", 1.0, 0.5}};
  const std::vector<int> label{0, 0, 1, 1};
  const MatchedData all = SelectMatchedPoints(data, data.numeric[0], {1, 2}, label, options);
  ASSERT_EQ(all.points.size(), 7u);
  EXPECT_EQ(all.points[0].match, 0);
  EXPECT_DOUBLE_EQ(all.points[0].abscissa, 5e-9);
  EXPECT_DOUBLE_EQ(all.points[0].data, 1e-9);
  EXPECT_EQ(all.points[2].segment, "retract");
  EXPECT_EQ(all.points[4].match, 1);
  EXPECT_DOUBLE_EQ(all.points[5].data, 8.0);  // the NaN row skipped
  // σ: the given one, or 1.4826·MAD of the second differences / √6 (upper middle of an even count): (1, 2, 4, 5) nN
  // has second differences {1, −1} nN, median 1, deviations {2, 0}, MAD 2 nN. Tolerance: a few ulps of 1.2e-9.
  EXPECT_NEAR(all.sigma[0], 1.4826 * 2e-9 / std::sqrt(6.0), 1e-24);
  EXPECT_EQ(all.sigma[1], 0.5);

  ScenarioFitOptions retract = options;
  retract.segment = "retract";
  retract.range_high = 3.5e-9;
  const MatchedData selected = SelectMatchedPoints(data, data.numeric[0], {1, 2}, label, retract);
  ASSERT_EQ(selected.points.size(), 2u);  // Z = 3 nm of each match
  EXPECT_DOUBLE_EQ(selected.points[0].data, 4e-9);
  EXPECT_DOUBLE_EQ(selected.points[1].data, 8.0);

  ScenarioFitOptions none = options;
  none.range_low = 1e-6;
  try {
    SelectMatchedPoints(data, data.numeric[0], {1, 2}, label, none);
    ADD_FAILURE() << "no refusal";
  } catch (const common::ValidationError& error) {
    EXPECT_THAT(error.what(), HasSubstr("lab.csv: no finite data points in column 'F'"));
  }
}

}  // namespace
}  // namespace nanoteleop::calibration
