#include "actuators/thermal_noise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "actuators/cantilever_beam.h"
#include "common/physical_constants.h"
#include "common/random.h"
#include "common/validation.h"

namespace nanoteleop::actuators {
namespace {

using common::kBoltzmann;
using common::kPi;
using common::RandomGenerator;
using common::StreamId;

ThermalNoiseParams Params(double k, double f0, double q, double temperature = 298.0) {
  return ThermalNoiseParams{k, f0, q, temperature};
}

// Closed-form Φ = e^{Ah} and impulse response g(h) of m·ẍ + (mω0/Q)·ẋ + kx = 0 for any Q.
struct ClosedForm {
  Eigen::Matrix2d phi;
  double g;
};
ClosedForm ClosedFormTransition(const ThermalNoiseParams& p, double h) {
  const double w0 = 2 * kPi * p.resonance_frequency;
  const double a = 0.5 * w0 / p.quality_factor;
  const double d = a * a - w0 * w0;
  // ec = e^{-ah}·C, es = e^{-ah}·S with C, S = cos, sin/ω_d (under-), 1, h (critically), cosh, sinh/κ (over-damped,
  // written with exponentials so that large h does not overflow).
  double ec = std::exp(-a * h);
  double es = h * ec;
  if (d < 0) {
    const double wd = std::sqrt(-d);
    es = ec * std::sin(wd * h) / wd;
    ec *= std::cos(wd * h);
  } else if (d > 0) {
    const double kappa = std::sqrt(d);
    const double slow = std::exp((kappa - a) * h);
    const double fast = std::exp(-(kappa + a) * h);
    ec = 0.5 * (slow + fast);
    es = 0.5 * (slow - fast) / kappa;
  }
  ClosedForm out;
  out.phi << ec + a * es, es, -w0 * w0 * es, ec - a * es;
  out.g = es;
  return out;
}

// ---------------------------------------------------------------------------------------------------------------
// PSD helpers and the docs/models.md §7 numbers.

// §7 "Force noise density": k = 0.1 N/m, f0 = 13 kHz, Q = 50 → 20 fN/√Hz (0.6 pN in 1 kHz); Q = 2 → 100 fN/√Hz.
// Printed to 1–2 significant digits; T = 298 K (§0). Tolerances: half a unit of the last printed digit.
TEST(ThermalNoiseTest, Section7ForceNoiseDensity) {
  const ThermalNoiseParams air = Params(0.1, 13e3, 50);
  EXPECT_NEAR(CalcThermalForceNoiseDensity(air), 20e-15, 0.5e-15);
  EXPECT_NEAR(CalcThermalForceNoiseDensity(air) * std::sqrt(1e3), 0.6e-12, 0.05e-12);
  EXPECT_NEAR(CalcThermalForceNoiseDensity(Params(0.1, 13e3, 2)), 100e-15, 5e-15);
  // Same number as cantilever_beam.h's helper (one implementation), and √S_F (closed form, a few ulps).
  EXPECT_DOUBLE_EQ(CalcThermalForceNoiseDensity(air), CalcThermalForceNoiseDensity(0.1, 13e3, 50, 298.0));
  EXPECT_NEAR(CalcThermalForcePsd(air), std::pow(CalcThermalForceNoiseDensity(air), 2), 1e-14 * CalcThermalForcePsd(air));
  // S_F = 4k_BT·m·ω0/Q = 4k_BT·c.
  EXPECT_NEAR(CalcThermalForcePsd(air), 4 * kBoltzmann * 298.0 * CalcDampingCoefficient(air),
              1e-14 * CalcThermalForcePsd(air));
}

// V11 (0.203 nm for k = 0.1 N/m, 298 K) and the §7 thermal-noise table, via cantilever_beam.h (printed digits).
TEST(ThermalNoiseTest, V11AndSection7Table) {
  EXPECT_NEAR(CalcThermalRmsDeflection(0.1, 298.0), 0.203e-9, 0.0005e-9);
  EXPECT_NEAR(std::sqrt(CalcThermalDisplacementVariance(Params(0.1, 13e3, 50))), 0.203e-9, 0.0005e-9);
  struct Row {
    double k, rms_deflection, deflection_tol, rms_force, force_tol;
  };
  const Row rows[] = {{0.01, 0.64e-9, 0.005e-9, 6e-12, 0.5e-12},   {0.1, 0.20e-9, 0.005e-9, 20e-12, 0.5e-12},
                      {1, 0.064e-9, 0.0005e-9, 64e-12, 0.5e-12},   {10, 0.020e-9, 0.0005e-9, 203e-12, 0.5e-12},
                      {40, 0.010e-9, 0.0005e-9, 406e-12, 0.5e-12}};
  for (const Row& r : rows) {
    EXPECT_NEAR(CalcThermalRmsDeflection(r.k, 298.0), r.rms_deflection, r.deflection_tol) << r.k;
    EXPECT_NEAR(CalcThermalRmsForce(r.k, 298.0), r.rms_force, r.force_tol) << r.k;
  }
}

// S_x(0) = S_F/k², S_x(f0) = Q²·S_F/k² (closed form), and ∫0^∞ S_x df = k_BT/k (equipartition). The integral is a
// trapezoid sum on u = f/f0 ∈ [0, 400] with du = 2e-4 (1/100 of the peak half-width 1/(2Q)): the error is
// O(du²·S'') ~ 1e-6 relative, and the tail beyond u = 400 is ∫ du/u⁴ = 5e-9 of the total.
TEST(ThermalNoiseTest, DisplacementPsdShapeAndEquipartition) {
  const ThermalNoiseParams p = Params(0.2, 13e3, 50);
  const double s0 = CalcThermalForcePsd(p) / (p.spring_constant * p.spring_constant);
  EXPECT_NEAR(CalcThermalDisplacementPsd(p, 0.0), s0, 1e-14 * s0);
  EXPECT_NEAR(CalcThermalDisplacementPsd(p, p.resonance_frequency), 2500.0 * s0, 1e-12 * 2500.0 * s0);
  const double du = 2e-4;
  double integral = 0.0;
  for (int i = 0; i <= 2000000; ++i) {
    const double w = (i == 0 || i == 2000000) ? 0.5 : 1.0;
    integral += w * CalcThermalDisplacementPsd(p, i * du * p.resonance_frequency);
  }
  integral *= du * p.resonance_frequency;
  EXPECT_NEAR(integral / CalcThermalDisplacementVariance(p), 1.0, 1e-5);
}

// ---------------------------------------------------------------------------------------------------------------
// The exact discretisation.

// Φ from series + doubling equals the closed form (under-, critically and over-damped) to rounding; the bound
// 1e-11 allows ~N·eps growth over up to 30 doublings plus the closed form's own cos/sin error at ω·h ~ 1e3.
TEST(ThermalNoiseTest, TransitionMatchesClosedForm) {
  for (const double q : {50.0, 0.5, 0.2, 2.0, 400.0}) {
    const ThermalNoiseParams p = Params(0.2, 13e3, q);
    const double w0 = 2 * kPi * p.resonance_frequency;
    for (const double h : {1e-9, 1e-7, 3.3e-6, 1.9e-5, 1e-4, 1e-3}) {
      const ThermalOscillatorDiscretization d = DiscretizeThermalOscillator(p, h);
      const ClosedForm ref = ClosedFormTransition(p, h);
      // Scale to dimensionless entries: Φ01·ω0 and Φ10/ω0.
      const double tol = 1e-11;
      EXPECT_NEAR(d.transition(0, 0), ref.phi(0, 0), tol) << q << " " << h;
      EXPECT_NEAR(d.transition(0, 1) * w0, ref.phi(0, 1) * w0, tol) << q << " " << h;
      EXPECT_NEAR(d.transition(1, 0) / w0, ref.phi(1, 0) / w0, tol) << q << " " << h;
      EXPECT_NEAR(d.transition(1, 1), ref.phi(1, 1), tol) << q << " " << h;
    }
  }
}

// Stationarity: P∞ = Φ·P∞·Φᵀ + Σ with P∞ = diag(k_BT/k, k_BT/m), for step sizes from 1e-9 s to 1 s (1e-4 to 1e4
// periods). Checked in units of P∞ (entries scaled by 1/(σ_i σ_j)); the residual is rounding of the O(1) terms
// of Φ·P∞·Φᵀ: bound 1e-12. Σ_xv = q·g(h)²/2 exactly; Σ_xv can be a small entry (g(h) ≈ 0 at whole half periods),
// so it is compared on the same scale σ_x·σ_v: bound 1e-13.
TEST(ThermalNoiseTest, NoiseCovarianceIsExactForAnyStep) {
  for (const double q : {50.0, 0.5, 0.2}) {
    const ThermalNoiseParams p = Params(0.2, 13e3, q);
    const double sx = std::sqrt(CalcThermalDisplacementVariance(p));
    const double sv = std::sqrt(CalcThermalVelocityVariance(p));
    Eigen::Matrix2d p_inf = Eigen::Vector2d(sx * sx, sv * sv).asDiagonal();
    const Eigen::Matrix2d scale = Eigen::Vector2d(1 / sx, 1 / sv).asDiagonal();
    const double m = CalcOscillatorMass(p);
    const double intensity = CalcThermalForcePsd(p) / (2 * m * m);
    for (const double h : {1e-9, 1e-7, 3.3e-6, 1.9e-5, 1e-4, 1e-3, 1e-2, 1.0}) {
      const ThermalOscillatorDiscretization d = DiscretizeThermalOscillator(p, h);
      const Eigen::Matrix2d residual =
          scale * (p_inf - d.transition * p_inf * d.transition.transpose() - d.noise_covariance) * scale;
      EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-12) << q << " " << h;
      const double g = ClosedFormTransition(p, h).g;
      EXPECT_NEAR(d.noise_covariance(0, 1) / (sx * sv), 0.5 * intensity * g * g / (sx * sv), 1e-13) << q << " " << h;
      EXPECT_EQ(d.noise_covariance(0, 1), d.noise_covariance(1, 0));
      // Cholesky factor reproduces Σ (rounding) and is a real, positive-definite factor.
      const Eigen::Matrix2d llt = d.noise_cholesky * d.noise_cholesky.transpose();
      EXPECT_LT((scale * (llt - d.noise_covariance) * scale).cwiseAbs().maxCoeff(), 1e-14) << q << " " << h;
      EXPECT_GT(d.noise_cholesky(0, 0), 0.0);
      EXPECT_GT(d.noise_cholesky(1, 1), 0.0);
      EXPECT_EQ(d.noise_cholesky(0, 1), 0.0);
    }
  }
}

// Small steps, where P∞ − Φ·P∞·Φᵀ would cancel to a few digits: Σ_xx = q(h³/3 − γh⁴/4), Σ_vv = q(h − γh²),
// Σ_xv = q(h²/2 − γh³/2) with γ = ω0/Q; the neglected terms are O((ω0h)², (γh)²) = 7e-9 at h = 1 ns.
TEST(ThermalNoiseTest, SmallStepCovarianceHasNoCancellation) {
  const ThermalNoiseParams p = Params(0.2, 13e3, 50);
  const double h = 1e-9;
  const double gamma = 2 * kPi * p.resonance_frequency / p.quality_factor;
  const double m = CalcOscillatorMass(p);
  const double q = CalcThermalForcePsd(p) / (2 * m * m);
  const ThermalOscillatorDiscretization d = DiscretizeThermalOscillator(p, h);
  const double xx = q * (h * h * h / 3 - gamma * h * h * h * h / 4);
  const double vv = q * (h - gamma * h * h);
  const double xv = q * (h * h / 2 - gamma * h * h * h / 2);
  EXPECT_NEAR(d.noise_covariance(0, 0), xx, 1e-7 * xx);
  EXPECT_NEAR(d.noise_covariance(1, 1), vv, 1e-7 * vv);
  EXPECT_NEAR(d.noise_covariance(0, 1), xv, 1e-7 * xv);
}

// The deterministic part: ring-down x(t) = x0·Φ00(t) after n steps equals the closed form at t = n·h (rounding
// growth over 1000 steps: 1e-12 of x0), and a held force settles to the static deflection F/k (conventions:
// k·δ = F; after 40 correlation times the transient is e^{-40}).
TEST(ThermalNoiseTest, DeterministicStepRingDownAndHeldForce) {
  const ThermalNoiseParams p = Params(0.2, 13e3, 50);
  const double h = 1.0 / (40 * p.resonance_frequency);
  const ThermalOscillatorDiscretization d = DiscretizeThermalOscillator(p, h);
  ThermalOscillatorState s{1e-9, 0.0};
  for (int n = 0; n < 1000; ++n) AdvanceDampedOscillator(d, 0.0, s);
  const ClosedForm ref = ClosedFormTransition(p, 1000 * h);
  EXPECT_NEAR(s.position, 1e-9 * ref.phi(0, 0), 1e-12 * 1e-9);
  EXPECT_NEAR(s.velocity, 1e-9 * ref.phi(1, 0), 1e-12 * 1e-9 * 2 * kPi * p.resonance_frequency);

  const double force = -1e-9;  // attractive 1 nN → δ = −5 nm
  s = ThermalOscillatorState{};
  const int steps = static_cast<int>(40 * CalcThermalCorrelationTime(p) / h);
  for (int n = 0; n < steps; ++n) AdvanceDampedOscillator(d, force, s);
  EXPECT_NEAR(s.position, force / p.spring_constant, 1e-15);
}

// ---------------------------------------------------------------------------------------------------------------
// Long seeded runs (issue acceptance).

// Radix-2 in-place FFT (test helper), length a power of two.
void Fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2 * kPi / static_cast<double>(len);
    const std::complex<double> wlen(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k];
        const std::complex<double> v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= wlen;
      }
    }
  }
}

// Contact lever (k = 0.2 N/m, f0 = 13 kHz, Q = 50, 298 K) sampled at fs = 4·f0 with the exact update, started from
// the equilibrium distribution (no burn-in), T = 2540 segments × 2048 samples = 100 s = 5.2e6 steps.
//  Variance: relative standard error of the mean of x² is √(τc/T) with τc = Q/(π f0) = 1.22 ms (for a narrow-band
//    Gaussian process, Var(x²-mean)/σ⁴ = (2/T)∫ρ² dt = τc/T), i.e. 0.35 %; the acceptance bound 5 % is 14σ; we
//    also check 5σ = 1.75 %.
//  Spectrum: Welch average of K = 2540 Hann-windowed periodograms, bin width Δf = fs/2048 = 25.4 Hz; f0 is bin 512
//    exactly. Peak bin within 2 bins of f0 (the true maximum of S_x is at f0·√(1 − 1/(2Q²)), 0.05 bin below).
//    Height vs S_x(f0): per-bin relative standard error 1/√K = 2.0 %; Hann resolution bias at a Lorentzian peak of
//    half-width Γ = f0/(2Q) = 130 Hz is −(σ_w/Γ)² with σ_w = Δf/√3, i.e. −1.3 %; bound: |ratio − (1 − 0.013)| <=
//    5·2.0 % = 10 %. Aliasing of the f⁻⁴ tail from 3f0 adds 6e-6 (negligible).
TEST(ThermalNoiseTest, LongRunVarianceAndSpectrumPeak) {
  const ThermalNoiseParams p;  // defaults: docs/models.md §12 contact lever at 298.15 K
  const double fs = 4 * p.resonance_frequency;
  const ThermalOscillatorDiscretization d = DiscretizeThermalOscillator(p, 1 / fs);
  constexpr int kSegment = 2048;
  constexpr int kSegments = 2540;
  RandomGenerator rng = RandomGenerator(20240611).Split(StreamId("thermal"));
  ThermalOscillatorState s = DrawEquilibriumThermalState(p, rng);

  std::vector<double> window(kSegment);
  double window_power = 0.0;
  for (int n = 0; n < kSegment; ++n) {
    window[n] = std::pow(std::sin(kPi * n / kSegment), 2);  // periodic Hann
    window_power += window[n] * window[n];
  }
  std::vector<double> psd(kSegment / 2 + 1, 0.0);
  std::vector<std::complex<double>> buffer(kSegment);
  double sum_x2 = 0.0;
  for (int segment = 0; segment < kSegments; ++segment) {
    for (int n = 0; n < kSegment; ++n) {
      AdvanceThermalOscillator(d, 0.0, s, rng);
      sum_x2 += s.position * s.position;
      buffer[n] = window[n] * s.position;
    }
    Fft(buffer);
    for (int k = 0; k <= kSegment / 2; ++k) psd[k] += std::norm(buffer[k]);
  }
  const double one_sided = 2.0 / (fs * window_power * kSegments);
  for (double& v : psd) v *= one_sided;

  const double variance = sum_x2 / (static_cast<double>(kSegment) * kSegments);
  const double expected_variance = CalcThermalDisplacementVariance(p);
  const double relative_error = variance / expected_variance - 1.0;
  const double standard_error = std::sqrt(CalcThermalCorrelationTime(p) / (kSegment * kSegments / fs));
  EXPECT_LT(std::abs(relative_error), 0.05);
  EXPECT_LT(std::abs(relative_error), 5 * standard_error);

  const double bin = fs / kSegment;
  const int f0_bin = static_cast<int>(std::lround(p.resonance_frequency / bin));
  int peak = 1;
  for (int k = 1; k < static_cast<int>(psd.size()); ++k) {
    if (psd[k] > psd[peak]) peak = k;
  }
  EXPECT_LE(std::abs(peak - f0_bin), 2);
  const double height_ratio = psd[f0_bin] / CalcThermalDisplacementPsd(p, p.resonance_frequency);
  const double hann_bias = -std::pow(bin / std::sqrt(3.0) / (p.resonance_frequency / (2 * p.quality_factor)), 2);
  EXPECT_NEAR(height_ratio, 1.0 + hann_bias, 5.0 / std::sqrt(static_cast<double>(kSegments)));
  // Off-peak shape: at f0/2 the PSD is smooth (no resolution bias); 5σ = 10 %.
  const int half_bin = f0_bin / 2;
  EXPECT_NEAR(psd[half_bin] / CalcThermalDisplacementPsd(p, half_bin * bin), 1.0, 0.10);

  RecordProperty("variance_relative_error", std::to_string(relative_error));
  RecordProperty("variance_standard_error", std::to_string(standard_error));
  RecordProperty("peak_frequency_Hz", std::to_string(peak * bin));
  RecordProperty("peak_height_ratio", std::to_string(height_ratio));
  std::printf("variance rel. error %.4f (σ %.4f); peak bin %d (%.1f Hz, f0 bin %d); S(f0) ratio %.4f (bias %.4f);"
              " S(f0/2) ratio %.4f\n",
              relative_error, standard_error, peak, peak * bin, f0_bin, height_ratio, hann_bias,
              psd[half_bin] / CalcThermalDisplacementPsd(p, half_bin * bin));
}

// The step size does not change ⟨x²⟩: a coarse step of 3.1 periods (h·f0 = 3.1, far outside any explicit ODE
// solver's stability) still gives k_BT/k, and ⟨ẋ²⟩ = k_BT/m. Samples are correlated, |ρ_k| <= e^{-k·h/τc}, so the
// mean of x² over n samples has relative standard error <= √(2(1 + 2Σ_k e^{-2kh/τc})/n)
// = √(2(1 + 2/(e^{2h/τc} − 1))/n) = 0.51 % for n = 4e5; bound 5σ.
TEST(ThermalNoiseTest, CoarseStepKeepsEquipartition) {
  const ThermalNoiseParams p;
  const double h = 3.1 / p.resonance_frequency;
  const ThermalOscillatorDiscretization d = DiscretizeThermalOscillator(p, h);
  RandomGenerator rng(77);
  ThermalOscillatorState s = DrawEquilibriumThermalState(p, rng);
  constexpr int n = 400000;
  double sum_x2 = 0.0;
  double sum_v2 = 0.0;
  for (int i = 0; i < n; ++i) {
    AdvanceThermalOscillator(d, 0.0, s, rng);
    sum_x2 += s.position * s.position;
    sum_v2 += s.velocity * s.velocity;
  }
  const double sigma =
      std::sqrt(2.0 * (1.0 + 2.0 / std::expm1(2.0 * h / CalcThermalCorrelationTime(p))) / n);
  EXPECT_NEAR(sum_x2 / n / CalcThermalDisplacementVariance(p), 1.0, 5 * sigma);
  EXPECT_NEAR(sum_v2 / n / CalcThermalVelocityVariance(p), 1.0, 5 * sigma);
}

// Band-limited force sequence: σ_F² = S_F/(2h). Driving the deterministic exact update with it (force held per
// step) reproduces ⟨x²⟩ = k_BT/k up to the zero-order-hold roll-off sinc²(π f0 h) = 1 − 0.13 % at h = 1/(50 f0).
// Q = 5 keeps the run short: τc = 0.122 ms, T = 0.4 s gives a standard error √(τc/T) = 1.75 %; bound 5σ = 8.7 %.
// The force samples themselves: variance within 5σ of its estimator (√(2/n), n = 1e6).
TEST(ThermalNoiseTest, HeldForceSequenceDrivesTheRightVariance) {
  const ThermalNoiseParams p = Params(0.2, 13e3, 5, 298.15);
  const double h = 1 / (50 * p.resonance_frequency);
  const ThermalForceSequence force = MakeThermalForceSequence(p, h);
  EXPECT_NEAR(force.stddev * force.stddev, CalcThermalForcePsd(p) / (2 * h), 1e-14 * force.stddev * force.stddev);
  EXPECT_EQ(force.sample_period, h);
  const ThermalOscillatorDiscretization d = DiscretizeThermalOscillator(p, h);
  RandomGenerator rng = RandomGenerator(5).Split(StreamId("thermal.force"));
  ThermalOscillatorState s = DrawEquilibriumThermalState(p, rng);
  const int n = static_cast<int>(0.4 / h);
  double sum_x2 = 0.0;
  double sum_f2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double f = DrawThermalForce(force, rng);
    sum_f2 += f * f;
    AdvanceDampedOscillator(d, f, s);
    sum_x2 += s.position * s.position;
  }
  EXPECT_NEAR(sum_f2 / n / (force.stddev * force.stddev), 1.0, 5 * std::sqrt(2.0 / n));
  const double standard_error = std::sqrt(CalcThermalCorrelationTime(p) / (n * h));
  EXPECT_NEAR(sum_x2 / n / CalcThermalDisplacementVariance(p), 1.0 - 0.0013, 5 * standard_error);
}

// Same seed → bit-identical trajectory; another seed → a different one.
TEST(ThermalNoiseTest, BitIdenticalRerunsForTheSameSeed) {
  const ThermalNoiseParams p;
  const ThermalOscillatorDiscretization d = DiscretizeThermalOscillator(p, 1e-6);
  auto run = [&](std::uint64_t seed) {
    RandomGenerator rng = RandomGenerator(seed).Split(StreamId("thermal"));
    ThermalOscillatorState s = DrawEquilibriumThermalState(p, rng);
    std::vector<double> xs;
    for (int i = 0; i < 20000; ++i) {
      AdvanceThermalOscillator(d, 1e-10, s, rng);
      xs.push_back(s.position);
      xs.push_back(s.velocity);
    }
    return xs;
  };
  const std::vector<double> a = run(1);
  const std::vector<double> b = run(1);
  const std::vector<double> c = run(2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  EXPECT_NE(a.back(), c.back());
}

TEST(ThermalNoiseTest, ValidationMessages) {
  ThermalNoiseParams p;
  EXPECT_NO_THROW(p.ValidateOrThrow());
  p.spring_constant = -0.2;
  try {
    p.ValidateOrThrow();
    FAIL();
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "thermal_noise.spring_constant (-0.2 N/m) must be > 0");
  }
  p = ThermalNoiseParams{};
  p.quality_factor = 0.0;
  EXPECT_THROW(p.ValidateOrThrow(), common::ValidationError);
  p = ThermalNoiseParams{};
  try {
    DiscretizeThermalOscillator(p, 0.0);
    FAIL();
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "thermal_noise.time_step (0 s) must be > 0");
  }
  EXPECT_THROW(MakeThermalForceSequence(p, -1e-6), common::ValidationError);
  EXPECT_THROW(DiscretizeThermalOscillator(p, std::nan("")), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::actuators
