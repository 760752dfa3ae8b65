// experiment.kind = piezo_tracking with the z stage's Bouc–Wen and creep keys (runner/piezo_tracking.h; their parsing
// into the stage's fields is tests/assembly/piezo_tracking_setup_test.cc's): bad values are refused naming the key,
// the keys reach the stage
// (the Bouc–Wen loop width is exactly proportional to A), the defaults reproduce the summary of the build before
// the keys existed, and the new log column is the open-loop voltage p/d_p.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "config/scenario_schema.h"
#include "runner/piezo_tracking.h"
#include "runner/runner.h"
#include "tests/runner/run_directory_test.h"

namespace nanoteleop::runner {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTracking = "experiment:\n  kind: piezo_tracking\n";

config::Scenario Load(const std::string& yaml) {
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlText(yaml, "s.yaml");
  return scenario;
}

std::string RefusalOf(const std::string& yaml) {
  try {
    ValidateExperiment(Load(yaml));
  } catch (const config::ScenarioError& error) {
    return error.what();
  }
  return "";
}

class PiezoTrackingTest : public test_support::RunDirectoryTest {};
using test_support::Value;

TEST(PiezoTrackingKeys, LoaderRefusesValuesOutsideTheKeyRules) {
  const std::string head = std::string(kTracking) + "piezo:\n  z:\n";
  EXPECT_EQ(RefusalOf(head + "    piezo_coefficient: 0 m/V\n"), "s.yaml:5: piezo.z.piezo_coefficient: 0 m/V: must be > 0");
  EXPECT_EQ(RefusalOf(head + "    bouc_wen_a: -0.1\n"), "s.yaml:5: piezo.z.bouc_wen_a: -0.1: must be >= 0");
  EXPECT_EQ(RefusalOf(head + "    creep_factor: -0.01\n"), "s.yaml:5: piezo.z.creep_factor: -0.01: must be >= 0");
  EXPECT_EQ(RefusalOf(head + "    creep_reference_time: 0 s\n"),
            "s.yaml:5: piezo.z.creep_reference_time: 0 s: must be > 0");
  EXPECT_THAT(RefusalOf(head + "    bouc_wen_b: 0.02 V\n"),
              ::testing::HasSubstr("s.yaml:5: piezo.z.bouc_wen_b: 0.02 V: is a voltage (V); expected a per volt (1/V)"));
  EXPECT_THAT(RefusalOf(head + "    piezo_coefficient: 0.1 um\n"),
              ::testing::HasSubstr("s.yaml:5: piezo.z.piezo_coefficient: 0.1 um: is a length (m); expected a length "
                                   "per volt (m/V)"));
}

TEST(PiezoTrackingKeys, StageRefusalsNameTheKey) {
  const std::string head = std::string(kTracking) + "piezo:\n  z:\n";
  EXPECT_EQ(RefusalOf(head + "    bouc_wen_b: 0.001 1/V\n"),
            "s.yaml:5: piezo.z.bouc_wen_b: 0.001 1/V: bouc_wen.b (0.001 1/V) must be >= gamma (0.01 1/V)");
  // B >= Γ ties two keys: the one the user gave is named.
  EXPECT_EQ(RefusalOf(head + "    bouc_wen_gamma: 0.05 1/V\n"),
            "s.yaml:5: piezo.z.bouc_wen_gamma: 0.05 1/V: bouc_wen.b (0.02 1/V) must be >= gamma (0.05 1/V)");
  EXPECT_EQ(RefusalOf(head + "    bouc_wen_gamma: -0.03 1/V\n"),
            "s.yaml:5: piezo.z.bouc_wen_gamma: -0.03 1/V: bouc_wen.b (0.02 1/V) must be > -gamma (0.03 1/V)");
  EXPECT_EQ(RefusalOf(head + "    creep_factor: 0.2\n"),
            "s.yaml:5: piezo.z.creep_factor: 0.2: log_creep.creep_factor (0.2) must be in [0, 0.1]");
  EXPECT_THAT(RefusalOf(head + "    creep_reference_time: 2000 s\n"),
              ::testing::StartsWith("s.yaml:5: piezo.z.creep_reference_time: 2000 s: kelvin_voigt_fit.fit_end"));
  // 9 µm at 0.05 µm/V needs 180 V, beyond the amplifier's 120 V.
  EXPECT_EQ(RefusalOf(head + "    piezo_coefficient: 0.05 um/V\n"),
            "s.yaml:5: piezo.z.piezo_coefficient: 0.05 um/V: the open-loop voltage (offset + amplitude)/d_p (180 V) "
            "must stay within the stage's voltage limit (120 V)");
  config::Scenario set = Load(kTracking);
  set.ApplySet("piezo.z.bouc_wen_b=0.001 1/V");
  try {
    ValidateExperiment(set);
    ADD_FAILURE() << "B < Γ must be refused";
  } catch (const config::ScenarioError& error) {
    EXPECT_THAT(error.what(), ::testing::StartsWith("--set: piezo.z.bouc_wen_b: 0.001 1/V: bouc_wen.b"));
  }
}

// Values of the summary printed (16 digits) by the build before the piezo.z.* Bouc–Wen and creep keys existed, for
// the default scenario with experiment.kind = piezo_tracking. The code path is unchanged, so they agree to
// round-off; 1e-12 relative allows for a different floating-point contraction between builds.
TEST_F(PiezoTrackingTest, DefaultKeysGiveTheSummaryOfTheStageDefaults) {
  const nlohmann::json summary = Run(Load(kTracking), "default");
  const std::vector<std::pair<const char*, double>> before = {
      {"hysteresis_open_loop_percent", 10.300014381012984},
      {"hysteresis_inverse_compensated_percent", 0.8258994368308666},
      {"hysteresis_closed_loop_percent", 0.03740727912001323},
      {"tracking_rms_error_open_loop_m", 5.539139587108736e-07},
      {"tracking_rms_error_inverse_compensated_m", 9.439923515789077e-08},
      {"tracking_rms_error_closed_loop_m", 1.2383375750169263e-09}};
  for (const auto& [key, value] : before) EXPECT_NEAR(Value(summary, key), value, 1e-12 * value) << key;
  // The six keys given explicitly at their defaults: the same stage, bit for bit.
  const nlohmann::json given = Run(Load(std::string(kTracking) +
                                        "piezo:\n  z:\n    piezo_coefficient: 0.1 um/V\n    bouc_wen_a: 0.3\n"
                                        "    bouc_wen_b: 0.02 1/V\n    bouc_wen_gamma: 0.01 1/V\n"
                                        "    creep_factor: 0.015\n    creep_reference_time: 0.1 s\n"),
                                   "given");
  for (const auto& [key, value] : before) EXPECT_EQ(Value(given, key), Value(summary, key)) << key;
}

// dh/du = A·d_p − (s·B + Γ·sgn h)·h is linear in h with source A·d_p, so h (and with it the opening
// x_desc − x_asc = h_asc − h_desc of the open loop) is exactly proportional to A; creep off, the rest of the stage
// is linear. The 2 kHz mechanics' lag (2ζ/ω_n = 111 µs) adds an opening ≈ 2·(2ζ/ω_n)·2f = 0.04 % of the stroke
// that does not scale with A: ≲ 1 % of the halved loop (≈ 4.8 %), so the ratio is 0.5 within 0.01 (measured
// 0.5008).
TEST_F(PiezoTrackingTest, BoucWenAReachesTheStage) {
  const std::string head = std::string(kTracking) + "piezo:\n  z:\n    creep_factor: 0\n";
  const double full = Value(Run(Load(head), "full"), "hysteresis_open_loop_percent");
  const double half = Value(Run(Load(head + "    bouc_wen_a: 0.15\n"), "half"), "hysteresis_open_loop_percent");
  EXPECT_GT(full, 5.0);
  EXPECT_NEAR(half / full, 0.5, 0.01);
  // With creep on (the default), a changed A still changes the loop by far more than round-off.
  const double default_a = Value(Run(Load(kTracking), "default"), "hysteresis_open_loop_percent");
  const double other_a =
      Value(Run(Load(std::string(kTracking) + "piezo:\n  z:\n    bouc_wen_a: 0.2\n"), "other"),
            "hysteresis_open_loop_percent");
  EXPECT_GT(std::abs(other_a - default_a), 1.0);
}

// V14 (docs/models.md §11): the Bouc–Wen loop A = 0.3, B = 0.02 1/V, Γ = 0.01 1/V, d_p = 0.1 µm/V over 0–100 V is
// 12.5 % of its 8.2 µm stroke. Here the stage runs it as a 0–10 µm triangle (u = 0–100 V) with creep off, at
// 0.25 Hz so that the 2 kHz mechanics' lag (2ζ/ω_n = 111 µs) adds only ≈ 2·111 µs·(2·0.25 Hz·8.2 µm) = 0.9 nm,
// 0.011 % of the stroke, to the opening. Tolerances: half a unit of the printed digits (0.05 % on the width,
// 0.05 µm of 8.2 µm = 0.6 % on the stroke and so on amplitude/stroke) plus that lag.
TEST_F(PiezoTrackingTest, PercentOfStrokeReproducesV14) {
  const nlohmann::json summary =
      Run(Load(std::string(kTracking) +
               "piezo_tracking:\n  offset: 0 um\n  amplitude: 10 um\n  frequency: 0.25 Hz\n  cycles: 3\n"
               "piezo:\n  z:\n    creep_factor: 0\n"),
          "v14");
  const double of_stroke = Value(summary, "hysteresis_open_loop_percent_of_stroke");
  const double of_command = Value(summary, "hysteresis_open_loop_percent_of_command");
  EXPECT_NEAR(of_stroke, 12.5, 0.05 + 0.011);
  EXPECT_NEAR(of_stroke / of_command, 10.0 / 8.2, (0.05 / 8.2 + 0.0002) * 10.0 / 8.2);
  // The original key is the percentage of the command amplitude, unchanged.
  EXPECT_EQ(Value(summary, "hysteresis_open_loop_percent"), of_command);
}

// The loop computed here independently: dh/du = A·d_p − (s·B + Γ·sgn h)·h integrated by RK4 (2·10^4 steps per
// branch) along the same input — virgin ascent from 0 V to the offset, then three triangle periods — and the third
// period's opening max_u |x_desc(u) − x_asc(u)| divided by the command amplitude and by the stroke max x − min x.
// Parameters are not the defaults (d_p = 0.09 µm/V, A = 0.28, B = 0.025, Γ = −0.004 1/V, 0.5–9.5 µm). Tolerance
// (percentage points): the mechanics' lag at 0.25 Hz, 2·111 µs·(2·0.25 Hz·x stroke) ≈ 0.012 % of stroke, plus the
// summary's 100-bin averaging, which lowers a smooth maximum by ≤ (Δ²/24)·|w''| ≈ 0.002 % for Δ = 1 % of the
// command; 0.02 covers both (measured differences are printed).
TEST_F(PiezoTrackingTest, PercentOfStrokeMatchesAnIndependentLoop) {
  const double d_p = 0.09e-6, a = 0.28, b = 0.025, gamma = -0.004;
  const double offset = 0.5e-6, amplitude = 9e-6;
  const nlohmann::json summary =
      Run(Load(std::string(kTracking) +
               "piezo_tracking:\n  offset: 0.5 um\n  amplitude: 9 um\n  frequency: 0.25 Hz\n  cycles: 3\n"
               "piezo:\n  z:\n    creep_factor: 0\n    piezo_coefficient: 0.09 um/V\n    bouc_wen_a: 0.28\n"
               "    bouc_wen_b: 0.025 1/V\n    bouc_wen_gamma: -0.004 1/V\n"),
          "independent");
  const auto rate = [&](double h, double s) {
    return a * d_p - (s * b + gamma * (h > 0 ? 1.0 : h < 0 ? -1.0 : 0.0)) * h;
  };
  const int steps = 20000;
  // Integrates h from u_from to u_to; records x = d_p·u − h at every step when `x` is given.
  const auto branch = [&](double h, double u_from, double u_to, std::vector<double>* x) {
    const double du = (u_to - u_from) / steps, s = du > 0 ? 1.0 : -1.0;
    if (x) x->assign(1, d_p * u_from - h);
    for (int i = 0; i < steps; ++i) {
      const double k1 = rate(h, s), k2 = rate(h + 0.5 * du * k1, s), k3 = rate(h + 0.5 * du * k2, s),
                   k4 = rate(h + du * k3, s);
      h += du / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      if (x) x->push_back(d_p * (u_from + (i + 1) * du) - h);
    }
    return h;
  };
  const double u_lo = offset / d_p, u_hi = (offset + amplitude) / d_p;
  double h = branch(0.0, 0.0, u_lo, nullptr);
  for (int period = 0; period < 2; ++period) h = branch(branch(h, u_lo, u_hi, nullptr), u_hi, u_lo, nullptr);
  std::vector<double> ascending, descending;
  h = branch(h, u_lo, u_hi, &ascending);
  (void)branch(h, u_hi, u_lo, &descending);
  double width = 0.0, low = ascending[0], high = ascending[0];
  for (int i = 0; i <= steps; ++i) {
    const double up = ascending[static_cast<std::size_t>(i)], down = descending[static_cast<std::size_t>(steps - i)];
    width = std::max(width, std::abs(down - up));
    low = std::min({low, up, down});
    high = std::max({high, up, down});
  }
  const double expected_of_stroke = 100.0 * width / (high - low);
  const double expected_of_command = 100.0 * width / amplitude;
  const double of_stroke = Value(summary, "hysteresis_open_loop_percent_of_stroke");
  const double of_command = Value(summary, "hysteresis_open_loop_percent_of_command");
  std::cout << "independent loop: " << expected_of_stroke << " % of stroke, " << expected_of_command
            << " % of command; summary " << of_stroke << " %, " << of_command << " %\n";
  EXPECT_NEAR(of_stroke, expected_of_stroke, 0.02);
  EXPECT_NEAR(of_command, expected_of_command, 0.02);
  EXPECT_GT(of_stroke - of_command, 1.0);  // the stroke (≈ 0.8 of the command) is what tells them apart
  // Closed loop: the output follows the command, so the two percentages agree to the tracking error (< 0.1 %).
  EXPECT_NEAR(Value(summary, "hysteresis_closed_loop_percent_of_stroke"),
              Value(summary, "hysteresis_closed_loop_percent_of_command"),
              1e-3 * Value(summary, "hysteresis_closed_loop_percent_of_command") + 1e-6);
}

// open_loop_voltage_V is the open-loop stage's voltage u = p/d_p (no clamping inside 0–9 µm at 0.12 µm/V); the log
// prints 12 significant digits, so the columns agree to 1e-11 relative.
TEST_F(PiezoTrackingTest, LogEndsWithTheOpenLoopVoltage) {
  (void)Run(Load(std::string(kTracking) + "piezo:\n  z:\n    piezo_coefficient: 0.12 um/V\nlogging:\n  every: 997\n"),
            "log");
  std::ifstream in(root_ / "log" / "log.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "sequence,time_s,command_m,open_loop_m,inverse_compensated_m,closed_loop_m,open_loop_voltage_V");
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> fields;
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(std::stod(field));
    ASSERT_EQ(fields.size(), 7u) << line;
    const double command = fields[2], voltage = fields[6];
    EXPECT_NEAR(voltage, command / 0.12e-6, 1e-11 * std::abs(voltage)) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 21);  // 20000 ticks, every 997th from 0
}

}  // namespace
}  // namespace nanoteleop::runner
