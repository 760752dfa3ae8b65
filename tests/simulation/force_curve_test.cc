#include "simulation/force_curve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "common/validation.h"
#include "sim_test_params.h"
#include "simulation/dynamic_slave.h"
#include "simulation/quasi_static_slave.h"

namespace nanoteleop::simulation {
namespace {

constexpr double kA = 6.5e-20, kR = 20e-9, kA0 = 0.165e-9;

void Print(const char* name, const ForceCurveResult& r) {
  const ForceCurveSummary& s = r.summary;
  std::printf("%s: jump-in Z %.4f nm gap %.4f nm F %.2f pN | pull-off %.4f nN at Z %.4f nm | max indentation "
              "%.4f nm | %ld ticks, %.4f s simulated, %.3f s wall, RTF %.2f, %zu events\n",
              name, s.jump_in_piezo_position_m.value_or(NAN) * 1e9, s.jump_in_gap_m.value_or(NAN) * 1e9,
              s.jump_in_force_N.value_or(NAN) * 1e12, s.pull_off_force_N * 1e9, s.pull_off_piezo_position_m * 1e9,
              s.max_indentation_m * 1e9, s.num_ticks, s.simulated_time_s, s.wall_time_s, s.real_time_factor,
              r.events.size());
}

ForceCurveParams SlowCurve() {
  ForceCurveParams p;
  p.start = 4e-9;
  p.end = -1e-9;
  p.retract_end = 81e-9;
  p.speed = 1e-6;
  p.tick = 1e-5;
  p.output_interval = 1e-4;
  return p;
}

// Quasi-static and dynamic slaves agree on a slow approach–retract (V2/V3 parameters, k = 0.1 N/m, f0 = 13 kHz,
// Q = 50, second-order piezo for the dynamic model). 2 % is the brief's criterion; the physical differences are the
// piezo lag (measured positions are compared) and the cantilever's dynamic delay at the fold (∝ v^{2/3}).
// The pull-off force must be the full 2πRW: contact ringing that survives (loose tolerances) shakes the tip loose
// early and shows as a weak pull-off.
TEST(ForceCurveTest, QuasiStaticAndDynamicAgreeOnSlowCurve) {
  const SlaveParams params = testing::Slave(0.1, false);
  DynamicSlaveOptions options;
  options.position_tolerance = 1e-13;  // 2 % comparison: 1e-13 m (1e-3 of the 0.1 nm indentations) is plenty
  const ForceCurveParams curve = SlowCurve();
  // The quasi-static curve with 1e-13 m piezo steps: its jump-in gap is then within √(2·d_jtc·ΔZ/3) = 0.01 nm of
  // the fold (see quasi_static_slave_test V2), far inside the 2 % comparison.
  ForceCurveParams fine = curve;
  fine.tick = 1e-7;
  QuasiStaticSlaveModel qs(params);
  const ForceCurveResult a = RunForceCurve(qs, fine);
  ASSERT_EQ(a.status, SlaveStatus::kOk) << a.message;
  Print("quasi-static", a);
  DynamicSlave dyn(params, options);
  const ForceCurveResult b = RunForceCurve(dyn, curve);
  ASSERT_EQ(b.status, SlaveStatus::kOk) << b.message;
  Print("dynamic", b);
  const IntegratorSummary& s = dyn.integrator_summary();
  std::printf("dynamic: %ld steps, %ld rhs, %ld jac, %ld error-test failures, %ld restarts\n", s.num_steps,
              s.num_rhs_evals, s.num_jac_evals, s.num_error_test_failures, s.num_reinitializations);

  const double d_jtc = std::cbrt(kA * kR / (3 * 0.1));
  const double f_po = kA * kR / (6 * kA0 * kA0);
  ASSERT_TRUE(a.summary.jump_in_piezo_position_m && b.summary.jump_in_piezo_position_m);
  EXPECT_NEAR(*a.summary.jump_in_piezo_position_m, 1.5 * d_jtc, 1e-13 + 1e-15);  // one QS step
  EXPECT_NEAR(*a.summary.jump_in_gap_m, d_jtc, std::sqrt(2 * d_jtc * 1e-13 / 3) * 1.01);
  EXPECT_NEAR(*b.summary.jump_in_piezo_position_m, *a.summary.jump_in_piezo_position_m,
              0.02 * *a.summary.jump_in_piezo_position_m);
  EXPECT_NEAR(*b.summary.jump_in_gap_m, *a.summary.jump_in_gap_m, 0.02 * *a.summary.jump_in_gap_m);
  EXPECT_NEAR(a.summary.pull_off_force_N, f_po, 0.1 * 1e-13 + 1e-9 * f_po);  // k·ΔZ (V3)
  EXPECT_NEAR(b.summary.pull_off_force_N, a.summary.pull_off_force_N, 0.02 * a.summary.pull_off_force_N);
  EXPECT_NEAR(b.summary.pull_off_piezo_position_m, a.summary.pull_off_piezo_position_m,
              0.02 * a.summary.pull_off_piezo_position_m);
  EXPECT_FALSE(a.samples.empty());
  EXPECT_EQ(a.samples.back().segment, ForceCurveSegment::kRetract);
}

// Issue 11.3: the dynamic summary is a property of the curve, not of the tick (= output interval in the CLI).
// Reference: the same curve with a 5 µs tick and tolerances 100× tighter (rtol 1e-9, 1e-15 m), a separate
// high-accuracy solution. The brief's criterion is 1e-4 relative; with the default tolerances (rtol 1e-7,
// 1e-13 m) the largest deviation is ~3e-5 (the release point: an error e in the gap near d = a0 moves it by
// (4/3)E*√R·e^{3/2}/k_c in Z). Off-default pair with the contact damped (η = 5e4 Pa·s, not the scenario
// default: undamped, the tip's ~150 bounces need position_tolerance ≤ 1e-15 m for 1e-4), second-order piezo, a
// 4 nm approach and 40 nm retraction at 2 µm/s; the 0.3 ms tick clips the last move of each segment.
TEST(ForceCurveTest, DynamicSummaryDoesNotDependOnTheTick) {
  const SlaveParams params = testing::OffDefaultSlave(5e4);
  ForceCurveParams curve;
  curve.start = 3e-9;
  curve.end = -1e-9;
  curve.retract_end = 39e-9;
  curve.speed = 2e-6;
  DynamicSlaveOptions fine_options;
  fine_options.relative_tolerance = 1e-9;
  fine_options.position_tolerance = 1e-15;
  DynamicSlave reference_slave(params, fine_options);
  curve.tick = curve.output_interval = 5e-6;
  const ForceCurveResult reference = RunForceCurve(reference_slave, curve);
  ASSERT_EQ(reference.status, SlaveStatus::kOk) << reference.message;
  Print("reference 5 us", reference);
  const ForceCurveSummary& ref = reference.summary;
  ASSERT_TRUE(ref.jump_in_piezo_position_m.has_value());

  // Closed forms: the fold root is where ∂F/∂d = AR/(3d³) = k_c exactly, F there = −AR/(6d²) (the root is located
  // on CVODE's interpolant: relative 1e-6 covers rtol 1e-9 times the fold's condition); pull-off of DMT-M is
  // AR/(6a0²) = 2πRW (V3), lowered by the lever's ringing at release by less than 2 % (ForceCurveTest above).
  const double A = 9e-20, R = 12e-9, a0 = 0.2e-9, kc = 0.15;
  const double fold_gap = std::cbrt(A * R / (3 * kc));
  EXPECT_NEAR(*ref.jump_in_gap_m, fold_gap, 1e-6 * fold_gap);
  EXPECT_NEAR(*ref.jump_in_force_N, -A * R / (6 * fold_gap * fold_gap), 1e-6 * A * R / (6 * fold_gap * fold_gap));
  EXPECT_NEAR(ref.pull_off_force_N, A * R / (6 * a0 * a0), 0.02 * A * R / (6 * a0 * a0));

  auto near = [](double value, double expected) { return std::abs(value - expected) <= 1e-4 * std::abs(expected); };
  for (const double tick : {1e-3, 3e-4, 1e-4, 1e-5, 2.5e-6}) {
    DynamicSlave slave(params);
    curve.tick = curve.output_interval = tick;
    const ForceCurveResult r = RunForceCurve(slave, curve);
    ASSERT_EQ(r.status, SlaveStatus::kOk) << r.message;
    char name[64];
    std::snprintf(name, sizeof name, "tick %g s", tick);
    Print(name, r);
    const ForceCurveSummary& s = r.summary;
    ASSERT_TRUE(s.jump_in_piezo_position_m.has_value()) << name;
    EXPECT_PRED2(near, *s.jump_in_piezo_position_m, *ref.jump_in_piezo_position_m) << name;
    EXPECT_PRED2(near, *s.jump_in_gap_m, *ref.jump_in_gap_m) << name;
    EXPECT_PRED2(near, *s.jump_in_force_N, *ref.jump_in_force_N) << name;
    EXPECT_PRED2(near, s.pull_off_force_N, ref.pull_off_force_N) << name;
    EXPECT_PRED2(near, s.pull_off_piezo_position_m, ref.pull_off_piezo_position_m) << name;
    EXPECT_PRED2(near, s.max_indentation_m, ref.max_indentation_m) << name;
    EXPECT_PRED2(near, s.simulated_time_s, ref.simulated_time_s) << name;
  }
}

// The impact peak of the indentation after jump-in (undamped contact), against a brute-force dense scan: the
// same approach ramp driven tick by tick, 1 ns ticks for 60 µs from the fold on (the fall and the first impacts),
// max(a0 − d) over the tick-end states only. Sampling a peak d(t) ≈ d_min + ½·d̈·(t − t*)² with ticks Δt misses
// at most ½·|d̈|·(Δt/2)²; |d̈| ≤ ω_c²·δ with the contact frequency ω_c = √(k_contact/m*) ≈ 4e6 rad/s, so 1 ns
// ticks are exact to 2e-6 relative. Both runs use position_tolerance 1e-15 m (the impact indentation is
// 0.15 nm; the default 1e-13 m allows ~3e-4 of it); 1e-5 covers the sampling and that integration error.
TEST(ForceCurveTest, DynamicMaxIndentationIsTheImpactPeakBetweenTicks) {
  const SlaveParams params = testing::OffDefaultSlave();
  ForceCurveParams curve;
  curve.start = 3e-9;
  curve.end = 1.6e-9;  // just past the fold (Z ≈ 1.5·(AR/(3k_c))^{1/3} = 1.82 nm): the press adds nothing
  curve.retract_end = 2e-9;  // a short retraction in contact: the impact stays the largest indentation
  curve.speed = 2e-6;
  curve.tick = curve.output_interval = 1e-4;
  DynamicSlaveOptions options;
  options.position_tolerance = 1e-15;
  DynamicSlave summary_slave(params, options);
  const ForceCurveResult r = RunForceCurve(summary_slave, curve);
  ASSERT_EQ(r.status, SlaveStatus::kOk) << r.message;
  Print("tick 1e-4 s", r);

  DynamicSlave scan_slave(params, options);
  SlaveOutput out;
  ASSERT_EQ(scan_slave.Reset(curve.start, false, &out), SlaveStatus::kOk);
  const double a0 = 0.2e-9;
  double t = 0.0, max_indentation = 0.0;
  bool fold = false;
  double fold_time = 0.0;
  const double t_turn = (curve.start - curve.end) / curve.speed;
  while (t < t_turn - 1e-15) {
    const double dt = fold ? 1e-9 : 1e-6;
    const double t_next = std::min(t + dt, t_turn);
    ASSERT_EQ(scan_slave.Advance(curve.start - curve.speed * t_next, t_next - t, &out), SlaveStatus::kOk);
    t = t_next;
    for (int i = 0; i < out.num_events; ++i) {
      if (out.events[static_cast<std::size_t>(i)].type == SlaveEventType::kFoldReached && !fold) {
        fold = true;
        fold_time = t;
      }
    }
    if (fold) max_indentation = std::max(max_indentation, a0 - out.state.gap);
    if (fold && t > fold_time + 60e-6) break;
  }
  ASSERT_TRUE(fold);
  std::printf("dense scan: max indentation %.6f nm (summary %.6f nm)\n", max_indentation * 1e9,
              r.summary.max_indentation_m * 1e9);
  EXPECT_NEAR(r.summary.max_indentation_m, max_indentation, 1e-5 * max_indentation);
}

TEST(ForceCurveTest, SolverFailureIsReported) {
  const SlaveParams params = testing::Slave(0.1, false);
  DynamicSlaveOptions options;
  options.max_num_steps = 10;
  DynamicSlave dyn(params, options);
  ForceCurveParams curve = SlowCurve();
  curve.tick = 1e-3;
  curve.output_interval = 1e-3;
  const ForceCurveResult r = RunForceCurve(dyn, curve);
  EXPECT_EQ(r.status, SlaveStatus::kSolverFailure);
  std::printf("%s\n", r.message.c_str());
  EXPECT_NE(r.message.find("CVODE failed at t = "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("CV_TOO_MUCH_WORK"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("state [piezo_position = "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("tip_velocity = "), std::string::npos) << r.message;
}

TEST(ForceCurveTest, ParamsAreValidated) {
  ForceCurveParams p = SlowCurve();
  p.speed = 0.0;
  QuasiStaticSlaveModel qs(testing::Slave(0.1, false));
  EXPECT_THROW(RunForceCurve(qs, p), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::simulation
