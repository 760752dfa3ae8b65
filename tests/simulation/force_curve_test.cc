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
              s.jump_in_force_N.value_or(NAN) * 1e12, s.pull_off_force_N.value_or(NAN) * 1e9,
              s.pull_off_piezo_position_m.value_or(NAN) * 1e9,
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
  QuasiStaticSlaveModel qs(params);
  const ForceCurveResult a = RunForceCurve(qs, curve);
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
  // The quasi-static summary is the fold itself on the 10 pm grid (closed forms of V2/V3; tolerances: the fold gap
  // to the solver's 1e-17 m, the kink to rounding; see quasi_static_slave_test).
  EXPECT_NEAR(*a.summary.jump_in_piezo_position_m, 1.5 * d_jtc, 1e-12 * d_jtc);
  EXPECT_NEAR(*a.summary.jump_in_gap_m, d_jtc, 1e-16);
  ASSERT_EQ(a.summary.pull_off_status, PullOffStatus::kReleased);
  EXPECT_EQ(a.summary.pull_off_branch_end, PullOffBranchEnd::kKink);
  EXPECT_NEAR(*a.summary.pull_off_force_N, f_po, 1e-12 * f_po);
  EXPECT_NEAR(*b.summary.jump_in_piezo_position_m, *a.summary.jump_in_piezo_position_m,
              0.02 * *a.summary.jump_in_piezo_position_m);
  EXPECT_NEAR(*b.summary.jump_in_gap_m, *a.summary.jump_in_gap_m, 0.02 * *a.summary.jump_in_gap_m);
  ASSERT_EQ(b.summary.pull_off_status, PullOffStatus::kReleased);
  EXPECT_FALSE(b.summary.pull_off_branch_end);  // the dynamic tip is not on a static branch
  EXPECT_NEAR(*b.summary.pull_off_force_N, *a.summary.pull_off_force_N, 0.02 * *a.summary.pull_off_force_N);
  EXPECT_NEAR(*b.summary.pull_off_piezo_position_m, *a.summary.pull_off_piezo_position_m,
              0.02 * *a.summary.pull_off_piezo_position_m);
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
  EXPECT_NEAR(ref.pull_off_force_N.value_or(0.0), A * R / (6 * a0 * a0), 0.02 * A * R / (6 * a0 * a0));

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
    EXPECT_PRED2(near, s.pull_off_force_N.value_or(NAN), ref.pull_off_force_N.value_or(0.0)) << name;
    EXPECT_PRED2(near, s.pull_off_piezo_position_m.value_or(NAN), ref.pull_off_piezo_position_m.value_or(0.0)) << name;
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

// A DMT-M lever and the closed forms of its jump-in fold and pull-off (docs/models.md §8, V2/V3 laws).
struct Lever {
  double hamaker, radius, modulus, stiffness;
  SlaveParams Params() const {
    SlaveParams p = testing::Slave(stiffness, false);
    p.tip_sample = testing::DmtM(hamaker, radius, modulus);
    return p;
  }
  double FoldGap() const { return std::cbrt(hamaker * radius / (3 * stiffness)); }  // k = AR/(3d³)
  double PullOff() const { return hamaker * radius / (6 * kA0 * kA0); }             // 2πRW = F_vdW(a0)
};

ForceCurveParams Grid(double step, double start, double end, double retract_end) {
  ForceCurveParams p;
  p.start = start;
  p.end = end;
  p.retract_end = retract_end;
  p.tick = 1e-5;
  p.speed = step / p.tick;
  p.output_interval = 10 * p.tick;
  return p;
}

// Issue 11 items 1 and 2: the quasi-static summary is the fold, not a grid sample. On the stiff lever
// (R = 7 nm, A = 3e-20 J, E* = 30 GPa, 10 N/m: the samples used to report a 1.53 nN pull-off against 2πRW =
// 1.286 nN) and a soft large tip, for piezo steps 0.5 nm … 3 pm and grid phases (start shifted by a fraction of a
// step): jump-in Z = 1.5·d_jtc, gap d_jtc = (AR/3k)^{1/3}, force −k·d_jtc/2; pull-off 2πRW at Z = a0 + 2πRW/k,
// where the contact branch ends at the kink a0. Tolerances: the fold gap is located to the solver's
// 1e-17 m + 1e-13·d (F ∝ d⁻² to twice that, relative), Z is stationary there; the kink values are rounding only.
TEST(ForceCurveTest, QuasiStaticSummaryIsTheFoldOnAnyGrid) {
  for (const Lever& lever : {Lever{3e-20, 7e-9, 30e9, 10.0}, Lever{1.2e-19, 35e-9, 80e9, 0.37}}) {
    const double d_jtc = lever.FoldGap();
    const double k = lever.stiffness;
    const double f_po = lever.PullOff();
    const double z_po = kA0 + f_po / k;
    const double gap_tolerance = 1e-17 + 1e-13 * d_jtc;
    for (const double step : {0.5e-9, 0.05e-9, 3.3e-12}) {
      for (const double phase : {0.0, 0.29, 0.77}) {
        QuasiStaticSlaveModel qs(lever.Params());
        const ForceCurveResult r =
            RunForceCurve(qs, Grid(step, 1.5 * d_jtc + (7 + phase) * step, -0.5e-9, z_po + 2 * step));
        ASSERT_EQ(r.status, SlaveStatus::kOk) << r.message;
        const ForceCurveSummary& s = r.summary;
        const std::string where = "k " + std::to_string(k) + " step " + std::to_string(step * 1e12) + " pm phase " +
                                  std::to_string(phase);
        ASSERT_TRUE(s.jump_in_piezo_position_m) << where;
        EXPECT_NEAR(*s.jump_in_piezo_position_m, 1.5 * d_jtc, 1e-12 * d_jtc) << where;
        EXPECT_NEAR(*s.jump_in_gap_m, d_jtc, gap_tolerance) << where;
        EXPECT_NEAR(*s.jump_in_force_N, -k * d_jtc / 2, 2.02 * gap_tolerance / d_jtc * k * d_jtc / 2) << where;
        ASSERT_EQ(s.pull_off_status, PullOffStatus::kReleased) << where;
        EXPECT_EQ(s.pull_off_branch_end, PullOffBranchEnd::kKink) << where;
        EXPECT_NEAR(*s.pull_off_force_N, f_po, 1e-12 * f_po) << where;
        EXPECT_LE(*s.pull_off_force_N, f_po * (1 + 1e-12)) << where;
        EXPECT_NEAR(*s.pull_off_piezo_position_m, z_po, 1e-12 * z_po) << where;
      }
    }
  }
}

// Issue 11 item 4: a soft lever retracted too little never releases: no pull-off value, the status says why (the
// CSV is still in contact). Same for the dynamic model (released = out of contact after the last contact).
TEST(ForceCurveTest, NeverReleasedHasNoPullOff) {
  const Lever lever{1.2e-19, 35e-9, 80e9, 0.37};  // pull-off at Z = a0 + 2πRW/k = 69.6 nm
  QuasiStaticSlaveModel qs(lever.Params());
  const ForceCurveResult r = RunForceCurve(qs, Grid(0.05e-9, 4e-9, -1e-9, 40e-9));
  ASSERT_EQ(r.status, SlaveStatus::kOk) << r.message;
  EXPECT_EQ(r.summary.pull_off_status, PullOffStatus::kNeverReleased);
  EXPECT_EQ(PullOffStatusName(r.summary.pull_off_status), "never released within retract_end");
  EXPECT_FALSE(r.summary.pull_off_force_N);
  EXPECT_FALSE(r.summary.pull_off_piezo_position_m);
  EXPECT_FALSE(r.summary.pull_off_branch_end);
  EXPECT_TRUE(r.summary.jump_in_piezo_position_m);
  EXPECT_LT(r.samples.back().gap_m, kA0);  // still in contact at retract_end

  DynamicSlave dyn(testing::Slave(0.1, false));  // V3: releases at 79.75 nm
  ForceCurveParams fast = Grid(0.1e-9, 4e-9, -1e-9, 20e-9);
  const ForceCurveResult d = RunForceCurve(dyn, fast);
  ASSERT_EQ(d.status, SlaveStatus::kOk) << d.message;
  EXPECT_EQ(d.summary.pull_off_status, PullOffStatus::kNeverReleased);
  EXPECT_FALSE(d.summary.pull_off_force_N);
}

// A lever stiffer than AR/(3a0³) (= 311 N/m here) never jumps; the tip walks off contact and the largest adhesion
// is at d = a0 on the branch, F_vdW(a0) = 2πRW (the kContactLost event state; rounding only). A curve that stops
// above the sample has no contact and no pull-off.
TEST(ForceCurveTest, StiffLeverReleasesWithoutJumpAtTheContactGap) {
  const Lever lever{1.2e-19, 35e-9, 80e9, 400.0};
  const double f_po = lever.PullOff();
  QuasiStaticSlaveModel qs(lever.Params());
  const ForceCurveResult r = RunForceCurve(qs, Grid(0.0417e-9, 2e-9, -0.5e-9, 2e-9));
  ASSERT_EQ(r.status, SlaveStatus::kOk) << r.message;
  EXPECT_FALSE(r.summary.jump_in_piezo_position_m);
  ASSERT_EQ(r.summary.pull_off_status, PullOffStatus::kReleased);
  EXPECT_EQ(r.summary.pull_off_branch_end, PullOffBranchEnd::kNoJump);
  EXPECT_NEAR(*r.summary.pull_off_force_N, f_po, 1e-12 * f_po);
  EXPECT_NEAR(*r.summary.pull_off_piezo_position_m, kA0 + f_po / lever.stiffness, 1e-12 * kA0);

  QuasiStaticSlaveModel above(lever.Params());
  const ForceCurveResult none = RunForceCurve(above, Grid(0.05e-9, 2e-9, 0.5e-9, 2e-9));
  ASSERT_EQ(none.status, SlaveStatus::kOk) << none.message;
  EXPECT_EQ(none.summary.pull_off_status, PullOffStatus::kNoContact);
  EXPECT_FALSE(none.summary.pull_off_force_N);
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
