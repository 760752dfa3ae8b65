#include "actuators/piezo_hysteresis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include "common/physical_constants.h"
#include "common/validation.h"

namespace nanoteleop::actuators {
namespace {

using common::kPi;

constexpr int kSamplesPerCycle = 400;  // even: u = 100 V is sampled exactly (cos π = −1)

// 0–100 V raised cosine u_k = 50·(1 − cos(2πk/N)), `cycles` periods, first sample 0 V.
std::vector<double> RaisedCosine(int cycles, double amplitude = 100.0) {
  std::vector<double> u;
  for (int k = 0; k <= cycles * kSamplesPerCycle; ++k) {
    u.push_back(0.5 * amplitude * (1.0 - std::cos(2.0 * kPi * k / kSamplesPerCycle)));
  }
  return u;
}

std::vector<double> RunBoucWen(const BoucWenParams& p, const std::vector<double>& u) {
  BoucWenState state;
  std::vector<double> x;
  for (double v : u) {
    double out = 0.0;
    EXPECT_EQ(UpdateBoucWen(p, v, &state, &out), PiezoStatus::kOk);
    x.push_back(out);
  }
  return x;
}

struct LoopMetrics {
  double stroke = 0.0;
  double width = 0.0;  // max over the sampled levels of x_descending − x_ascending (same units as x)
};

// Loop of cycle `cycle` (0-based) of a signal sampled like RaisedCosine (or any waveform whose sample k and N − k
// of a period have the same input): stroke = max − min, width = max_k [x(N − k) − x(k)], k = 0..N/2.
LoopMetrics MeasureLoop(const std::vector<double>& x, int cycle) {
  const int base = cycle * kSamplesPerCycle;
  LoopMetrics m;
  const auto first = x.begin() + base;
  const auto last = x.begin() + base + kSamplesPerCycle + 1;
  m.stroke = *std::max_element(first, last) - *std::min_element(first, last);
  for (int k = 0; k <= kSamplesPerCycle / 2; ++k) {
    m.width = std::max(m.width, x[static_cast<std::size_t>(base + kSamplesPerCycle - k)] -
                                    x[static_cast<std::size_t>(base + k)]);
  }
  return m;
}

// V14 and the other two rows of the docs/models.md §6 table. The table prints 2–3 significant digits, so each value
// is checked to half a unit of its last printed digit (0.05 µm, 0.05 %). The loop is the third cycle, where the
// periodic state is reached to 1e-4 of the stroke (the first cycle starts from the virgin h = 0).
TEST(PiezoHysteresisTest, V14BoucWenStrokeAndLoopWidth) {
  struct Row {
    double a, b, gamma, stroke_um, width_percent;
  };
  const Row rows[] = {{0.30, 0.02, 0.01, 8.2, 12.5}, {0.25, 0.015, 0.005, 8.1, 9.4}, {0.35, 0.03, 0.01, 8.3, 14.8}};
  const std::vector<double> u = RaisedCosine(3);
  for (const Row& row : rows) {
    BoucWenParams p;
    p.a = row.a;
    p.b = row.b;
    p.gamma = row.gamma;
    p.ValidateOrThrow();
    const LoopMetrics m = MeasureLoop(RunBoucWen(p, u), 2);
    std::cout << "Bouc-Wen A=" << row.a << " B=" << row.b << " G=" << row.gamma << ": stroke " << m.stroke * 1e6
              << " um, loop width " << 100.0 * m.width / m.stroke << " %\n";
    EXPECT_NEAR(m.stroke * 1e6, row.stroke_um, 0.05) << row.a;
    EXPECT_NEAR(100.0 * m.width / m.stroke, row.width_percent, 0.05) << row.a;
  }
}

// dh/du integrated by fine RK4 (10^4 steps per segment) against the closed form, across zero crossings of h and in
// both directions. Smooth part: RK4 truncation (k·step)^4 ≈ 1e-23 relative. The step that straddles h = 0 sees the
// kink of Γ·|h| and is only first order there: local error <= ½·2Γ·(A·d_p)·step² = 3e-14 m for step <= 0.01 V;
// that kink bound is the tolerance (the observed difference is ~5e-17 m).
TEST(PiezoHysteresisTest, ClosedFormMatchesFineIntegration) {
  const BoucWenParams p;
  const auto rk4 = [&](double h, double du) {
    const double s = du > 0 ? 1.0 : -1.0;
    const auto f = [&](double hh) { return p.a * p.piezo_gain - p.b * s * hh - p.gamma * std::abs(hh); };
    const int n = 10000;
    const double step = du / n;
    for (int i = 0; i < n; ++i) {
      const double k1 = f(h), k2 = f(h + 0.5 * step * k1), k3 = f(h + 0.5 * step * k2), k4 = f(h + step * k3);
      h += step / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return h;
  };
  const double scale = p.a * p.piezo_gain / (p.b + p.gamma);
  for (double h0 : {-0.9e-6, -0.2e-6, 0.0, 0.3e-6, 0.95e-6}) {
    for (double du : {-100.0, -7.0, 3.0, 60.0}) {
      const double step = std::abs(du) / 10000;
      const double kink_bound = p.gamma * p.a * p.piezo_gain * step * step;
      EXPECT_NEAR(AdvanceBoucWen(p, h0, du), rk4(h0, du), std::max(kink_bound, 1e-12 * scale)) << h0 << " " << du;
    }
  }
  // Rate independence and exact segmenting: one 100 V move equals 1000 moves of 0.1 V to round-off.
  double h = -0.5e-6;
  for (int i = 0; i < 1000; ++i) h = AdvanceBoucWen(p, h, 0.1);
  EXPECT_NEAR(h, AdvanceBoucWen(p, -0.5e-6, 100.0), 1e-13 * scale);
}

// The time-domain right-hand side ḣ (for ODE integrators) reproduces the sampled update: RK4 in time with
// u(t) = 50(1 − cos ωt) over one period, 2·10^4 steps (O(dt⁴) ≈ 1e-14 relative) vs. UpdateBoucWen on the same
// input, 1e-9 of the 1 µm scale (RK4 sees |u̇| kinks at the turning point: local error O(dt²) once).
TEST(PiezoHysteresisTest, RateFunctionAgreesWithSampledUpdate) {
  const BoucWenParams p;
  const double omega = 2.0 * kPi;
  const auto u = [&](double t) { return 50.0 * (1.0 - std::cos(omega * t)); };
  const auto udot = [&](double t) { return 50.0 * omega * std::sin(omega * t); };
  const int n = 20000;
  const double dt = 1.0 / n;
  double h = 0.0;
  BoucWenState state;
  double max_diff = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    const auto f = [&](double tt, double hh) { return CalcBoucWenRate(p, hh, udot(tt)); };
    const double k1 = f(t, h), k2 = f(t + 0.5 * dt, h + 0.5 * dt * k1), k3 = f(t + 0.5 * dt, h + 0.5 * dt * k2),
                 k4 = f(t + dt, h + dt * k3);
    h += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    ASSERT_EQ(UpdateBoucWen(p, u(t + dt), &state, nullptr), PiezoStatus::kOk);
    max_diff = std::max(max_diff, std::abs(h - state.h));
  }
  EXPECT_LT(max_diff, 1e-9 * 1e-6);
  EXPECT_NEAR(CalcBoucWenOutput(p, state.h, 100.0), p.piezo_gain * 100.0 - state.h, 1e-22);
}

TEST(PiezoHysteresisTest, NonFiniteInputLeavesStateUntouched) {
  const BoucWenParams p;
  BoucWenState state{0.3e-6, 40.0};
  double out = -1.0;
  EXPECT_EQ(UpdateBoucWen(p, std::numeric_limits<double>::quiet_NaN(), &state, &out), PiezoStatus::kNonFiniteInput);
  EXPECT_EQ(state.h, 0.3e-6);
  EXPECT_EQ(state.input, 40.0);
  EXPECT_EQ(out, -1.0);
  PrandtlIshlinskiiParams pi;
  pi.operator_count = 1;
  pi.thresholds[0] = 1.0;
  PrandtlIshlinskiiState pi_state;
  pi_state.play[0] = 0.5;
  EXPECT_EQ(UpdatePrandtlIshlinskii(pi, std::numeric_limits<double>::infinity(), &pi_state, &out),
            PiezoStatus::kNonFiniteInput);
  EXPECT_EQ(pi_state.play[0], 0.5);
}

TEST(PiezoHysteresisTest, Validation) {
  BoucWenParams p;
  EXPECT_NO_THROW(p.ValidateOrThrow());
  p.piezo_gain = -1e-7;
  EXPECT_THROW(p.ValidateOrThrow(), common::ValidationError);
  p = {};
  p.gamma = 0.05;  // B − Γ < 0
  EXPECT_THROW(p.ValidateOrThrow(), common::ValidationError);
  PrandtlIshlinskiiParams pi;
  pi.operator_count = 2;
  pi.thresholds = {0.2, 0.1};
  try {
    pi.ValidateOrThrow();
    FAIL();
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "prandtl_ishlinskii.thresholds[1] (0.1) must be > thresholds[0] (0.2)");
  }
  pi.thresholds = {0.1, 0.2};
  pi.weights = {-0.6, 0.0};
  pi.linear_weight = 0.5;  // loading slope 0.5 − 0.6 < 0: not invertible
  EXPECT_THROW(CalcInversePrandtlIshlinskii(pi), common::ValidationError);
}

// Play operator: backlash of half-width r.
TEST(PiezoHysteresisTest, PlayOperator) {
  double f = 0.0;
  f = UpdatePlayOperator(1.0, 0.5, f);
  EXPECT_EQ(f, 0.0);  // inside the band
  f = UpdatePlayOperator(1.0, 3.0, f);
  EXPECT_EQ(f, 2.0);  // dragged up: u − r
  f = UpdatePlayOperator(1.0, 2.5, f);
  EXPECT_EQ(f, 2.0);
  f = UpdatePlayOperator(1.0, -1.0, f);
  EXPECT_EQ(f, 0.0);  // dragged down: u + r
}

PrandtlIshlinskiiParams ExampleOperator() {
  PrandtlIshlinskiiParams p;
  p.linear_weight = 0.4;
  p.operator_count = 6;
  p.thresholds = {5, 12, 20, 33, 50, 80};
  p.weights = {0.2, 0.05, -0.1, 0.3, 0.02, -0.2};  // some negative, every loading slope still > 0
  return p;
}

// PI followed by its inverse is the identity, from the virgin state and on random (seeded) histories with
// reversals; also the inverse followed by the PI. Round-off: ~30 operations on values ≤ 100 → 1e-12 absolute.
TEST(PiezoHysteresisTest, InverseIsExact) {
  const PrandtlIshlinskiiParams forward = ExampleOperator();
  const PrandtlIshlinskiiParams inverse = CalcInversePrandtlIshlinskii(forward);
  // Thresholds r'_i = φ(r_i) on the loading curve, weights from the slopes.
  for (int i = 0; i < forward.operator_count; ++i) {
    EXPECT_NEAR(inverse.thresholds[static_cast<std::size_t>(i)],
                CalcPrandtlIshlinskiiLoadingCurve(forward, forward.thresholds[static_cast<std::size_t>(i)]), 1e-12);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-15.0, 15.0);
  PrandtlIshlinskiiState fs, is, is2, fs2;
  double u = 0.0;
  double max_error = 0.0, max_error2 = 0.0;
  for (int k = 0; k < 5000; ++k) {
    u = std::clamp(u + step(rng), -100.0, 100.0);
    double y = 0.0, u_back = 0.0, u2 = 0.0, y_back = 0.0;
    UpdatePrandtlIshlinskii(forward, u, &fs, &y);
    UpdatePrandtlIshlinskii(inverse, y, &is, &u_back);
    max_error = std::max(max_error, std::abs(u_back - u));
    // Inverse first: treat u as a desired output.
    UpdatePrandtlIshlinskii(inverse, u, &is2, &u2);
    UpdatePrandtlIshlinskii(forward, u2, &fs2, &y_back);
    max_error2 = std::max(max_error2, std::abs(y_back - u));
  }
  EXPECT_LT(max_error, 1e-12);
  EXPECT_LT(max_error2, 1e-12);
  // Continuing an arbitrary forward history with the inverse started from CalcInversePrandtlIshlinskiiState.
  PrandtlIshlinskiiState cont = CalcInversePrandtlIshlinskiiState(forward, fs);
  double max_error3 = 0.0;
  for (int k = 0; k < 2000; ++k) {
    u = std::clamp(u + step(rng), -100.0, 100.0);
    double y = 0.0, u_back = 0.0;
    UpdatePrandtlIshlinskii(forward, u, &fs, &y);
    UpdatePrandtlIshlinskii(inverse, y, &cont, &u_back);
    max_error3 = std::max(max_error3, std::abs(u_back - u));
  }
  EXPECT_LT(max_error3, 1e-12);
  // The test can fail: a perturbed inverse weight breaks the identity by far more than round-off.
  PrandtlIshlinskiiParams wrong = inverse;
  wrong.weights[2] *= 1.01;
  PrandtlIshlinskiiState a, b;
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    u = std::clamp(u + step(rng), -100.0, 100.0);
    double y = 0.0, u_back = 0.0;
    UpdatePrandtlIshlinskii(forward, u, &a, &y);
    UpdatePrandtlIshlinskii(wrong, y, &b, &u_back);
    worst = std::max(worst, std::abs(u_back - u));
  }
  EXPECT_GT(worst, 1e-4);
}

// Feed-forward compensation (issue acceptance bar: residual hysteresis < 1 % of stroke). PI (16 plays, thresholds
// (i/16)·100 V) fitted to the V14 Bouc–Wen loop (cycles 2–3, cycle 1 warms up); then a triangular desired
// trajectory — not the fitted waveform — between the PI loop's extremes goes through the inverse PI and the
// Bouc–Wen plant. Residual hysteresis = loop width of x against the desired y_d, over the stroke.
TEST(PiezoHysteresisTest, InversePrandtlIshlinskiiCompensatesBoucWen) {
  const BoucWenParams plant;
  const std::vector<double> u_fit = RaisedCosine(3);
  const std::vector<double> x_fit = RunBoucWen(plant, u_fit);
  PrandtlIshlinskiiFitOptions options;
  options.operator_count = 16;
  options.first_fitted_sample = kSamplesPerCycle;
  const PrandtlIshlinskiiFit fit = FitPrandtlIshlinskii(u_fit, x_fit, options);
  const double stroke = MeasureLoop(x_fit, 2).stroke;
  std::cout << "PI fit rms " << fit.rms_residual / stroke * 100 << " %, max " << fit.max_residual / stroke * 100
            << " % of stroke\n";
  EXPECT_LT(fit.max_residual, 0.01 * stroke);

  // Loop extremes of the fitted PI: top φ(100 V), bottom after 100 → 0 V.
  PrandtlIshlinskiiState s;
  double y_top = 0.0, y_bottom = 0.0;
  UpdatePrandtlIshlinskii(fit.params, 100.0, &s, &y_top);
  UpdatePrandtlIshlinskii(fit.params, 0.0, &s, &y_bottom);
  EXPECT_NEAR(y_top, CalcPrandtlIshlinskiiLoadingCurve(fit.params, 100.0), 1e-18);

  // Desired: a quarter-cycle rise 0 → y_top, then triangles y_top → y_bottom → y_top (cycles start at the top).
  std::vector<double> y_d;
  const int quarter = kSamplesPerCycle / 2;
  for (int k = 0; k < quarter; ++k) y_d.push_back(y_top * k / quarter);
  for (int c = 0; c < 3; ++c) {
    for (int k = 0; k <= kSamplesPerCycle; ++k) {
      if (c > 0 && k == 0) continue;
      const double phase = static_cast<double>(k) / kSamplesPerCycle;  // 0 → 1
      const double tri = phase < 0.5 ? 1.0 - 2.0 * phase : 2.0 * phase - 1.0;
      y_d.push_back(y_bottom + (y_top - y_bottom) * tri);
    }
  }
  const PrandtlIshlinskiiParams inverse = CalcInversePrandtlIshlinskii(fit.params);
  PrandtlIshlinskiiState inverse_state;
  BoucWenState plant_state;
  std::vector<double> x;
  for (double y : y_d) {
    double u = 0.0, out = 0.0;
    UpdatePrandtlIshlinskii(inverse, y, &inverse_state, &u);
    UpdateBoucWen(plant, u, &plant_state, &out);
    x.push_back(out);
  }
  // Last cycle, as a loop against y_d: it starts at the top, so sample k (descending) pairs with N − k (ascending).
  const std::size_t base = static_cast<std::size_t>(quarter + 2 * kSamplesPerCycle);
  double residual = 0.0, tracking = 0.0;
  for (int k = 0; k <= kSamplesPerCycle / 2; ++k) {
    const std::size_t down = base + static_cast<std::size_t>(k);
    const std::size_t up = base + static_cast<std::size_t>(kSamplesPerCycle - k);
    ASSERT_NEAR(y_d[down], y_d[up], 1e-15);
    residual = std::max(residual, std::abs(x[down] - x[up]));
  }
  for (std::size_t k = base; k < y_d.size(); ++k) tracking = std::max(tracking, std::abs(x[k] - y_d[k]));
  std::cout << "Inverse-PI compensation: residual hysteresis " << 100.0 * residual / stroke
            << " % of stroke, max tracking error " << 100.0 * tracking / stroke << " % (uncompensated loop "
            << 100.0 * MeasureLoop(x_fit, 2).width / stroke << " %)\n";
  EXPECT_LT(residual, 0.01 * stroke);  // acceptance bar
  EXPECT_LT(tracking, 0.01 * stroke);
}

}  // namespace
}  // namespace nanoteleop::actuators
