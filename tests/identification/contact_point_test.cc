// Contact-point estimators on synthetic Hertz approach curves with a known contact point.
//
// Curve: base height h from 3 µm down to −1 µm in n = 2000 steps (Δh = 2 nm), cantilever k = 0.05 N/m,
// sample F = A·(z_c − z)^1.5 with A = 2 N/m^1.5 (2 nN at 1 µm indentation), z_c = 0.4 µm, solved
// self-consistently with z = h + F/k; white force noise σ = 10 pN (RandomGenerator, seeded) added to the
// deflection signal, so the tip position is noisy too. Every tolerance below is built from
//   Δz  = 2 nm, the sampling step of the tip position out of contact,
//   δ_σ = (σ/A)^(2/3) = 29 nm, the indentation at which the contact force equals one noise σ — the depth over
//         which a single sample cannot tell contact from baseline,
//   and, for the biased methods, the bias predicted in contact_point.h with its noise jitter
//   σ / (dF/dδ) at the operating point.
// Each estimator is checked on 8 seeds.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/random.h"
#include "identification/contact_point.h"
#include "identification/readers.h"

namespace nanoteleop::identification {
namespace {

constexpr double kK = 0.05;       // N/m
constexpr double kA = 2.0;        // N/m^1.5
constexpr double kZc = 0.4e-6;    // m
constexpr double kSigma = 10e-12;  // N
constexpr std::size_t kN = 2000;
constexpr double kH0 = 3e-6;
constexpr double kH1 = -1e-6;
constexpr double kDz = (kH0 - kH1) / (kN - 1);
const double kDeltaSigma = std::pow(kSigma / kA, 2.0 / 3.0);

// Exact Hertz force at base height h: F = A·(z_c − h − F/k)^1.5, by bisection on F.
double HertzForce(double h) {
  if (h >= kZc) return 0.0;
  double lo = 0.0;
  double hi = kA * std::pow(kZc - h, 1.5);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double gap = kZc - h - mid / kK;
    const double rhs = gap > 0 ? kA * std::pow(gap, 1.5) : 0.0;
    (mid > rhs ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

AfmSegment HertzApproach(std::uint64_t seed, double sigma = kSigma) {
  common::RandomGenerator rng(seed);
  AfmSegment s;
  s.kind = SegmentKind::kApproach;
  s.name = "synthetic";
  for (std::size_t i = 0; i < kN; ++i) {
    const double h = kH0 + (kH1 - kH0) * static_cast<double>(i) / (kN - 1);
    const double f = HertzForce(h) + sigma * rng.Normal();
    s.height_piezo_m.push_back(h);
    s.force_N.push_back(f);
    s.deflection_m.push_back(f / kK);
    s.tip_position_m.push_back(h + f / kK);
    s.time_s.push_back(1e-3 * static_cast<double>(i));
  }
  return s;
}

ContactPoint Estimate(std::uint64_t seed, const ContactPointOptions& options) {
  return CalcContactPoint(HertzApproach(seed), kSigma, options, "synthetic");
}

TEST(ContactPoint, BaselineDeviationDefault) {
  // Refined by the local two-region fit: unbiased to within δ_σ + 2Δz.
  const double tolerance = kDeltaSigma + 2 * kDz;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const ContactPoint cp = Estimate(seed, {});
    EXPECT_NEAR(cp.tip_position_m, kZc, tolerance) << "seed " << seed;
    EXPECT_GT(cp.quality, 0.99) << "seed " << seed;
    EXPECT_GT(cp.contrast, 100.0);
    EXPECT_EQ(cp.method, ContactMethod::kBaselineDeviation);
  }
}

TEST(ContactPoint, PiecewiseFit) {
  const double tolerance = kDeltaSigma + 2 * kDz;
  ContactPointOptions options;
  options.method = ContactMethod::kPiecewiseFit;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const ContactPoint cp = Estimate(seed, options);
    EXPECT_NEAR(cp.tip_position_m, kZc, tolerance) << "seed " << seed;
    EXPECT_GT(cp.quality, 0.99);
  }
}

TEST(ContactPoint, ThresholdIsLateByThePredictedDepth) {
  // F_thr = 100 pN: late by δ_t = (F_thr/A)^(2/3) = 136 nm; jitter σ/(1.5·A·√δ_t) = 9 nm;
  // tolerance 3 jitter + Δz.
  ContactPointOptions options;
  options.method = ContactMethod::kThreshold;
  options.threshold_N = 100e-12;
  const double delta_t = std::pow(*options.threshold_N / kA, 2.0 / 3.0);
  const double jitter = kSigma / (1.5 * kA * std::sqrt(delta_t));
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const ContactPoint cp = Estimate(seed, options);
    EXPECT_NEAR(cp.tip_position_m, kZc - delta_t, 3 * jitter + kDz) << "seed " << seed;
  }
}

TEST(ContactPoint, GradientIsLateByThePredictedDepth) {
  // w = n/200 = 10: σ_g = σ/(Δz·√(w(w+1)(2w+1)/3)) for the least-squares slope; with k = 5 the mean crossing is
  // late by δ_g = (5σ_g/(1.5·A))² (≈ 90 nm). Its jitter is σ_g / (dg/dδ) at δ_g with dg/dδ = 0.75·A/√δ_g
  // (≈ 36 nm). The estimator takes the *last* crossing, and the smoothed gradient crosses its threshold
  // several times within a few jitters (its noise is correlated over 2w+1 samples, ~10 independent
  // excursions there, whose maximum is ≈ 3 jitters): allowance 4 jitters later, plus the window lead (up to
  // w·Δz earlier) and 3Δz of sampling.
  ContactPointOptions options;
  options.method = ContactMethod::kGradient;
  const double w = 10;
  const double sigma_g = kSigma / (kDz * std::sqrt(w * (w + 1) * (2 * w + 1) / 3));
  const double delta_g = std::pow(5 * sigma_g / (1.5 * kA), 2.0);
  const double jitter = sigma_g / (0.75 * kA / std::sqrt(delta_g));
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const ContactPoint cp = Estimate(seed, options);
    const double lateness = (kZc - delta_g) - cp.tip_position_m;  // > 0: later than the mean crossing
    EXPECT_LT(lateness, 4 * jitter + 3 * kDz) << "seed " << seed;
    EXPECT_GT(lateness, -(w * kDz + 3 * kDz)) << "seed " << seed;
  }
}

TEST(ContactPoint, NoiselessCurveGivesTheContactWithinSampling) {
  const AfmSegment clean = HertzApproach(1, 0.0);
  ContactPointOptions options;
  options.method = ContactMethod::kPiecewiseFit;
  const ContactPoint cp = CalcContactPoint(clean, 0.0, options);
  EXPECT_NEAR(cp.tip_position_m, kZc, kDz);  // exact model: the residual vanishes at z_c up to sampling
  EXPECT_GT(cp.quality, 1 - 1e-9);
}

TEST(ContactPoint, RefusesNoContact) {
  AfmSegment flat = HertzApproach(3);
  common::RandomGenerator rng(99);
  for (double& f : flat.force_N) f = kSigma * rng.Normal();
  for (const ContactMethod method : {ContactMethod::kBaselineDeviation, ContactMethod::kPiecewiseFit,
                                     ContactMethod::kGradient, ContactMethod::kThreshold}) {
    ContactPointOptions options;
    options.method = method;
    options.threshold_N = 100e-12;
    try {
      CalcContactPoint(flat, kSigma, options, "flat.csv");
      ADD_FAILURE() << ContactMethodName(method);
    } catch (const AfmDataError& error) {
      EXPECT_EQ(std::string(error.what()).rfind("flat.csv: no contact: the force never rises above the baseline", 0),
                0u)
          << error.what();
    }
  }
}

TEST(ContactPoint, RefusesBadOptions) {
  ContactPointOptions options;
  options.method = ContactMethod::kThreshold;  // without threshold_N
  EXPECT_THROW(CalcContactPoint(HertzApproach(1), kSigma, options), common::ValidationError);
  options = {};
  options.exponent = 5;
  EXPECT_THROW(CalcContactPoint(HertzApproach(1), kSigma, options), common::ValidationError);
  EXPECT_EQ(ParseContactMethod("gradient"), ContactMethod::kGradient);
  EXPECT_THAT([] { ParseContactMethod("magic"); },
              ::testing::ThrowsMessage<common::ValidationError>(::testing::StrEq(
                  "contact_point.method (\"magic\") must be one of baseline-deviation, threshold, piecewise-fit, "
                  "gradient")));
}

TEST(ContactPoint, RealJpkFileHasNoContact) {
  // The modified JPK file of tests/data/afm ends out of range before the surface (z-end-out-of-range).
  const std::string path = std::string(NANOTELEOP_AFM_DATA_DIR) + "/fmt-jpk-fd_single-modified_2023.jpk-force";
  ReaderOptions options;
  options.spring_constant_N_per_m = 12.0;
  const PreprocessedCurve curve = Preprocess(ReadAfmCurve(path, options));
  EXPECT_THROW(CalcContactPoint(curve), AfmDataError);
}

TEST(ContactPoint, RealIbwCurve) {
  const std::string path = std::string(NANOTELEOP_AFM_DATA_DIR) + "/fmt-igor-fd_U3_3_p10004.ibw";
  const PreprocessedCurve curve = Preprocess(ReadAfmCurve(path));
  const ContactPoint cp = CalcContactPoint(curve);
  // The deflection leaves the baseline between samples 4100 and 4150 (visible in the raw Defl column).
  EXPECT_GT(cp.index, 4050u);
  EXPECT_LT(cp.index, 4200u);
  EXPECT_GT(cp.quality, 0.95);
  ContactPointOptions fit;
  fit.method = ContactMethod::kPiecewiseFit;
  const ContactPoint cp_fit = CalcContactPoint(curve, fit);
  EXPECT_NEAR(cp_fit.tip_position_m, cp.tip_position_m, 50e-9);
}

}  // namespace
}  // namespace nanoteleop::identification
