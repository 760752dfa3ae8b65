// The piezo identification loop closed through the program (docs/identify.md "Scenario keys"): `run` a
// piezo_tracking scenario with non-default Bouc–Wen keys, `identify piezo-bouc-wen` its log.csv (open-loop
// voltage and displacement), recover the scenario's keys, feed the printed `scenario_keys` back with --set (and
// the text output's YAML snippet as a scenario file) and get the original run's hysteresis summary; the log-law
// creep keys of `identify piezo-creep`; no keys for the models without a scenario form.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "actuators/piezo_creep.h"
#include "tests/apps/cli_runner.h"

namespace nanoteleop {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::CliResult;
using testing::RunCli;

// The scenario's z stage: d_p = 0.12 µm/V, A = 0.25, B = 0.03 1/V, Γ = 0.005 1/V, creep off, tracking a 0.1 Hz
// triangle from 0 to 8 µm (0–66.7 V) for two periods at dt = 250 µs, every tick logged (80000 rows).
constexpr double kPiezoGain = 0.12e-6, kA = 0.25, kB = 0.03, kGamma = 0.005;
constexpr const char* kTrackingYaml =
    "experiment:\n  kind: piezo_tracking\n  name: piezo_loop\n"
    "piezo_tracking:\n  offset: 0 um\n  amplitude: 8 um\n  frequency: 0.1 Hz\n  cycles: 2\n  time_step: 250 us\n";
constexpr const char* kStageYaml =
    "piezo:\n  z:\n    piezo_coefficient: 0.12 um/V\n    bouc_wen_a: 0.25\n    bouc_wen_b: 0.03 1/V\n"
    "    bouc_wen_gamma: 0.005 1/V\n    creep_factor: 0\n";
constexpr const char* kLoopColumns = " --column voltage=open_loop_voltage_V:V --column displacement=open_loop_m:m";
constexpr int kRowsPerPeriod = 40000;  // 10 s / 250 µs
constexpr const char* kModes[] = {"open_loop", "inverse_compensated", "closed_loop"};

class IdentifyPiezoLoopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::UniqueTempPath("identify_piezo_loop", "dir");
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  // `nanoteleop run` into dir_/out; returns summary.json.
  nlohmann::json Run(const std::string& arguments, const std::string& out) const {
    const CliResult r = RunCli("run " + arguments + " --out " + dir_ + "/" + out + " --no-plot -q");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(dir_ + "/" + out + "/summary.json");
    return in ? nlohmann::json::parse(in) : nlohmann::json::object();
  }

  std::string dir_;
};

// "1.2e-07 m/V" → 1.2e-07, with the unit checked.
double NumberOf(const std::string& quantity, const std::string& unit) {
  std::size_t end = 0;
  const double value = std::stod(quantity, &end);
  EXPECT_EQ(quantity.substr(end), unit.empty() ? "" : " " + unit) << quantity;
  return value;
}

double Parameter(const nlohmann::json& fit, const char* name) { return fit["parameters"][name]["value"].get<double>(); }

// Tolerance of the recovered keys. The log is noise-free, so the reported standard errors (≈ 1e-8 relative, from
// the residual rms) only measure round-off and model mismatch; the fit is checked against the mismatch instead:
// - mechanics: the logged x(t + dt) answers the voltage held over the tick; on a ramp the 2 kHz, ζ = 0.7 second
//   order lags by 2ζ/ω_n = 111 µs and the hold leads by dt/2 = 125 µs, net 14 µs, i.e. a displacement error of
//   δ = 2f·14 µs = 2.8e-6 of the stroke;
// - start: the stage is virgin at 0 V, the fit at the first logged tick (3.3 mV); --warmup-samples over the first
//   period lets the difference decay (by e^{−(B ± Γ)·ΔU} ≈ e^{−4} per cycle, to < 1e-6 of the stroke);
// - the log's 12 significant digits: 1e-12.
// The fit amplifies the mismatch by its conditioning (A and Γ correlate at 0.94): measured ≤ 7·δ; the tolerance
// is 100·δ = 3e-4 relative for d_p, A and B, and 3e-4·B for Γ (the branch rates are B ± Γ, so Γ's error is on
// B's scale). A key that did not reach the stage would be off by its whole change from the default (≥ 17 %).
constexpr double kKeyTolerance = 3e-4;

// The loop widths of two runs whose keys agree within kKeyTolerance: a loop of ≤ 10 % of the stroke changes by
// ≤ 10 %·3e-4 = 3e-3 points for a relative change 3e-4 of its shape; 1e-3 points is a third of that (measured
// 2e-5).
constexpr double kPercentTolerance = 1e-3;

TEST_F(IdentifyPiezoLoopTest, BoucWenFitOfARunLogReproducesTheRun) {
  const std::string scenario = Write("loop.yaml", std::string(kTrackingYaml) + kStageYaml);
  const nlohmann::json original = Run(scenario, "original");
  const std::string log = dir_ + "/original/log.csv";

  const std::string fit_args = "identify piezo-bouc-wen " + log + kLoopColumns + " --warmup-samples " +
                               std::to_string(kRowsPerPeriod);
  const CliResult r = RunCli(fit_args + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json fit = nlohmann::json::parse(r.out);
  ASSERT_TRUE(fit.contains("scenario_keys")) << r.out;
  EXPECT_FALSE(fit.contains("scenario_keys_refused"));
  const nlohmann::json& keys = fit["scenario_keys"];
  ASSERT_EQ(keys.size(), 4u) << keys.dump();

  // The printed keys are the fitted parameters (10 significant digits) ...
  const double d_p = NumberOf(keys["piezo.z.piezo_coefficient"], "m/V");
  const double a = NumberOf(keys["piezo.z.bouc_wen_a"], "");
  const double b = NumberOf(keys["piezo.z.bouc_wen_b"], "1/V");
  const double gamma = NumberOf(keys["piezo.z.bouc_wen_gamma"], "1/V");
  const std::vector<std::pair<double, const char*>> printed = {
      {d_p, "piezo_coefficient"}, {a, "bouc_wen_a"}, {b, "bouc_wen_b"}, {gamma, "bouc_wen_gamma"}};
  for (const auto& [value, name] : printed) {
    const double fitted = Parameter(fit, name);
    EXPECT_NEAR(value, fitted, 1e-9 * std::abs(fitted)) << name;
    EXPECT_GT(fit["parameters"][name]["stderr"].get<double>(), 0.0) << name;
  }
  // ... and those of the scenario.
  EXPECT_NEAR(d_p, kPiezoGain, kKeyTolerance * kPiezoGain);
  EXPECT_NEAR(a, kA, kKeyTolerance * kA);
  EXPECT_NEAR(b, kB, kKeyTolerance * kB);
  EXPECT_NEAR(gamma, kGamma, kKeyTolerance * kB);

  // Fed back as --set over the default stage keys (creep off as in the original; the loop fit does not see it):
  // the same hysteresis summary.
  std::string sets = " --set piezo.z.creep_factor=0";
  for (const auto& [key, value] : keys.items()) sets += " --set \"" + key + "=" + value.get<std::string>() + "\"";
  const nlohmann::json refitted = Run(Write("tracking.yaml", kTrackingYaml) + sets, "refitted");
  for (const char* mode : kModes) {
    const std::string key = std::string("hysteresis_") + mode + "_percent";
    ASSERT_TRUE(original[key].is_number() && refitted[key].is_number()) << key;
    EXPECT_NEAR(refitted[key].get<double>(), original[key].get<double>(), kPercentTolerance) << key;
  }
  EXPECT_GT(original["hysteresis_open_loop_percent"].get<double>(), 5.0);

  // The text output's snippet under "scenario keys:" is scenario YAML: the same stage as the --set run.
  const CliResult text = RunCli(fit_args);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  const std::string marker = "scenario keys:\n";
  const auto at = text.out.find(marker);
  ASSERT_NE(at, std::string::npos) << text.out;
  const std::string snippet = text.out.substr(at + marker.size());
  EXPECT_THAT(snippet, ::testing::StartsWith("piezo:\n  z:\n    piezo_coefficient: " +
                                             keys["piezo.z.piezo_coefficient"].get<std::string>() + "\n"));
  const nlohmann::json pasted =
      Run(Write("pasted.yaml", std::string(kTrackingYaml) + snippet) + " --set piezo.z.creep_factor=0", "pasted");
  for (const char* mode : kModes) {
    const std::string key = std::string("hysteresis_") + mode + "_percent";
    EXPECT_EQ(pasted[key], refitted[key]) << key;
  }

  // Prandtl–Ishlinskii has no scenario form: no keys.
  const CliResult pi = RunCli("identify piezo-prandtl-ishlinskii " + log + kLoopColumns + " --json");
  ASSERT_EQ(pi.exit_code, 0) << pi.err;
  EXPECT_THAT(pi.out, Not(HasSubstr("scenario_keys")));
  const CliResult pi_text = RunCli("identify piezo-prandtl-ishlinskii " + log + kLoopColumns);
  EXPECT_THAT(pi_text.out, Not(HasSubstr("scenario keys:")));
}

// Log-law creep γ after a 3 µm step at t = 1 s, logged 0–100 s every 20 ms with 2 nm seeded noise (t in s, z in
// nm); γ within 3 reported standard errors (a correct stderr fails < 0.3 % of seeds; the seed is fixed).
std::string WriteCreepLog(const std::string& path, double creep_factor) {
  const actuators::LogCreepParams law{creep_factor, 0.1};
  const actuators::CreepStep step{1.0, 3e-6};
  std::ofstream out(path);
  out << "t,z\n";
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 2e-9);
  char line[96];
  for (int i = 0; i <= 5000; ++i) {
    const double t = 0.02 * i;
    std::snprintf(line, sizeof line, "%.17g,%.17g\n", t,
                  (1e-6 + actuators::CalcLogCreepResponse(law, std::span(&step, 1), t) + noise(rng)) * 1e9);
    out << line;
  }
  return path;
}

constexpr const char* kCreepColumns = " --column time=t:s --column displacement=z:nm --step-time \"1 s\"";

TEST_F(IdentifyPiezoLoopTest, LogCreepFitPrintsTheCreepKeys) {
  const std::string log = WriteCreepLog(dir_ + "/creep.csv", 0.02);
  const CliResult r = RunCli("identify piezo-creep " + log + kCreepColumns + " --reference-time \"0.5 s\" --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json fit = nlohmann::json::parse(r.out);
  ASSERT_TRUE(fit.contains("scenario_keys")) << r.out;
  const nlohmann::json& keys = fit["scenario_keys"];
  ASSERT_EQ(keys.size(), 2u) << keys.dump();
  const double gamma = NumberOf(keys["piezo.z.creep_factor"], "");
  const double fitted = Parameter(fit, "creep_coefficient");
  EXPECT_NEAR(gamma, fitted, 1e-9 * fitted);
  // The law with t0 = 0.5 s: 1 + γ'·log10(t/0.5 s) = (1 + γ·log10(t/0.1 s))/(1 + γ·log10 5), γ' = γ/(1 + γ·log10 5).
  const double truth = 0.02 / (1 + 0.02 * std::log10(5.0));
  EXPECT_NEAR(gamma, truth, 3.0 * fit["parameters"]["creep_coefficient"]["stderr"].get<double>());
  EXPECT_EQ(keys["piezo.z.creep_reference_time"], "0.5 s");
  EXPECT_FALSE(fit.contains("scenario_keys_refused"));
  // The scenario takes them.
  const nlohmann::json run = Run("--set experiment.kind=piezo_tracking --set \"piezo.z.creep_factor=" +
                                     keys["piezo.z.creep_factor"].get<std::string>() +
                                     "\" --set \"piezo.z.creep_reference_time=0.5 s\"",
                                 "creep_run");
  EXPECT_EQ(run["status"], "ok");

  const CliResult text = RunCli("identify piezo-creep " + log + kCreepColumns);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("scenario keys:\npiezo:\n  z:\n    creep_factor: "));
  EXPECT_THAT(text.out, HasSubstr("\n    creep_reference_time: 0.1 s\n"));

  // The Kelvin–Voigt chain has no scenario form: no keys.
  const CliResult chain = RunCli("identify piezo-creep " + log + kCreepColumns + " --creep-law kelvin-voigt --json");
  ASSERT_EQ(chain.exit_code, 0) << chain.err;
  EXPECT_THAT(chain.out, Not(HasSubstr("scenario_keys")));
}

TEST_F(IdentifyPiezoLoopTest, KeysTheStageRefusesAreMarked) {
  const std::string log = WriteCreepLog(dir_ + "/fast_creep.csv", 0.15);  // beyond the stage's γ <= 0.1
  const CliResult r = RunCli("identify piezo-creep " + log + kCreepColumns + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json fit = nlohmann::json::parse(r.out);
  ASSERT_TRUE(fit.contains("scenario_keys_refused")) << r.out;
  EXPECT_THAT(fit["scenario_keys_refused"].get<std::string>(), HasSubstr("log_creep.creep_factor ("));
  EXPECT_THAT(fit["scenario_keys_refused"].get<std::string>(), HasSubstr(") must be in [0, 0.1]"));
  const CliResult text = RunCli("identify piezo-creep " + log + kCreepColumns);
  EXPECT_THAT(text.out, HasSubstr("scenario keys:\n# refused by the piezo_tracking stage: log_creep.creep_factor ("));
}

}  // namespace
}  // namespace nanoteleop
