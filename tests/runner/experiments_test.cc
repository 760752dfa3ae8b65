// The reference experiments of experiments/*.yaml, run (shortened where noted) with a physical sanity check of
// their summaries against the closed forms of docs/force-curve.md and docs/models.md §8.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "assembly/interaction_setup.h"
#include "common/csv_table.h"
#include "common/error.h"
#include "config/scenario_schema.h"
#include "runner/runner.h"
#include "runner/sweep.h"
#include "runner/teleoperation.h"
#include "tests/runner/run_directory_test.h"

namespace nanoteleop::runner {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;
constexpr double kEpsilon0 = 8.8541878128e-12;

config::Scenario Experiment(const std::string& name) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlFile(std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/" + name + ".yaml");
  return scenario;
}

class ExperimentsTest : public test_support::RunDirectoryTest {};
using test_support::Value;

// Pull-off of a DMT contact with a meniscus: 2πRW + 4πRγcosθ (docs/models.md §8), W = A/(12π a0²).
TEST_F(ExperimentsTest, ApproachRetractPullOffWithinTwoPercentOfTheClosedForm) {
  const config::Scenario scenario = Experiment("approach_retract");
  const nlohmann::json summary = Run(scenario, "approach_retract");
  const double R = scenario.GetQuantity("tip.radius");
  const double gamma = scenario.GetQuantity("interaction.capillary.surface_tension");
  const double theta = *scenario.GetQuantityOrAuto("interaction.capillary.contact_angle");
  const double W = assembly::BuildInteractionSetup(scenario).work_of_adhesion;
  EXPECT_NEAR(W, 6.5e-20 / (12 * kPi * std::pow(0.165e-9, 2)), 1e-12 * W);
  const double expected = 2 * kPi * R * W + 4 * kPi * R * gamma * std::cos(theta);  // 24.97 nN
  EXPECT_NEAR(Value(summary, "pull_off_force_N"), expected, 0.02 * expected);
  // Adhesion energy: the retract contact line runs from 0 to −F_po over ΔZ = F_po/k_c (contact stiffness ≫ k_c),
  // so ∫|F| dZ ≈ F_po²/(2k_c); 2 % covers the contact compliance and the 0.05 nm grid.
  const double pull_off = Value(summary, "pull_off_force_N");
  EXPECT_NEAR(Value(summary, "adhesion_energy_J"), pull_off * pull_off / (2 * 0.2), 0.02 * pull_off * pull_off / 0.4);
  // The jump-in happens; indentation is a fraction of a nanometre under ~ the adhesive load.
  EXPECT_GT(Value(summary, "jump_in_piezo_position_m"), 0.0);
  EXPECT_GT(Value(summary, "max_indentation_m"), 0.0);
  EXPECT_LT(Value(summary, "max_indentation_m"), 1e-9);
}

// adhesion_energy_J is the trapezoid over the ticks with the slave's events inserted (runner/force_curve_experiment.cc),
// so a jump-off is not bridged by a trapezoid and the value hardly depends on the sample grid. Case: the capillary
// curve test_support::ShortForceCurve (jump-off at the kink d = a0, F_po ≈ 25 nN), output_interval h0 = 0.05 nm of travel (the
// default) against 2·h0 and h0/2: within 1e-6 relative (measured 6.4e-8 between 2·h0 and h0, 3.3e-8 between h0 and
// h0/2; the sample-only sum moved by ~½·F_po·ΔZ/E ≈ 4e-4 per 0.05 nm). Brute force: the test's own trapezoid over
// every logged row of the retraction (from the turning point) of an h0/8 run; it bridges the jump-off, which costs
// at most ½·F_po·ΔZ_fine (the exact area of that interval and its trapezoid both lie in [a_after, a_before]·ΔZ);
// the tolerance is that plus the grid difference measured above (measured |E − brute| = 1.9e-6·E, bound 5e-5·E).
TEST_F(ExperimentsTest, AdhesionEnergyDoesNotDependOnTheOutputInterval) {
  const double h0 = 0.05e-9 / 1e-6;  // s: 0.05 nm at 1 um/s
  const auto scenario = [](double interval_s) {
    config::Scenario s = test_support::ShortForceCurve();
    char text[64];
    std::snprintf(text, sizeof text, "force_curve.output_interval=%.17g s", interval_s);
    s.ApplySet(text);
    return s;
  };
  const double e = Value(Run(scenario(h0), "h0"), "adhesion_energy_J");
  const double e_coarse = Value(Run(scenario(2 * h0), "h2"), "adhesion_energy_J");
  const double e_fine = Value(Run(scenario(h0 / 2), "h_half"), "adhesion_energy_J");
  EXPECT_NEAR(e_coarse, e, 1e-6 * e);
  EXPECT_NEAR(e_fine, e, 1e-6 * e);

  const nlohmann::json fine = Run(scenario(h0 / 8), "h_eighth");
  std::ifstream in(root_ / "h_eighth" / "log.csv");
  std::string line;
  std::getline(in, line);  // header: sequence,time_s,piezo_position_m,deflection_m,gap_m,force_N,...,segment
  double brute = 0.0, z_previous = 0.0, a_previous = 0.0;
  bool started = false;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    ASSERT_EQ(fields.size(), 8u);
    const double z = std::stod(fields[2]);
    const double a = std::max(-std::stod(fields[5]), 0.0);
    if (fields[7] == "retract" && started) brute += 0.5 * (a + a_previous) * (z - z_previous);
    started = true;
    z_previous = z;
    a_previous = a;
  }
  const double pull_off = Value(fine, "pull_off_force_N");
  const double bridged = 0.5 * pull_off * (0.05e-9 / 8);
  EXPECT_NEAR(e, brute, bridged + std::abs(e_coarse - e));
}

// Without the meniscus the jump-to-contact of a sphere–plane van der Waals law is at d = (AR/(3k))^{1/3},
// Z = 1.5·d, F = −k·d/2 (docs/models.md §8); the quasi-static summary is the fold itself, not a point of the 0.05 nm
// grid (it used to be the next grid point's Z with the previous one's gap). Tolerances: the fold gap to the
// solver's 1e-17 m (+ 1e-13·d), F ∝ d⁻² to twice that relative; Z is stationary at the fold.
TEST_F(ExperimentsTest, ApproachRetractJumpInAtTheFoldWithoutCapillary) {
  config::Scenario scenario = Experiment("approach_retract");
  scenario.ApplySet("interaction.capillary.enabled=false");
  scenario.ApplySet("force_curve.start=20 nm");
  scenario.ApplySet("force_curve.retract_end=60 nm");  // past the DMT pull-off at ≈ 2πRW/k_c = 40 nm
  const nlohmann::json summary = Run(scenario, "no_capillary");
  const double d = std::cbrt(6.5e-20 * 20e-9 / (3 * 0.2));  // 1.294 nm
  const double gap_tolerance = 1e-17 + 1e-13 * d;
  EXPECT_NEAR(Value(summary, "jump_in_piezo_position_m"), 1.5 * d, 1e-12 * d);
  EXPECT_NEAR(Value(summary, "jump_in_gap_m"), d, gap_tolerance);
  EXPECT_NEAR(Value(summary, "jump_in_force_N"), -0.2 * d / 2, 2.02 * gap_tolerance / d * 0.2 * d / 2);
  // Pull-off is then DMT alone, at the kink a0 where the contact branch ends: 2πRW = 7.96 nN to rounding.
  const double W = assembly::BuildInteractionSetup(scenario).work_of_adhesion;
  EXPECT_NEAR(Value(summary, "pull_off_force_N"), 2 * kPi * 20e-9 * W, 1e-12 * 2 * kPi * 20e-9 * W);
  EXPECT_EQ(summary.at("pull_off_status"), "released");
  EXPECT_EQ(summary.at("pull_off_branch_end"), "kink");
}

// Humidity (three of the nine points of the note). The scenario's rough tip (sphere R = 20 nm with a 5 nm
// asperity protruding h = 0.5 nm) holds the meniscus force 2πγ·max(rΣ, R(Σ − h/r_K)) in contact (docs/models.md
// "Capillary"), so pull-off = 2πRW + that rises with RH. The quasi-static pull-off is the state where the contact
// branch ends (the kink at a0), not a grid sample, so it is the closed form to 1e-6 (the gas constant and the
// molar volume are written here to fewer digits than common/physical_constants.h has: ≤ 1e-10), and the values
// the note prints within half a unit of their last digit.
TEST_F(ExperimentsTest, HumiditySweepPullOffRisesWithHumidityAsTheRoughTipClosedForm) {
  config::Scenario scenario = Experiment("humidity_sweep");
  std::vector<SweepAxis> axes = {ParseVary(config::ScenarioSchema(), "environment.relative_humidity=10%:90%:3")};
  SweepOptions options;
  options.out_dir = (root_ / "humidity").string();
  options.jobs = 2;
  const SweepResult sweep = RunSweep(scenario, axes, options);
  ASSERT_EQ(sweep.rows.size(), 3u);
  ASSERT_EQ(sweep.failed, 0);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(sweep.columns.begin(), sweep.columns.end(), name) - sweep.columns.begin());
  };
  const double W = assembly::BuildInteractionSetup(scenario).work_of_adhesion;
  const double R = 20e-9, r = 5e-9, h = 0.5e-9, gamma = 0.072;
  const double sum_cos = 2 * std::cos(20 * kPi / 180);
  const double kelvin_length = gamma * 18e-6 / (8.314462618 * 298.15);  // γV_m/(R_gT) = 0.523 nm
  const double humidity[] = {0.1, 0.5, 0.9};
  const double note_pull_off_nN[] = {12.21, 18.96, 24.05};  // experiments/humidity_sweep.md
  const std::size_t pull_off = column("pull_off_force_N");
  for (std::size_t i = 0; i < 3; ++i) {
    const double r_k = kelvin_length / std::abs(std::log(humidity[i]));
    const double meniscus = 2 * kPi * gamma * std::max(r * sum_cos, R * (sum_cos - h / r_k));
    const double expected = 2 * kPi * R * W + meniscus;  // 12.209, 18.965, 24.051 nN
    EXPECT_NEAR(*sweep.rows[i][pull_off], expected, 1e-6 * expected) << humidity[i];
    EXPECT_NEAR(*sweep.rows[i][pull_off] / 1e-9, note_pull_off_nN[i], 0.005) << humidity[i];
  }
  EXPECT_LT(*sweep.rows[0][pull_off], *sweep.rows[1][pull_off]);
  EXPECT_LT(*sweep.rows[1][pull_off], *sweep.rows[2][pull_off]);
  // At 10 % only the asperity is wetted: the meniscus adds 2πrγΣ = 4.25 nN, a quarter of the smooth 17.0 nN.
  EXPECT_LT(*sweep.rows[0][pull_off] - 2 * kPi * R * W, 0.3 * 4 * kPi * R * gamma * std::cos(20 * kPi / 180));
  const std::size_t jump = column("jump_in_piezo_position_m");
  EXPECT_LT(*sweep.rows[0][jump], *sweep.rows[2][jump]);
}

// Bias: the sphere–plane electrostatic force at contact πε0R·V²/a0 adds to the DMT adhesion 2πRW.
TEST_F(ExperimentsTest, BiasSweepPullOffFollowsTheSquareOfTheBias) {
  config::Scenario scenario = Experiment("bias_sweep");
  const nlohmann::json summary = Run(scenario, "bias");
  const double W = assembly::BuildInteractionSetup(scenario).work_of_adhesion;
  const double V = scenario.GetQuantity("interaction.electrostatic.bias");
  const double a0 = scenario.GetQuantity("interaction.contact.intermolecular_distance");
  const double expected = 2 * kPi * 20e-9 * W + kPi * kEpsilon0 * 20e-9 * V * V / a0;  // 21.4 nN at 2 V
  EXPECT_NEAR(Value(summary, "pull_off_force_N"), expected, 0.02 * expected);
}

// Piezo tracking: the V14 Bouc–Wen loop opens ~10 % of stroke over a 10–90 % cycle open loop; the fitted inverse
// Prandtl–Ishlinskii feed-forward removes most of it (creep, not compensated, remains); the PI loop at 1 Hz, far
// below its ≈ 400 Hz crossover, removes it all.
TEST_F(ExperimentsTest, PiezoHysteresisOrdersTheThreeModes) {
  const nlohmann::json summary = Run(Experiment("piezo_hysteresis"), "piezo");
  const double open = Value(summary, "hysteresis_open_loop_percent");
  const double inverse = Value(summary, "hysteresis_inverse_compensated_percent");
  const double closed = Value(summary, "hysteresis_closed_loop_percent");
  EXPECT_GT(open, 5.0);
  EXPECT_LT(open, 15.0);
  EXPECT_LT(inverse, open / 5);
  EXPECT_LT(closed, 0.2);
  EXPECT_LT(Value(summary, "tracking_rms_error_closed_loop_m"), 1e-8);
  EXPECT_LT(Value(summary, "tracking_rms_error_inverse_compensated_m"), Value(summary, "tracking_rms_error_open_loop_m"));
}

// Teleoperated touch: the operator feels the scaled force curve. The felt pull-off is α_f times the tip's (the
// force-reflecting servo renders α_f·f; 3 % covers the virtual damping b_v·v at the release and the 200 Hz filter),
// the tip's pull-off is the closed form 2πRW + 4πRγcosθ of the §12 pair (2 %), and the loop stays passive.
TEST_F(ExperimentsTest, TeleoperatedTouchFeelsTheScaledPullOff) {
  const config::Scenario scenario = Experiment("teleoperated_touch");
  const nlohmann::json summary = Run(scenario, "touch");
  const double slave = Value(summary, "slave_pull_off_force_N");
  const double expected = 2 * kPi * 20e-9 * 6.5e-20 / (12 * kPi * std::pow(0.165e-9, 2)) +
                          4 * kPi * 20e-9 * 0.072 * std::cos(20 * kPi / 180);  // 24.97 nN
  EXPECT_NEAR(slave, expected, 0.02 * expected);
  EXPECT_NEAR(Value(summary, "felt_pull_off_force_N"), 1e8 * slave, 0.03 * 1e8 * slave);
  EXPECT_LT(Value(summary, "felt_jump_in_force_N"), 0.0);
  EXPECT_LE(Value(summary, "max_master_force_N"), 3.0 + 1e-12);  // the device's peak force
  EXPECT_LT(Value(summary, "position_tracking_rms_error_m"), 1e-9);
  EXPECT_EQ(summary["passive"], true);
  // Replay drives the handle with the logged operator input and reproduces every logged output.
  const ReplayReport report = ReplayExperiment((root_ / "touch").string());
  EXPECT_TRUE(report.match) << report.message;
  EXPECT_EQ(report.input, "re-simulated from the logged operator input");
}

// Replaces the field of `column` (named in the header line) in data row `row` of a log.csv's lines.
void SetField(std::vector<std::string>& lines, std::size_t row, const std::string& column, const std::string& value) {
  const std::vector<std::string> header = common::SplitCsvRow(lines[0], ',');
  const auto at = std::find(header.begin(), header.end(), column);
  ASSERT_NE(at, header.end()) << column;
  std::vector<std::string> fields = common::SplitCsvRow(lines[row], ',');
  fields[static_cast<std::size_t>(at - header.begin())] = value;
  std::string joined = fields[0];
  for (std::size_t i = 1; i < fields.size(); ++i) joined += "," + fields[i];
  lines[row] = joined;
}

// The replay really is driven by the log: a changed operator input in one row changes the replayed handle motion
// from that tick on (the input column itself is replayed as logged), while a re-simulation from the operator
// script would instead disagree with the edited input field.
TEST_F(ExperimentsTest, TeleoperationReplayIsDrivenByTheLoggedOperatorInput) {
  config::Scenario scenario = Experiment("teleoperated_touch");
  scenario.ApplySet("run.duration=1 s");
  Run(scenario, "touch");
  const fs::path log = root_ / "touch" / "log.csv";
  std::vector<std::string> lines;
  {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 1001u);
  // Row 500 (tick 499): set the operator drive force along z to 1.5 N.
  SetField(lines, 500, "operator_drive_force_z_N", "1.5");
  {
    std::ofstream out(log, std::ios::trunc);
    for (const auto& line : lines) out << line << "\n";
  }
  const ReplayReport report = ReplayExperiment((root_ / "touch").string());
  EXPECT_FALSE(report.match);
  EXPECT_EQ(report.input, "re-simulated from the logged operator input");
  EXPECT_EQ(report.first_mismatch_row, 500) << report.message;
  EXPECT_EQ(report.column, "master_position_m") << report.message;
}

// A logged operator input that is not a finite number is refused, naming the row and the column.
TEST_F(ExperimentsTest, TeleoperationReplayRefusesANonNumericOperatorInput) {
  config::Scenario scenario = Experiment("teleoperated_touch");
  scenario.ApplySet("run.duration=0.1 s");
  Run(scenario, "touch");
  const fs::path log = root_ / "touch" / "log.csv";
  std::vector<std::string> lines;
  {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  ASSERT_GT(lines.size(), 20u);
  SetField(lines, 20, "operator_drive_force_z_N", "nan");
  {
    std::ofstream out(log, std::ios::trunc);
    for (const auto& line : lines) out << line << "\n";
  }
  try {
    ReplayExperiment((root_ / "touch").string());
    FAIL() << "a NaN operator input was accepted";
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(),
                 "log.csv row 20: operator_drive_force_z_N (\"nan\") must be a finite number: it is the replay input");
  }
}

}  // namespace
}  // namespace nanoteleop::runner
