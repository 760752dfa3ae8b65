// End-to-end checks of `nanoteleop identify piezo-creep --creep-law kelvin-voigt` through the program
// (docs/identify.md): recovery within 3 reported standard errors (a 3σ band fails by chance < 0.3 % for a correct
// standard error; the seed is fixed, so the test is deterministic), the JSON keys and text output, the plot, the
// unchanged log-law default and the one-line refusals with their exact messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "actuators/piezo_creep.h"
#include "tests/apps/cli_runner.h"

namespace nanoteleop {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using testing::CliResult;
using testing::RunCli;

using testing::CountLines;
using testing::JsonNumber;

void ExpectWithin3Sigma(const std::string& json, const std::string& key, double truth) {
  const double value = JsonNumber(json, key), stderr_ = JsonNumber(json, key + "_stderr");
  ASSERT_TRUE(std::isfinite(value) && std::isfinite(stderr_) && stderr_ > 0.0) << key << "\n" << json;
  EXPECT_LT(stderr_, 0.2 * std::abs(truth)) << key << ": the data must determine it";
  EXPECT_NEAR(value, truth, 3.0 * stderr_) << key;
}

// The whole stderr must be the one line "nanoteleop: error: " + message.
void ExpectRefusal(const std::string& arguments, const std::string& message) {
  const CliResult r = RunCli(arguments);
  EXPECT_NE(r.exit_code, 0) << arguments;
  EXPECT_EQ(CountLines(r.err), 1) << arguments << "\n" << r.err;
  EXPECT_EQ(r.err, "nanoteleop: error: " + message + "\n") << arguments;
}

std::string BaseName(const std::string& path) { return path.substr(path.rfind('/') + 1); }

bool HaveMatplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0; }

// g0 = 0.1 µm/V and C_i = 3, 2, 2, 3 nm/V on τ = 0.1, 1, 10, 100 s: a 20 V step at t = 0.5 s from a 1 µm level,
// simulated with the actuators' exact ZOH stepper, logged every 20 ms for 100.5 s with 2 nm noise (t in s, z in
// nm).
constexpr double kGain = 0.1e-6, kStepTime = 0.5, kStepV = 20.0, kLevel = 1e-6;
constexpr double kCompliance[4] = {3e-9, 2e-9, 2e-9, 3e-9};

std::string WriteStepLog(int samples_after_step) {
  actuators::KelvinVoigtCreepParams truth;
  truth.instantaneous_gain = kGain;
  truth.element_count = 4;
  for (int i = 0; i < 4; ++i) {
    truth.stiffness[static_cast<std::size_t>(i)] = 1.0 / kCompliance[i];
    truth.damping[static_cast<std::size_t>(i)] = 0.1 * std::pow(10.0, i) / kCompliance[i];
  }
  const double dt = 0.02;
  const actuators::KelvinVoigtCreepStepper stepper(truth, dt);
  const std::string path = testing::UniqueTempPath("identify_creep_cli", "step.csv");
  std::ofstream out(path);
  out << "t,z\n";
  std::mt19937 rng(23);
  std::normal_distribution<double> noise(0.0, 2e-9);
  actuators::KelvinVoigtCreepState state;
  const int before = static_cast<int>(std::lround(kStepTime / dt));
  char line[96];
  for (int k = 0; k < before + samples_after_step; ++k) {
    double y = 0.0;
    if (k == before) y = actuators::CalcKelvinVoigtCreepOutput(truth, state, kStepV);
    if (k > before) stepper.Step(kStepV, &state, &y);
    std::snprintf(line, sizeof line, "%.17g,%.17g\n", k * dt, (kLevel + y + noise(rng)) * 1e9);
    out << line;
  }
  return path;
}

const std::string kColumns = " --column time=t:s --column displacement=z:nm --step-time \"0.5 s\"";
const std::string kChain =
    " --creep-law kelvin-voigt --tau-min \"100 ms\" --tau-max \"100 s\" --elements-per-decade 1";

TEST(IdentifyCreepCliTest, KelvinVoigtChainRecoveredWithJsonTextAndPlot) {
  const std::string log = WriteStepLog(5001);
  const std::string plot = testing::UniqueTempPath("identify_creep_cli", "kv.png");
  const CliResult r =
      RunCli("identify piezo-creep " + log + kColumns + kChain + " --step-amplitude \"20 V\" --json -q --plot " + plot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectWithin3Sigma(r.out, "instantaneous_gain_m_per_V", kGain);
  double settled = kGain;
  for (int i = 0; i < 4; ++i) {
    ExpectWithin3Sigma(r.out, "compliance_" + std::to_string(i) + "_m_per_V", kCompliance[i]);
    ExpectWithin3Sigma(r.out, "stiffness_" + std::to_string(i) + "_V_per_m", 1.0 / kCompliance[i]);
    settled += kCompliance[i];
  }
  ExpectWithin3Sigma(r.out, "settled_gain_m_per_V", settled);
  EXPECT_EQ(JsonNumber(r.out, "time_constant_3_s"), 100.0);
  EXPECT_EQ(JsonNumber(r.out, "input_step_V"), kStepV);
  EXPECT_EQ(JsonNumber(r.out, "active_elements"), 4.0);
  EXPECT_EQ(JsonNumber(r.out, "num_points"), 5001.0);
  EXPECT_EQ(JsonNumber(r.out, "num_free"), 5.0);
  // Level before the step: mean of 25 samples, σ/5 = 0.4 nm; 2 nm is a 5σ band.
  EXPECT_NEAR(JsonNumber(r.out, "displacement_offset_m"), kLevel, 2e-9);
  // The residual rms estimates the 2 nm noise (relative spread √(2/5000) = 2 %, ±10 % is 5σ).
  EXPECT_NEAR(JsonNumber(r.out, "residual_rms_m"), 2e-9, 0.2e-9);
  EXPECT_TRUE(std::isfinite(JsonNumber(r.out, "reduced_chi_square")));
  EXPECT_THAT(r.out, HasSubstr("\"model\": \"piezo-creep\""));
  EXPECT_THAT(r.out, Not(HasSubstr("creep_coefficient")));
  if (HaveMatplotlib()) {
    EXPECT_TRUE(std::ifstream(plot).good()) << r.err;
  }

  // Text output: the parameter table and the correlation matrix of the five free parameters.
  const CliResult text = RunCli("identify piezo-creep " + log + kColumns + kChain + " --step-amplitude \"20 V\"");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("instantaneous_gain"));
  EXPECT_THAT(text.out, HasSubstr("compliance_3"));
  EXPECT_THAT(text.out, HasSubstr("stiffness_0"));
  EXPECT_THAT(text.out, HasSubstr("correlation:"));

  // The default creep law is still the log law, with its outputs.
  const CliResult log_law = RunCli("identify piezo-creep " + log + kColumns + " --json -q");
  ASSERT_EQ(log_law.exit_code, 0) << log_law.err;
  EXPECT_TRUE(std::isfinite(JsonNumber(log_law.out, "creep_coefficient")));
  EXPECT_THAT(log_law.out, Not(HasSubstr("instantaneous_gain")));
  for (const auto& p : {log, plot}) std::remove(p.c_str());
}

TEST(IdentifyCreepCliTest, RefusalsNameTheOptionAndTheRule) {
  const std::string log = WriteStepLog(5001);
  const std::string head = "identify piezo-creep " + log + kColumns;
  ExpectRefusal(head + " --creep-law kelvin-voigt --tau-min \"10 s\" --tau-max \"1 s\"",
                "--tau-max (1 s) must be > --tau-min (10 s)");
  ExpectRefusal(head + " --creep-law kelvin-voigt --tau-min \"0 s\"", "--tau-min (0 s) must be > 0");
  ExpectRefusal(head + " --creep-law kelvin-voigt --tau-min \"1 us\" --tau-max \"1e6 s\"",
                "--tau-min/--tau-max/--elements-per-decade give 25 chain elements; at most 24 (narrow the range or "
                "lower --elements-per-decade)");
  ExpectRefusal(head + " --tau-min \"1 s\"",
                "--tau-min/--tau-max/--elements-per-decade/--step-amplitude apply to piezo-creep --creep-law "
                "kelvin-voigt, not to the log law (--creep-law log, the default)");
  ExpectRefusal(head + " --creep-law log --step-amplitude \"10 V\"",
                "--tau-min/--tau-max/--elements-per-decade/--step-amplitude apply to piezo-creep --creep-law "
                "kelvin-voigt, not to the log law (--creep-law log, the default)");
  ExpectRefusal(head + " --creep-law kelvin-voigt --reference-time \"1 s\"",
                "--reference-time applies to the log law of piezo-creep, not to --creep-law kelvin-voigt");
  ExpectRefusal(head + " --creep-law kelvin-voigt --step-amplitude \"5 N\"",
                "--step-amplitude: \"5 N\" must be a voltage (e.g. \"10 V\") or a length (e.g. \"1 um\")");
  ExpectRefusal(head + " --creep-law kelvin-voigt --step-amplitude \"-5 V\"",
                BaseName(log) + ": the displacement moves against the sign of --step-amplitude");
  ExpectRefusal("identify piezo-bouc-wen " + log + " --column voltage=t:V --column displacement=z:nm "
                "--creep-law kelvin-voigt",
                "--creep-law applies to piezo-creep, not to piezo-bouc-wen");
  ExpectRefusal("identify piezo-bouc-wen " + log + " --column voltage=t:V --column displacement=z:nm "
                "--elements-per-decade 3",
                "--tau-min/--tau-max/--elements-per-decade/--step-amplitude applies to piezo-creep --creep-law "
                "kelvin-voigt, not to piezo-bouc-wen");
  std::remove(log.c_str());
  // Five samples at and after the step against a chain of four elements (+ g0 + one degree of freedom).
  const std::string short_log = WriteStepLog(5);
  ExpectRefusal("identify piezo-creep " + short_log + kColumns + kChain,
                BaseName(short_log) + ": too few samples (5) for piezo-creep (--creep-law kelvin-voigt); need at least 6 at or after "
                "--step-time (the chain has 4 elements; narrow --tau-min/--tau-max or lower --elements-per-decade)");
  std::remove(short_log.c_str());
}

}  // namespace
}  // namespace nanoteleop
