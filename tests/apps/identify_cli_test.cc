// End-to-end checks of `nanoteleop identify` for the series models (piezo-*, cantilever-thermal's Sader and plot),
// the fit-range options and the one-line stderr contract (docs/identify.md). Each recovered value must lie within
// 3 of its reported standard errors (a 3σ band: fails by chance < 0.3 % for a correct standard error; seeds are
// fixed, so the tests are deterministic).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "actuators/piezo_creep.h"
#include "actuators/piezo_hysteresis.h"
#include "common/physical_constants.h"
#include "tests/apps/cli_runner.h"
#include "tests/apps/hertz_equilibrium.h"
#include "tests/identification/simulated_thermal_log.h"

namespace nanoteleop {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using Result = testing::CliResult;
using testing::ReadFile;
using testing::RunCli;

std::string TempPath(const std::string& stem) { return testing::UniqueTempPath("identify_cli", stem); }

using testing::CountLines;
using testing::JsonNumber;

void ExpectWithin3Sigma(const std::string& json, const std::string& key, double truth) {
  const double value = JsonNumber(json, key), stderr_ = JsonNumber(json, key + "_stderr");
  ASSERT_TRUE(std::isfinite(value) && std::isfinite(stderr_) && stderr_ > 0.0) << key << "\n" << json;
  EXPECT_NEAR(value, truth, 3.0 * stderr_) << key;
}

void ExpectOneLineError(const std::string& arguments, const std::string& needle) {
  const Result r = RunCli(arguments);
  EXPECT_NE(r.exit_code, 0) << arguments;
  EXPECT_EQ(CountLines(r.err), 1) << arguments << "\n" << r.err;
  EXPECT_THAT(r.err, StartsWith("nanoteleop: error: ")) << arguments;
  EXPECT_THAT(r.err, HasSubstr(needle)) << arguments;
}

bool HaveMatplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0; }

// V14 Bouc–Wen loop (d_p 0.1 µm/V, A 0.3, B 0.02 1/V, Γ 0.01 1/V), two raised-cosine periods 0–100 V, 10 nm noise,
// written as voltage in V and displacement in µm.
std::string WriteBoucWenLog() {
  const actuators::BoucWenParams truth;
  const std::string path = TempPath("bw.csv");
  std::ofstream out(path);
  out << "U,z_um\n";
  std::mt19937 rng(31);
  std::normal_distribution<double> noise(0.0, 10e-9);
  actuators::BoucWenState state;
  char line[96];
  for (int i = 0; i <= 600; ++i) {
    const double u = 50.0 * (1.0 - std::cos(2.0 * common::kPi * i / 300));
    double x = 0.0;
    actuators::UpdateBoucWen(truth, u, &state, &x);
    std::snprintf(line, sizeof line, "%.17g,%.17g\n", u, (x + noise(rng)) * 1e6);
    out << line;
  }
  return path;
}

TEST(IdentifyCliTest, PiezoBoucWenJsonTableAndPlot) {
  const actuators::BoucWenParams truth;
  const std::string log = WriteBoucWenLog();
  const std::string columns = " --column voltage=U:V --column displacement=z_um:um";
  const Result r = RunCli("identify piezo-bouc-wen " + log + columns + " --json -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  ExpectWithin3Sigma(r.out, "piezo_coefficient_m_per_V", truth.piezo_gain);
  ExpectWithin3Sigma(r.out, "bouc_wen_a", truth.a);
  ExpectWithin3Sigma(r.out, "bouc_wen_b_per_V", truth.b);
  ExpectWithin3Sigma(r.out, "bouc_wen_gamma_per_V", truth.gamma);
  EXPECT_TRUE(std::isfinite(JsonNumber(r.out, "displacement_offset_m_stderr"))) << r.out;
  EXPECT_TRUE(std::isfinite(JsonNumber(r.out, "reduced_chi_square"))) << r.out;
  EXPECT_THAT(r.out, HasSubstr("\"correlation\""));
  EXPECT_THAT(r.out, HasSubstr("\"model\": \"piezo-bouc-wen\""));
  EXPECT_EQ(r.out.find("contact_point_m\""), std::string::npos) << "no contact point for a piezo model";

  const std::string table = TempPath("bw_table.csv");
  const std::string plot = TempPath("bw.png");
  const Result t = RunCli("identify piezo-bouc-wen " + log + columns + " -q --out " + table + " --plot " + plot);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const std::string rows = ReadFile(table);
  EXPECT_THAT(rows, StartsWith("file,model,youngs_modulus_Pa,youngs_modulus_Pa_stderr,contact_point_m,"
                               "contact_point_m_stderr,piezo_coefficient_m_per_V,piezo_coefficient_m_per_V_stderr,"));
  EXPECT_EQ(CountLines(rows), 2) << rows;
  if (HaveMatplotlib()) {
    EXPECT_TRUE(std::ifstream(plot).good()) << t.err;
    EXPECT_EQ(t.err, "");
  }
  const Result text = RunCli("identify piezo-bouc-wen " + log + columns);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("piezo_coefficient"));
  EXPECT_THAT(text.out, HasSubstr("correlation:"));
  // Force-curve options are refused rather than silently ignored.
  ExpectOneLineError("identify piezo-bouc-wen " + log + columns + " --loss huber",
                     "applies to force-curve models, not to piezo-bouc-wen");
  for (const auto& p : {log, table, plot}) std::remove(p.c_str());
}

// Log-law creep (γ = 0.015 per decade) after a 3 µm step at t = 2 s, logged 0–200 s every 20 ms, 2 nm noise.
TEST(IdentifyCliTest, PiezoCreepRecoversTheCreepCoefficient) {
  const actuators::LogCreepParams law;
  const actuators::CreepStep step{2.0, 3e-6};
  const std::string log = TempPath("creep.csv");
  {
    std::ofstream out(log);
    out << "t,z\n";
    std::mt19937 rng(8);
    std::normal_distribution<double> noise(0.0, 2e-9);
    char line[96];
    for (int i = 0; i <= 10000; ++i) {
      const double t = 0.02 * i;
      std::snprintf(line, sizeof line, "%.17g,%.17g\n", t,
                    (actuators::CalcLogCreepResponse(law, std::span(&step, 1), t) + noise(rng)) * 1e9);
      out << line;
    }
  }
  const std::string plot = TempPath("creep.png");
  const Result r = RunCli("identify piezo-creep " + log +
                          " --column time=t:s --column displacement=z:nm --step-time \"2 s\" --json -q --plot " + plot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectWithin3Sigma(r.out, "creep_coefficient", law.creep_factor);
  ExpectWithin3Sigma(r.out, "step_amplitude_m", 3e-6);
  if (HaveMatplotlib()) {
    EXPECT_TRUE(std::ifstream(plot).good()) << r.err;
  }
  // Refusals: one line each, naming what to fix.
  ExpectOneLineError("identify piezo-creep " + log + " --column time=t:s",
                     "piezo-creep needs --column displacement=COLUMN:UNIT (e.g. --column displacement=");
  // The series reader names its options by their library names; the CLI prints its flags in their place.
  ExpectOneLineError("identify piezo-creep " + log + " --column time=t:s --column displacement=height:nm",
                     "no column 'height' (--column displacement=height:nm); check --column");
  ExpectOneLineError("identify piezo-creep " + log + " --column time=t:s --column displacement=z:V",
                     "displacement in volts needs a sensitivity; give --sensitivity");
  ExpectOneLineError("identify piezo-creep " + log + " --column time=t:s --column displacement=z:nm --step-time 2",
                     "--step-time: \"2\" has no unit");
  ExpectOneLineError("identify piezo-creep " + log + " --column time=t:s --column displacement=z:nm --tip-radius "
                     "\"20 nm\" --fit-range \"-1 um:1 um\"",
                     "--fit-range/--fit-range-absolute/--fit-range-force applies to force-curve models");
  for (const auto& p : {log, plot}) std::remove(p.c_str());
}

// Simulated SHO thermal noise (f0 = 20 kHz, Q = 50, as in cli_test.cc): Sader is reported next to equipartition
// and the PSD plot is drawn; half a Sader geometry is refused.
TEST(IdentifyCliTest, ThermalSaderAndPlot) {
  const double k = 0.1;
  const std::string log = TempPath("thermal.csv");
  testing::WriteThermalDeflectionLog(log, 32768, 11);
  const std::string base = "identify cantilever-thermal " + log + " --column deflection=d_nm:nm --sample-rate \"200 kHz\"";
  const std::string plot = TempPath("thermal.png");
  const Result r = RunCli(base + " --sader-width \"30 um\" --sader-length \"125 um\" --json -q --plot " + plot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(JsonNumber(r.out, "spring_constant_sader_N_per_m"), 0.0) << r.out;
  EXPECT_GT(JsonNumber(r.out, "spring_constant_sader_N_per_m_stderr"), 0.0) << r.out;
  ExpectWithin3Sigma(r.out, "spring_constant_N_per_m", k * 0.817);  // OBD factor χ = 0.817 on a point-mass SHO
  if (HaveMatplotlib()) {
    EXPECT_TRUE(std::ifstream(plot).good()) << r.err;
    EXPECT_EQ(r.err, "");
  }
  ExpectOneLineError(base + " --sader-width \"30 um\"", "needs both --sader-width and --sader-length");
  ExpectOneLineError(base + " --fluid-density \"997 kg/m^3\"", "--fluid-density/--fluid-viscosity need --sader-width");
  for (const auto& p : {log, plot}) std::remove(p.c_str());
}

// A Hertz approach/retract (E = 1 MPa, ν = 0.5, R = 1 µm, k_c = 0.1 N/m, 0.2 nm deflection noise) written as a
// CSV, for the fit-range and stderr checks.
std::string WriteHertzCurve(double depth) {
  const double E = 1e6, nu = 0.5, R = 1e-6, k = 0.1, noise = 0.2e-9;
  const double K = 4.0 / 3.0 * E / (1.0 - nu * nu) * std::sqrt(R);
  std::mt19937 rng(4321);
  std::normal_distribution<double> gauss(0.0, noise);
  const std::string path = TempPath("hertz.csv");
  std::ofstream out(path);
  out << "z_nm,d_nm,segment\n";
  const int n = 1500;
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / (n - 1);
      const double h = s == 0 ? 1.0e-6 - (1.0e-6 + depth) * t : -depth + (1.0e-6 + depth) * t;
      const double deflection = h < 0.0 ? -h - testing::HertzEquilibriumIndentation(h, K, k) : 0.0;
      out << h * 1e9 << "," << (deflection + gauss(rng)) * 1e9 << "," << (s == 0 ? "approach" : "retract") << "\n";
    }
  }
  return path;
}

const char* kHertzColumns = " --column height=z_nm:nm --column deflection=d_nm:nm --column segment=segment"
                            " --spring-constant \"0.1 N/m\" --tip-radius \"1 um\" --json -q";

// The absolute range [−1 µm, 0.1 µm] equals the relative one here because the simulated contact is at tip
// position 0; the force range keeps the points between 0.5 and 20 nN. E within 3σ each time, and the fitted
// point counts follow the ranges.
TEST(IdentifyCliTest, AbsoluteAndForceFitRanges) {
  const std::string curve = WriteHertzCurve(0.6e-6);
  const Result all = RunCli("identify hertz-paraboloid " + curve + kHertzColumns);
  const Result absolute = RunCli("identify hertz-paraboloid " + curve + kHertzColumns +
                                 " --fit-range-absolute \"-300 nm:100 nm\"");
  const Result force = RunCli("identify hertz-paraboloid " + curve + kHertzColumns + " --fit-range-force \"0.5 nN:20 nN\"");
  for (const Result* r : {&all, &absolute, &force}) {
    ASSERT_EQ(r->exit_code, 0) << r->err;
    ExpectWithin3Sigma(r->out, "youngs_modulus_Pa", 1e6);
  }
  // The deflection noise 0.2 nm is force noise σ_F = k_c·0.2 nm = 20 pN, which the baseline's robust σ estimates
  // (1.4826·MAD over ~700 points: ±4 %; band 5σ). It also moves the tip position (height + deflection), so in
  // contact the residuals carry the indentation noise times the contact stiffness too (up to
  // 1.5·(4/3)E*√R·√δ_max = 2.3 N/m at 0.6 µm: ≤ 0.47 nN): the rms lies between σ_F and that.
  EXPECT_NEAR(JsonNumber(all.out, "baseline_noise_N"), 20e-12, 4e-12) << all.out;
  EXPECT_GT(JsonNumber(all.out, "residual_rms_N"), 20e-12) << all.out;
  EXPECT_LT(JsonNumber(all.out, "residual_rms_N"), 0.47e-9) << all.out;
  EXPECT_LT(JsonNumber(absolute.out, "num_points"), JsonNumber(all.out, "num_points"));
  EXPECT_LT(JsonNumber(force.out, "num_points"), JsonNumber(all.out, "num_points"));
  ExpectOneLineError("identify hertz-paraboloid " + curve + kHertzColumns + " --fit-range \"-1 um:0 um\"" +
                         " --fit-range-absolute \"-1 um:0 um\"",
                     "excludes");
  ExpectOneLineError("identify hertz-paraboloid " + curve + kHertzColumns + " --fit-range-force \"0.5 nm:20 nN\"",
                     "--fit-range-force lower");
  ExpectOneLineError("identify hertz-paraboloid " + curve + kHertzColumns + " --fit-range-force \"900 nN:1000 nN\"",
                     "force range");
  std::remove(curve.c_str());
}

// stderr carries only nanoteleop's own line: a sneddon-sphere fit of a curve indented beyond twice the radius is
// refused in one line, and one indented beyond R (valid, 1.5 R) prints nothing on stderr — the solver's glog
// warnings (identification/solver_logging.h) never reach it.
TEST(IdentifyCliTest, SneddonBeyondTheRadiusKeepsStderrToOneLine) {
  const std::string deep = WriteHertzCurve(8e-6);
  ExpectOneLineError("identify sneddon-sphere " + deep + kHertzColumns, "exceeds twice the tip radius");
  const std::string shallow = WriteHertzCurve(1.5e-6);
  const Result r = RunCli("identify sneddon-sphere " + shallow + kHertzColumns);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const auto& p : {deep, shallow}) std::remove(p.c_str());
}

}  // namespace
}  // namespace nanoteleop
