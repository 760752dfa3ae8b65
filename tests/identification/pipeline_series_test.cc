// Simulate → write a lab-style CSV → identify through the pipeline (identification/pipeline.h) for the piezo
// models and cantilever-thermal's Sader option; the refusals of the series reader (identification/series_csv.h).
// Each recovered parameter must lie within 3 of its reported standard errors: a 3σ band fails by chance with
// probability 0.27 % for correct standard errors; the seeds are fixed, so the tests are deterministic.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "actuators/piezo_creep.h"
#include "actuators/piezo_hysteresis.h"
#include "identification/pipeline.h"
#include "common/physical_constants.h"
#include "common/validation.h"
#include "identification/thermal_fit.h"
#include "tests/identification/simulated_thermal_log.h"

namespace nanoteleop::identification {
namespace {

using ::testing::HasSubstr;

std::string TempPath(const std::string& stem) {
  static int counter = 0;
  return ::testing::TempDir() + "/identify_series_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) +
         "_" + stem;
}

// Raised-cosine sweep 0–amplitude V, `periods` periods of `per_period` samples (the V14 input).
std::vector<double> RaisedCosine(int periods, int per_period, double amplitude) {
  std::vector<double> u;
  for (int i = 0; i <= periods * per_period; ++i) {
    u.push_back(0.5 * amplitude * (1.0 - std::cos(2.0 * common::kPi * i / per_period)));
  }
  return u;
}

// Writes "U,z_um" rows (voltage in V, displacement in µm): the unit conversion is part of what is tested.
std::string WriteLoopCsv(const std::vector<double>& u, const std::vector<double>& x_m) {
  const std::string path = TempPath("loop.csv");
  std::ofstream out(path);
  out << "# piezo loop, simulated\nU,z_um\n";
  char line[96];
  for (std::size_t i = 0; i < u.size(); ++i) {
    std::snprintf(line, sizeof line, "%.17g,%.17g\n", u[i], x_m[i] * 1e6);
    out << line;
  }
  return path;
}

SeriesIdentifyOptions LoopOptions(const std::string& model) {
  SeriesIdentifyOptions o;
  o.model = model;
  o.columns = {identification::MakeCsvColumn("voltage", "U", "V"),
               identification::MakeCsvColumn("displacement", "z_um", "um")};
  return o;
}

void ExpectWithin3Sigma(const identification::FitResult& fit, const std::string& name, double truth) {
  const double value = fit.Value(name), stderr_ = fit.StdErr(name);
  EXPECT_GT(stderr_, 0.0) << name;
  EXPECT_LT(stderr_, 0.2 * std::abs(truth)) << name << ": the data must determine it";
  EXPECT_NEAR(value, truth, 3.0 * stderr_) << name;
}

TEST(IdentifySeriesTest, BoucWenFromAVoltageDisplacementCsv) {
  const actuators::BoucWenParams truth;  // V14: d_p 0.1 µm/V, A 0.3, B 0.02 1/V, Γ 0.01 1/V
  const std::vector<double> u = RaisedCosine(2, 300, 100.0);
  const double offset = 0.4e-6, noise = 10e-9;
  std::mt19937 rng(2024);
  std::normal_distribution<double> gauss(0.0, noise);
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<double> x(u.size());
    actuators::BoucWenState state{0.0, u[0]};
    for (std::size_t i = 0; i < u.size(); ++i) {
      actuators::UpdateBoucWen(truth, u[i], &state, &x[i]);
      x[i] += offset + gauss(rng);
    }
    const std::string path = WriteLoopCsv(u, x);
    const IdentifyOutcome o = IdentifyPiezo(path, LoopOptions("piezo-bouc-wen"));
    std::remove(path.c_str());
    ASSERT_TRUE(o.fit.converged) << o.fit.termination;
    ExpectWithin3Sigma(o.fit, "piezo_coefficient", truth.piezo_gain);
    ExpectWithin3Sigma(o.fit, "bouc_wen_a", truth.a);
    ExpectWithin3Sigma(o.fit, "bouc_wen_b", truth.b);
    ExpectWithin3Sigma(o.fit, "bouc_wen_gamma", truth.gamma);
    EXPECT_NEAR(o.fit.Value("displacement_offset"), offset, 3.0 * o.fit.StdErr("displacement_offset"));
    // The rms residual estimates the noise: relative spread of a variance estimate from N ≈ 600 points is
    // √(2/N) ≈ 6 %, so ±20 % is > 3σ.
    EXPECT_NEAR(o.fit.Value("residual_rms"), noise, 0.2 * noise);
    EXPECT_EQ(o.series_x.size(), u.size());
    EXPECT_EQ(o.fit.correlation.rows(), 5);
  }
}

TEST(IdentifySeriesTest, PrandtlIshlinskiiWeightsFromAVoltageDisplacementCsv) {
  // Data from a PI operator with the fit's own threshold grid r_i = (i/n)·100 V (n = 6), so the model is exact
  // and every weight is identifiable.
  actuators::PrandtlIshlinskiiParams truth;
  truth.linear_weight = 0.05e-6;
  truth.operator_count = 6;
  const double weights[6] = {0.03e-6, 0.02e-6, 0.015e-6, 0.01e-6, 0.008e-6, 0.0};
  for (int i = 0; i < 6; ++i) {
    truth.thresholds[static_cast<std::size_t>(i)] = (i + 1) / 6.0 * 100.0;
    truth.weights[static_cast<std::size_t>(i)] = weights[i];
  }
  const std::vector<double> u = RaisedCosine(3, 200, 100.0);
  std::vector<double> x(u.size());
  actuators::PrandtlIshlinskiiState state;
  std::mt19937 rng(99);
  std::normal_distribution<double> gauss(0.0, 5e-9);
  for (std::size_t i = 0; i < u.size(); ++i) {
    actuators::UpdatePrandtlIshlinskii(truth, u[i], &state, &x[i]);
    x[i] += gauss(rng);
  }
  const std::string path = WriteLoopCsv(u, x);
  SeriesIdentifyOptions options = LoopOptions("piezo-prandtl-ishlinskii");
  options.play_operators = 6;
  options.max_threshold_V = 100.0;
  const IdentifyOutcome o = IdentifyPiezo(path, options);
  std::remove(path.c_str());
  ExpectWithin3Sigma(o.fit, "linear_weight", truth.linear_weight);
  // The last play (r = 100 V) never leaves zero on a 0–100 V sweep from the virgin state (F = max(u − r, 0)):
  // its weight is not determined by these data; the truth has it 0 and the fit holds it at its bound.
  for (int i = 0; i < 5; ++i) ExpectWithin3Sigma(o.fit, "weight_" + std::to_string(i), weights[i]);
  EXPECT_TRUE(o.fit.Get("weight_5").fixed);
  EXPECT_EQ(o.fit.Value("weight_5"), 0.0);
  EXPECT_EQ(o.fit.Value("threshold_0"), 100.0 / 6.0);
}

// Log-law creep after a 5 µm step at t = 1 s, level 2 µm before it, γ = 0.015 per decade (docs/models.md §12), logged
// every 10 ms for 100 s with 2 nm noise; time written in ms.
TEST(IdentifySeriesTest, LogCreepFromATimeDisplacementCsv) {
  const actuators::LogCreepParams law;  // γ = 0.015, t0 = 0.1 s
  const double step_time = 1.0, amplitude = 5e-6, level = 2e-6;
  const actuators::CreepStep step{step_time, amplitude};
  const std::string path = TempPath("creep.csv");
  {
    std::ofstream out(path);
    out << "t_ms\tz_um\n";
    std::mt19937 rng(5);
    std::normal_distribution<double> gauss(0.0, 2e-9);
    char line[96];
    for (int i = 0; i <= 10000; ++i) {
      const double t = 0.01 * i;
      const double x = level + actuators::CalcLogCreepResponse(law, std::span(&step, 1), t) + gauss(rng);
      std::snprintf(line, sizeof line, "%.17g\t%.17g\n", t * 1e3, x * 1e6);
      out << line;
    }
  }
  SeriesIdentifyOptions options;
  options.model = "piezo-creep";
  options.columns = {identification::MakeCsvColumn("time", "t_ms", "ms"),
                     identification::MakeCsvColumn("displacement", "z_um", "um")};
  options.step_time_s = step_time;
  const IdentifyOutcome o = IdentifyPiezo(path, options);
  std::remove(path.c_str());
  ExpectWithin3Sigma(o.fit, "step_amplitude", amplitude);
  ExpectWithin3Sigma(o.fit, "creep_coefficient", law.creep_factor);
  // The level before the step is the mean of 100 samples: σ/√100 = 0.2 nm, so 1 nm is a 5σ band.
  EXPECT_NEAR(o.fit.Value("displacement_offset"), level, 1e-9);
  EXPECT_FALSE(o.series_x.empty());
  EXPECT_GE(o.series_x.front(), law.reference_time);
}

// A Kelvin–Voigt chain (τ = 0.1, 1, 10, 100 s; g0 = 0.1 µm/V, C_i = 3, 2, 2, 3 nm/V) answering a 50 V step at
// t = 1 s from a 2 µm level, simulated with the actuators' exact ZOH stepper and logged every 10 ms for 101 s with
// 2 nm noise, time in ms and displacement in µm. Fitted on the same τ grid (--tau-min 100 ms --tau-max 100 s
// --elements-per-decade 1 --step-amplitude "50 V"): the gains come out in m/V, each within 3σ.
TEST(IdentifySeriesTest, KelvinVoigtCreepFromATimeDisplacementCsv) {
  const double step_time = 1.0, step_V = 50.0, level = 2e-6, dt = 0.01;
  const double compliance[4] = {3e-9, 2e-9, 2e-9, 3e-9};
  actuators::KelvinVoigtCreepParams truth;
  truth.instantaneous_gain = 0.1e-6;
  truth.element_count = 4;
  for (int i = 0; i < 4; ++i) {
    truth.stiffness[static_cast<std::size_t>(i)] = 1.0 / compliance[i];
    truth.damping[static_cast<std::size_t>(i)] = 0.1 * std::pow(10.0, i) / compliance[i];
  }
  const actuators::KelvinVoigtCreepStepper stepper(truth, dt);
  const std::string path = TempPath("kv_creep.csv");
  {
    std::ofstream out(path);
    out << "t_ms,z_um\n";
    std::mt19937 rng(17);
    std::normal_distribution<double> gauss(0.0, 2e-9);
    actuators::KelvinVoigtCreepState state;
    char line[96];
    for (int k = 0; k <= 10100; ++k) {
      const double t = k * dt;
      double y = 0.0;
      if (k == 100) y = actuators::CalcKelvinVoigtCreepOutput(truth, state, step_V);  // the step sample
      if (k > 100) {
        ASSERT_EQ(stepper.Step(step_V, &state, &y), actuators::PiezoStatus::kOk);
      }
      std::snprintf(line, sizeof line, "%.17g,%.17g\n", t * 1e3, (level + y + gauss(rng)) * 1e6);
      out << line;
    }
  }
  SeriesIdentifyOptions options;
  options.model = "piezo-creep";
  options.columns = {identification::MakeCsvColumn("time", "t_ms", "ms"),
                     identification::MakeCsvColumn("displacement", "z_um", "um")};
  options.step_time_s = step_time;
  options.kelvin_voigt = true;
  options.tau_min_s = 0.1;
  options.tau_max_s = 100.0;
  options.elements_per_decade = 1;
  options.input_step = step_V;
  options.input_step_is_voltage = true;
  const IdentifyOutcome o = IdentifyPiezo(path, options);
  ExpectWithin3Sigma(o.fit, "instantaneous_gain", truth.instantaneous_gain);
  double settled = truth.instantaneous_gain;
  for (int i = 0; i < 4; ++i) {
    const std::string index = std::to_string(i);
    ExpectWithin3Sigma(o.fit, "compliance_" + index, compliance[i]);
    EXPECT_EQ(o.fit.Get("compliance_" + index).unit, "m/V");
    EXPECT_DOUBLE_EQ(o.fit.Value("stiffness_" + index), 1.0 / o.fit.Value("compliance_" + index));
    EXPECT_EQ(o.fit.Get("stiffness_" + index).unit, "V/m");
    EXPECT_DOUBLE_EQ(o.fit.Value("damping_" + index),
                     o.fit.Value("time_constant_" + index) / o.fit.Value("compliance_" + index));
    settled += compliance[i];
  }
  ExpectWithin3Sigma(o.fit, "settled_gain", settled);
  EXPECT_EQ(o.fit.Value("active_elements"), 4.0);
  EXPECT_EQ(o.fit.Value("input_step"), step_V);
  // The level is the mean of the 100 samples before the step: σ/√100 = 0.2 nm, so 1 nm is a 5σ band.
  EXPECT_NEAR(o.fit.Value("displacement_offset"), level, 1e-9);
  // The residual rms estimates the 2 nm noise; relative spread √(2/N) ≈ 1.4 % for N ≈ 10⁴, so ±10 % is > 3σ.
  EXPECT_NEAR(o.fit.Value("residual_rms"), 2e-9, 0.2e-9);
  ASSERT_FALSE(o.series_x.empty());
  EXPECT_GT(o.series_x.front(), 0.0);  // the step sample (elapsed 0) is fitted but not plotted on the log axis
  EXPECT_EQ(o.series_x.size(), 10000u);

  // Defaults: without --step-amplitude the gains are this step's displacement amplitudes (m), and the τ grid runs
  // from the first sample after the step (10 ms) at 2 per decade up to the log's 100 s.
  SeriesIdentifyOptions defaults = options;
  defaults.tau_min_s.reset();
  defaults.tau_max_s.reset();
  defaults.elements_per_decade = 2;
  defaults.input_step.reset();
  const IdentifyOutcome d = IdentifyPiezo(path, defaults);
  std::remove(path.c_str());
  EXPECT_EQ(d.fit.Get("instantaneous_gain").unit, "m");
  EXPECT_NEAR(d.fit.Value("time_constant_0"), dt, 1e-12);
  EXPECT_TRUE(d.fit.Has("time_constant_8"));  // 10 ms · 10^{8/2} = 100 s
  EXPECT_FALSE(d.fit.Has("time_constant_9"));
  // g0·Δu is the jump at the step whatever the grid: 5 µm against the m/V fit's 50 V × g0.
  EXPECT_NEAR(d.fit.Value("instantaneous_gain"), step_V * truth.instantaneous_gain, 0.02e-6);
}

// One-line refusals of the series reader and of the piezo pipeline, each naming what to fix.
TEST(IdentifySeriesTest, RefusesBadLogs) {
  const auto write = [](const std::string& text) {
    const std::string path = TempPath("bad.csv");
    std::ofstream(path) << text;
    return path;
  };
  const auto expect_refusal = [](const std::function<void()>& run, const std::string& needle) {
    try {
      run();
      ADD_FAILURE() << "no refusal; expected: " << needle;
    } catch (const common::ValidationError& error) {
      EXPECT_THAT(error.what(), HasSubstr(needle));
      EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos) << "one line: " << error.what();
    }
  };
  std::string rows = "U,z_um\n";
  for (int i = 0; i < 40; ++i) rows += std::to_string(i) + "," + std::to_string(0.1 * i) + "\n";
  const std::string good = write(rows);
  SeriesIdentifyOptions bw = LoopOptions("piezo-bouc-wen");
  SeriesIdentifyOptions missing = bw;
  missing.columns.pop_back();
  expect_refusal([&] { IdentifyPiezo(good, missing); },
                 "piezo-bouc-wen needs SeriesIdentifyOptions.columns displacement=COLUMN:UNIT (e.g. "
                 "SeriesIdentifyOptions.columns displacement=");
  SeriesIdentifyOptions wrong_column = bw;
  wrong_column.columns[1].column = "height";
  expect_refusal([&] { IdentifyPiezo(good, wrong_column); },
                 "no column 'height' (SeriesIdentifyOptions.columns displacement=height:um); check "
                 "SeriesIdentifyOptions.columns");
  SeriesIdentifyOptions wrong_unit = bw;
  wrong_unit.columns[0].unit = "nm";
  expect_refusal([&] { IdentifyPiezo(good, wrong_unit); }, "SeriesIdentifyOptions.columns voltage=U:nm: ");
  const std::string nan = write("U,z_um\n0,0\n1,0.1\n2,nan\n3,0.3\n");
  expect_refusal([&] { IdentifyPiezo(nan, bw); },
                 "bad.csv: data row 3 has no finite number in column 'z_um' (text, empty or NaN); remove or fix the row");
  const std::string infinite = write("U,z_um\n0,0\n-inf,0.1\n");
  expect_refusal([&] { IdentifyPiezo(infinite, bw); }, "bad.csv: data row 2 has no finite number in column 'U' (-inf)");
  const std::string ragged = write("U,z_um\n0,0\n1\n");
  expect_refusal([&] { IdentifyPiezo(ragged, bw); }, "bad.csv: line 3 has 1 fields, the header 2; fix the file");
  const std::string few = write("U,z_um\n0,0\n1,0.1\n2,0.2\n3,0.3\n");
  expect_refusal([&] { IdentifyPiezo(few, bw); }, "too few samples (4) for piezo-bouc-wen");
  SeriesIdentifyOptions warm = bw;
  warm.warmup_samples = 30;
  expect_refusal([&] { IdentifyPiezo(good, warm); }, "too few samples (40)");
  const std::string flat = write(std::string("U,z_um\n") + [] {
    std::string r;
    for (int i = 0; i < 40; ++i) r += "5," + std::to_string(0.1 * i) + "\n";
    return r;
  }());
  expect_refusal([&] { IdentifyPiezo(flat, bw); }, "the voltage is constant");
  SeriesIdentifyOptions creep;
  creep.model = "piezo-creep";
  creep.columns = {identification::MakeCsvColumn("time", "t", "s"),
                   identification::MakeCsvColumn("displacement", "z", "um")};
  const std::string backwards = write("t,z\n0.1,1\n0.2,1\n0.15,1\n0.3,1\n0.4,1\n0.5,1\n0.6,1\n");
  expect_refusal([&] { IdentifyPiezo(backwards, creep); }, "time does not increase at data row 3");
  const std::string short_creep = write("t,z\n0,1\n0.05,1\n0.1,1\n0.2,1\n");
  expect_refusal([&] { IdentifyPiezo(short_creep, creep); }, "too few samples (2) for piezo-creep");
  SeriesIdentifyOptions pi = LoopOptions("piezo-prandtl-ishlinskii");
  pi.play_operators = 40;
  expect_refusal([&] { IdentifyPiezo(good, pi); }, "SeriesIdentifyOptions.play_operators (40) must be in [1, 32]");
  SeriesIdentifyOptions kv = creep;
  kv.kelvin_voigt = true;
  kv.tau_min_s = 0.1;
  kv.tau_max_s = 100.0;
  kv.elements_per_decade = 1;
  const std::string five = write("t,z\n0,1\n1,1.1\n2,1.2\n3,1.25\n4,1.3\n");
  expect_refusal([&] { IdentifyPiezo(five, kv); },
                 "too few samples (5) for piezo-creep (SeriesIdentifyOptions.kelvin_voigt); need at least 6 at or "
                 "after SeriesIdentifyOptions.step_time_s (the chain has 4 elements");
  SeriesIdentifyOptions reversed = kv;
  reversed.tau_max_s = 0.01;
  expect_refusal([&] { IdentifyPiezo(five, reversed); }, "SeriesIdentifyOptions.tau_max_s (10 ms) must be > SeriesIdentifyOptions.tau_min_s (100 ms)");
  SeriesIdentifyOptions too_many = kv;
  too_many.tau_min_s = 1e-6;
  too_many.tau_max_s = 1e6;
  too_many.elements_per_decade = 2;
  expect_refusal([&] { IdentifyPiezo(five, too_many); }, "give 25 chain elements; at most 24");
  SeriesIdentifyOptions falling = kv;
  falling.tau_max_s = 1.0;
  falling.input_step = -10.0;
  falling.input_step_is_voltage = true;
  expect_refusal([&] { IdentifyPiezo(five, falling); }, "the displacement moves against the sign of SeriesIdentifyOptions.input_step");
  for (const auto& p : {good, nan, few, flat, backwards, short_creep, five}) std::remove(p.c_str());
}

// A refusal naming options carries the fields apart from the text, so a front end can name them its own way.
TEST(IdentifySeriesTest, OptionErrorsLetAFrontEndNameTheFields) {
  SeriesIdentifyOptions options;
  options.model = "piezo-creep";
  options.tau_min_s = 2.0;
  options.tau_max_s = 1.0;
  try {
    ValidateSeriesOptions(options);
    ADD_FAILURE() << "no refusal";
  } catch (const OptionError& error) {
    EXPECT_STREQ(error.what(),
                 "SeriesIdentifyOptions.tau_max_s (1 s) must be > SeriesIdentifyOptions.tau_min_s (2 s)");
    const std::string renamed = error.message().Render([](const std::string& field) { return "<" + field + ">"; });
    EXPECT_EQ(renamed, "<SeriesIdentifyOptions.tau_max_s> (1 s) must be > <SeriesIdentifyOptions.tau_min_s> (2 s)");
  }
}

// Sader next to equipartition: the pipeline reports spring_constant_sader with the fitted f0 and Q put through
// identification::CalcSaderSpringConstant (tested against its own references in thermal_fit_test.cc), and a
// propagated standard error. Simulated SHO thermal noise as in cli_test.cc (f0 = 20 kHz, Q = 50).
TEST(IdentifySeriesTest, ThermalReportsSaderNextToEquipartition) {
  const double fs = 200e3, f0 = 20e3;
  const std::string path = TempPath("thermal.csv");
  nanoteleop::testing::WriteThermalDeflectionLog(path, 65536, 7);
  SeriesIdentifyOptions options;
  options.model = "cantilever-thermal";
  options.columns = {identification::MakeCsvColumn("deflection", "d_nm", "nm")};
  options.sample_rate_Hz = fs;
  options.sader.enabled = true;
  options.sader.width = 30e-6;
  options.sader.length = 125e-6;
  const IdentifyOutcome o = IdentifyThermal(path, options);
  std::remove(path.c_str());
  const double expected = identification::CalcSaderSpringConstant(options.sader, o.fit.Value("resonance_frequency"),
                                                                   o.fit.Value("quality_factor"));
  EXPECT_DOUBLE_EQ(o.fit.Value("spring_constant_sader"), expected);
  EXPECT_GT(o.fit.StdErr("spring_constant_sader"), 0.0);
  EXPECT_TRUE(o.fit.Has("spring_constant"));
  // The plotted model is the fitted SHO + white law: at f0 it equals A_w + P·Q².
  ASSERT_FALSE(o.series_x.empty());
  std::size_t nearest = 0;
  for (std::size_t i = 0; i < o.series_x.size(); ++i) {
    if (std::abs(o.series_x[i] - f0) < std::abs(o.series_x[nearest] - f0)) nearest = i;
  }
  EXPECT_GT(o.series_model[nearest], 100.0 * o.fit.Value("white_level"));
}

}  // namespace
}  // namespace nanoteleop::identification
