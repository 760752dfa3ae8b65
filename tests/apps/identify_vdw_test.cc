// `identify vdw-approach` on curves simulated by `nanoteleop force-curve` (issue 11 item 6), and the force-curve
// diagnostics of the identify pipeline (reduced_chi2_baseline_noise, the Hertz/Sneddon depth warning, the contact
// point of the text and JSON outputs). Parameters are off the defaults (A, R, k of the simulations; E, R, k, noise
// of the Hertz curves); each tolerance states where it comes from.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "identification/pipeline.h"
#include "common/random.h"
#include "identification/readers.h"
#include "tests/apps/cli_runner.h"
#include "tests/apps/hertz_equilibrium.h"
#include "tests/identification/monte_carlo_stats.h"

namespace nanoteleop::apps {
namespace {

using identification::IdentifyForceCurve;
using identification::IdentifyOptions;
using identification::IdentifyOutcome;
using ::testing::HasSubstr;
using nanoteleop::testing::JsonNumber;
using nanoteleop::testing::RunCli;

std::string TempPath(const std::string& stem) { return nanoteleop::testing::UniqueTempPath("identify_vdw", stem); }

struct Lever {
  double hamaker_J;
  double radius_m;
  double stiffness_N_per_m;
};

// A quasi-static force curve from `start` (capillary off: the approach is pure vdW before the jump-in), as CSV.
std::string SimulateForceCurve(const Lever& lever, const std::string& start) {
  const std::string path = TempPath("curve.csv");
  char sets[512];
  std::snprintf(sets, sizeof sets,
                " --set interaction.van_der_waals.hamaker_constant=\"%.10g J\" --set tip.radius=\"%.10g m\""
                " --set cantilever.stiffness=\"%.10g N/m\" --set interaction.capillary.enabled=false",
                lever.hamaker_J, lever.radius_m, lever.stiffness_N_per_m);
  const auto r = RunCli("force-curve" + std::string(sets) + " --set force_curve.start=\"" + start + "\" --out " +
                        path + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return path;
}

identification::ReaderOptions SimulationColumns(double stiffness) {
  identification::ReaderOptions reader;
  reader.csv_columns = {identification::MakeCsvColumn("height", "piezo_position_m", "m"),
                        identification::MakeCsvColumn("deflection", "deflection_m", "m"),
                        identification::MakeCsvColumn("segment", "segment", "")};
  reader.spring_constant_N_per_m = stiffness;
  return reader;
}

IdentifyOptions VdwOptions(const Lever& lever) {
  IdentifyOptions options;
  options.model = "vdw-approach";
  options.tip_radius_m = lever.radius_m;
  options.reader = SimulationColumns(lever.stiffness_N_per_m);
  return options;
}

// Gaussian deflection noise of `sigma` (m) on every sample, the force and tip position following it.
identification::AfmCurve WithDeflectionNoise(identification::AfmCurve curve, double sigma, double stiffness,
                                             common::RandomGenerator& rng) {
  for (identification::AfmSegment& segment : curve.segments) {
    for (std::size_t i = 0; i < segment.size() && sigma > 0.0; ++i) {
      segment.deflection_m[i] += sigma * rng.Normal();
      segment.force_N[i] = stiffness * segment.deflection_m[i];
    }
  }
  identification::ComputeTipPosition(curve);
  return curve;
}

// Curves from `force-curve`, for the starts whose fit was 27–43 % low in the issue, two levers, noiseless and with
// seeded deflection noise (σ_d = 0.5 pm: σ_F = k·σ_d = 0.04–0.18 pN against a 40–160 pN jump-in; small enough that
// 3σ of A stays below the 1 % on the stiff lever, σ ≈ 0.25 % there). Required: A within 1 % and within 3
// reported standard errors. On a noiseless curve the standard error comes from the simulation's own numerical
// residuals (10 significant digits in the CSV, the quasi-static solver's tolerance: the forces deviate from
// −AR/(6d²) by up to 6e-6 relative on the far tail, smoothly, so not as independent noise), and A is recovered to
// ≈ 2e-9: the 3σ band there gets a floor of 1e-7·A, 50× that numerical error and 1e5× below the 1 % bar. The
// jointly fitted offset of a simulation without offset is 0 within 3σ (plus 1e-17 N, 10× the simulation's largest
// absolute deviation from the law, 1.7e-18 N).
TEST(IdentifyVdwTest, SimulatedCurvesRecoverTheHamakerConstant) {
  common::RandomGenerator root(99);
  int curve_index = 0;
  for (const Lever& lever : {Lever{2.1e-19, 35e-9, 0.08}, Lever{6.0e-20, 12e-9, 0.35}}) {
    for (const char* start : {"30 nm", "60 nm", "300 nm"}) {
      const std::string path = SimulateForceCurve(lever, start);
      const IdentifyOptions options = VdwOptions(lever);
      const identification::AfmCurve clean = identification::ReadAfmCurve(path, options.reader);
      std::remove(path.c_str());
      common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(curve_index++));
      for (const double noise : {0.0, 0.5e-12}) {
        const IdentifyOutcome o =
            IdentifyForceCurve(WithDeflectionNoise(clean, noise, lever.stiffness_N_per_m, rng), "curve", options);
        const double a = o.fit.Value("hamaker_constant"), sigma = o.fit.StdErr("hamaker_constant");
        std::printf("  A = %.3g J, R = %.0f nm, k = %.2f N/m, start %s, noise %.1f pm: A = %.10g +- %.2g J\n",
                    lever.hamaker_J, lever.radius_m * 1e9, lever.stiffness_N_per_m, start, noise * 1e12, a, sigma);
        EXPECT_TRUE(o.fit.converged) << o.fit.termination;
        EXPECT_NEAR(a, lever.hamaker_J, 0.01 * lever.hamaker_J) << start;
        const double floor = noise > 0.0 ? 0.0 : 1e-7 * lever.hamaker_J;
        EXPECT_NEAR(a, lever.hamaker_J, 3.0 * sigma + floor) << start << ", noise " << noise;
        EXPECT_NEAR(o.fit.Value("baseline"), 0.0, 3.0 * o.fit.StdErr("baseline") + 1e-17) << start;
      }
    }
  }
}

// The fold of the static branch (fit window by the model's own range): a sample closer than the fold gap
// d_f = (AR/(3k_c))^{1/3} is no equilibrium (a dynamic curve's last point as the tip starts to fall: measured 2 %
// below the law at 0.98 d_f with `force-curve --model dynamic`). Such a point, inserted just before the jump-in
// of a quasi-static curve, must not move A: within 1e-6 relative of the clean curve's fit (both recover A to
// ≈ 2e-9, numerical floor of the first test). Kept, it carries the largest weight of the fit and moves A by 7 %.
TEST(IdentifyVdwTest, APointBeyondTheFoldIsNotFitted) {
  const Lever lever{2.1e-19, 35e-9, 0.08};
  const std::string path = SimulateForceCurve(lever, "60 nm");
  const IdentifyOptions options = VdwOptions(lever);
  identification::AfmCurve curve = identification::ReadAfmCurve(path, options.reader);
  std::remove(path.c_str());
  const double clean = IdentifyForceCurve(curve, "clean", options).fit.Value("hamaker_constant");
  identification::AfmSegment& approach = curve.segments[0];
  std::size_t jump = 1;
  for (std::size_t i = 1; i < approach.size(); ++i) {
    if (approach.force_N[i - 1] - approach.force_N[i] > approach.force_N[jump - 1] - approach.force_N[jump]) jump = i;
  }
  const double fold_gap = std::cbrt(lever.hamaker_J * lever.radius_m / (3.0 * lever.stiffness_N_per_m));
  const double gap = 0.98 * fold_gap;  // the simulation's surface is at tip position 0
  const double force = 0.98 * -lever.hamaker_J * lever.radius_m / (6.0 * gap * gap);
  const auto at = static_cast<std::ptrdiff_t>(jump);
  approach.force_N.insert(approach.force_N.begin() + at, force);
  approach.deflection_m.insert(approach.deflection_m.begin() + at, force / lever.stiffness_N_per_m);
  approach.tip_position_m.insert(approach.tip_position_m.begin() + at, gap);
  approach.height_piezo_m.insert(approach.height_piezo_m.begin() + at, gap - force / lever.stiffness_N_per_m);
  if (!approach.time_s.empty()) approach.time_s.insert(approach.time_s.begin() + at, approach.time_s[jump]);
  const IdentifyOutcome o = IdentifyForceCurve(curve, "with a fallen point", options);
  EXPECT_NEAR(o.fit.Value("hamaker_constant"), clean, 1e-6 * clean);
  EXPECT_GT(o.x_m.back(), fold_gap) << "the fitted window ends before the fold";
}

// With seeded deflection noise (3 pm on k = 0.12 N/m: σ_F = 0.36 pN against a 60 pN jump-in) on a 60 nm approach
// of A = 1.4e-19 J, R = 28 nm: the reported σ must cover the Monte-Carlo spread (monte_carlo_stats.h: coverage
// within 3σ >= 97 % and mean σ within 20 % of the spread over 150 trials, in Debug as well: 20 trials estimate
// the spread only to 1/√(2·19) = 16 %, and this seed's first 20 have a spread of 0.57 σ, p ≈ 0.003), the mean
// estimate within 3 standard errors of the mean (spread/√T) of the truth, and reduced_chi2_baseline_noise ≈ 1 on
// average: per trial it scatters by √(2/ν) ≈ 4 % (ν ≈ 1100 points) and by twice the relative error of the
// baseline's MAD σ, 1/√(0.74·m) ≈ 4 % for m ≈ 600 window points, ≈ 9 % together; the mean of T trials within 4 of
// its standard errors 9 %/√T plus 2 % for what the curvature of the vdW tail adds to the baseline window's σ.
TEST(IdentifyVdwTest, NoisyCurvesHaveCalibratedStandardErrors) {
  const Lever lever{1.4e-19, 28e-9, 0.12};
  const double deflection_noise = 3e-12;
  const std::string path = SimulateForceCurve(lever, "60 nm");
  const IdentifyOptions options = VdwOptions(lever);
  const identification::AfmCurve clean = identification::ReadAfmCurve(path, options.reader);
  std::remove(path.c_str());
  identification::testing::MonteCarloStats a_stats{{}, {}, lever.hamaker_J};
  double chi2_sum = 0.0;
  common::RandomGenerator root(20261218);
  constexpr int kTrials = 150;  // ~0.1 s per trial in Debug
  for (int trial = 0; trial < kTrials; ++trial) {
    common::RandomGenerator rng = root.Split(static_cast<std::uint64_t>(trial));
    const IdentifyOutcome o =
        IdentifyForceCurve(WithDeflectionNoise(clean, deflection_noise, lever.stiffness_N_per_m, rng), "noisy", options);
    ASSERT_TRUE(o.fit.converged) << o.fit.termination;
    const double a = o.fit.Value("hamaker_constant");
    a_stats.est.push_back(a);
    a_stats.err.push_back(o.fit.StdErr("hamaker_constant"));
    chi2_sum += o.fit.Value("reduced_chi2_baseline_noise");
  }
  identification::testing::ExpectCalibrated(a_stats, "vdW A (simulated, noisy)", 0.97, 0.20);
  const double trials = kTrials;
  double mean = 0.0, spread = 0.0;
  for (const double a : a_stats.est) mean += a / trials;
  for (const double a : a_stats.est) spread += (a - mean) * (a - mean) / (trials - 1.0);
  spread = std::sqrt(spread);
  std::printf("  mean A = %.6g J (bias %.2g of the spread), mean reduced_chi2_baseline_noise = %.4f\n", mean,
              (mean - lever.hamaker_J) / spread, chi2_sum / trials);
  EXPECT_NEAR(mean, lever.hamaker_J, 3.0 * spread / std::sqrt(trials));
  EXPECT_NEAR(chi2_sum / trials, 1.0, 0.02 + 4.0 * 0.09 / std::sqrt(trials));
}

// A Hertz approach/retract (E = 2.4 MPa, ν = 0.5, R = 400 nm, k_c = 0.05 N/m, 0.3 nm deflection noise, contact at
// tip position 0) from 1 µm above the pressed depth down to piezo `depth`, as CSV (the baseline window, the far half
// of the approach, stays out of contact); `max_indentation` gets the deepest true indentation.
std::string WriteHertzCurve(double depth, double* max_indentation) {
  const double E = 2.4e6, nu = 0.5, R = 400e-9, k = 0.05, noise = 0.3e-9;
  const double K = 4.0 / 3.0 * E / (1.0 - nu * nu) * std::sqrt(R);
  common::RandomGenerator rng(808);
  const std::string path = TempPath("hertz.csv");
  std::ofstream out(path);
  out << "z_nm,d_nm,segment\n";
  *max_indentation = 0.0;
  const int n = 1200;
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / (n - 1);
      const double top = depth + 1e-6;
      const double h = s == 0 ? top - (top + depth) * t : -depth + (top + depth) * t;
      double deflection = 0.0;
      if (h < 0.0) {
        const double indentation = nanoteleop::testing::HertzEquilibriumIndentation(h, K, k);
        *max_indentation = std::max(*max_indentation, indentation);
        deflection = -h - indentation;
      }
      char line[96];
      std::snprintf(line, sizeof line, "%.12g,%.12g,%s\n", h * 1e9, (deflection + noise * rng.Normal()) * 1e9,
                    s == 0 ? "approach" : "retract");
      out << line;
    }
  }
  return path;
}

IdentifyOptions HertzOptions(const std::string& model) {
  IdentifyOptions options;
  options.model = model;
  options.tip_radius_m = 400e-9;
  options.reader.csv_columns = {identification::MakeCsvColumn("height", "z_nm", "nm"),
                                identification::MakeCsvColumn("deflection", "d_nm", "nm"),
                                identification::MakeCsvColumn("segment", "segment", "")};
  options.reader.spring_constant_N_per_m = 0.05;
  return options;
}

// The depth warning (models_indentation.h: δ/R <= 0.1 for the paraboloid, 0.2747 for the exact sphere): a curve
// pressed to δ/R ≈ 0.06 warns for neither model, one pressed to δ/R ≈ 0.2 warns for hertz-paraboloid only, one
// to ≈ 0.4 for both. The fitted maximum indentation quoted in the warning is the generator's own (bisection)
// depth to the contact point's error (a few nm: 2 % band on δ/R).
TEST(IdentifyVdwTest, HertzDepthBeyondTheModelsValidityWarns) {
  const double radius = 400e-9;
  struct Case {
    double depth;
    bool paraboloid_warns;
    bool sphere_warns;
  };
  for (const Case& c : {Case{0.4e-6, false, false}, Case{1.2e-6, true, false}, Case{2.6e-6, true, true}}) {
    double deepest = 0.0;
    const std::string curve = WriteHertzCurve(c.depth, &deepest);
    std::printf("  piezo depth %.2g m: max indentation %.4g R\n", c.depth, deepest / radius);
    for (const auto& [model, warns] : {std::pair{std::string("hertz-paraboloid"), c.paraboloid_warns},
                                       std::pair{std::string("sneddon-sphere"), c.sphere_warns}}) {
      const IdentifyOutcome o = IdentifyForceCurve(curve, HertzOptions(model));
      ASSERT_EQ(o.warnings.size(), warns ? 1u : 0u) << model << " depth " << c.depth;
      if (!warns) continue;
      EXPECT_THAT(o.warnings[0].Plain(), HasSubstr(model + ": the deepest fitted indentation"));
      EXPECT_THAT(o.warnings[0].Plain(), HasSubstr(model == "hertz-paraboloid" ? "delta/R <= 0.1 " : "delta/R <= 0.275 "));
      const std::size_t at = o.warnings[0].Plain().find("delta/R = ");
      ASSERT_NE(at, std::string::npos);
      EXPECT_NEAR(std::stod(o.warnings[0].Plain().substr(at + 10)), deepest / radius, 0.02 * deepest / radius) << model;
    }
    std::remove(curve.c_str());
  }
}

// reduced_chi2_baseline_noise against independent values: ≈ 1 for the right law at every depth, although the
// residuals in contact carry (k_c + S)·ε, up to 20× the baseline's k_c·ε here (the key divides that gain out). The
// 0.3 nm deflection noise is σ_F = 15 pN; the baseline's MAD estimates it to ±4 % (≈ 600 window points: band
// ±20 %, 5σ), so χ²/ν is 1 within ±8 % from σ_b and ±6 % from ν ≈ 1100: band ±0.3 (≈ 3σ). ≫ 1 (> 10) when the cone
// law is forced on the deepest curve (36 measured; the free contact point absorbs less of the shape there).
TEST(IdentifyVdwTest, ReducedChiSquareAgainstTheBaselineNoise) {
  for (const double depth : {0.4e-6, 1.2e-6, 2.6e-6}) {
    double deepest = 0.0;
    const std::string curve = WriteHertzCurve(depth, &deepest);
    const IdentifyOutcome right = IdentifyForceCurve(curve, HertzOptions("hertz-paraboloid"));
    EXPECT_NEAR(right.fit.Value("baseline_noise"), 0.05 * 0.3e-9, 0.2 * 0.05 * 0.3e-9);
    EXPECT_NEAR(right.fit.Value("reduced_chi2_baseline_noise"), 1.0, 0.3) << depth;
    if (depth > 2e-6) {
      IdentifyOptions cone = HertzOptions("hertz-cone");
      cone.tip_radius_m.reset();
      cone.half_angle_rad = 0.35;
      const IdentifyOutcome wrong = IdentifyForceCurve(curve, cone);
      EXPECT_GT(wrong.fit.Value("reduced_chi2_baseline_noise"), 10.0);
    }
    std::remove(curve.c_str());
  }
}

// The text report and the JSON name the same contact point: the text's contact_point_m line equals the JSON's
// contact_point_m (to its 10 printed digits), which is the estimator's z_c minus the fitted offset, and lies within
// 3σ of the generator's contact at tip position 0. The JSON has the new keys and the warnings array.
TEST(IdentifyVdwTest, TextAndJsonReportTheSameContactPoint) {
  double deepest = 0.0;
  const std::string curve = WriteHertzCurve(1.2e-6, &deepest);
  const std::string args = "identify hertz-paraboloid " + curve +
                           " --column height=z_nm:nm --column deflection=d_nm:nm --column segment=segment"
                           " --spring-constant \"0.05 N/m\" --tip-radius \"400 nm\"";
  const auto json = RunCli(args + " --json");
  const auto text = RunCli(args);
  ASSERT_EQ(json.exit_code, 0) << json.err;
  ASSERT_EQ(text.exit_code, 0) << text.err;
  const double contact = JsonNumber(json.out, "contact_point_m");
  const double stderr_ = JsonNumber(json.out, "contact_point_m_stderr");
  EXPECT_NEAR(contact, 0.0, 3.0 * stderr_);
  EXPECT_NEAR(contact, JsonNumber(json.out, "contact_point_estimate_m") - JsonNumber(json.out, "contact_point_offset_m"),
              1e-9 * std::abs(JsonNumber(json.out, "contact_point_estimate_m")) + 1e-18);
  const std::string needle = "contact_point_m (contact tip position): ";
  const std::size_t at = text.out.find(needle);
  ASSERT_NE(at, std::string::npos) << text.out;
  EXPECT_NEAR(std::stod(text.out.substr(at + needle.size())), contact, 1e-9 * std::abs(contact) + 1e-18);
  EXPECT_EQ(text.out.find("\n  contact_point "), std::string::npos) << "the fitted offset is not called contact_point";
  EXPECT_THAT(text.out, HasSubstr("reduced_chi2_baseline_noise: "));
  EXPECT_THAT(text.out, HasSubstr("warning: hertz-paraboloid: the deepest fitted indentation"));
  const nlohmann::json parsed = nlohmann::json::parse(json.out);
  EXPECT_TRUE(parsed["reduced_chi2_baseline_noise"].is_number()) << json.out;
  ASSERT_EQ(parsed["warnings"].size(), 1u) << json.out;
  EXPECT_THAT(parsed["warnings"][0].get<std::string>(), HasSubstr("hertz-paraboloid: the deepest fitted indentation"));
  EXPECT_TRUE(parsed["parameters"]["contact_point_offset_m"]["value"].is_number()) << json.out;
  std::remove(curve.c_str());
}

}  // namespace
}  // namespace nanoteleop::apps
