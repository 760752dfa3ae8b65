// JKR and Maugis–Dugdale force curves in both slave models: jump-in, the tensile neck beyond the formation gap on
// retraction, and pull-off at the model's own value — the load-controlled −(3/2)πRW (JKR) or the minimum of the
// full Maugis solution at its λ on a soft lever, and the independent fold dF/dδ = −k_c of the JKR parametric curve
// on a stiff one. Parameters: a compliant polymer-like contact (E* = 2.5 GPa, R = 30 nm, W = 0.04 J/m²), not the
// Si/SiO₂ defaults.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "common/physical_constants.h"
#include "contact/contact_model.h"
#include "simulation/force_curve.h"
#include "simulation/quasi_static_slave.h"
#include "simulation/slave_model.h"

namespace nanoteleop::simulation {
namespace {

using common::kPi;

constexpr double kModulus = 2.5e9;  // Pa, E*
constexpr double kRadius = 30e-9;   // m
constexpr double kWork = 0.04;      // J/m²
constexpr double kHamaker = 8e-20;  // J
constexpr double kA0 = 0.18e-9;     // m

SlaveParams Params(contact::ContactModel model, double stiffness, double resonance_frequency) {
  SlaveParams p;
  auto& interaction = p.tip_sample.interaction;
  interaction.van_der_waals.hamaker_constant = kHamaker;
  interaction.SetTipRadius(kRadius);
  interaction.SetContactDistance(kA0);
  interaction.capillary_enabled = false;
  auto& c = p.tip_sample.contact;
  c.model = model;
  c.reduced_modulus = kModulus;
  c.effective_radius = kRadius;
  c.work_of_adhesion = kWork;
  c.equilibrium_separation = 0.2e-9;  // m, λ ≈ 1.1 for maugis_dugdale
  p.cantilever.stiffness = stiffness;
  p.cantilever.resonance_frequency = resonance_frequency;
  p.cantilever.quality_factor = 30.0;
  p.piezo.ideal = true;
  return p;
}

/// A curve from 4 nm (above the van der Waals fold of a 0.2 N/m lever, Z ≈ 2.4 nm) down to −1 nm and back far enough to pull off (adhesive deflection + 2 nm).
ForceCurveResult RunCurve(SlaveModelKind kind, const SlaveParams& params, double expected_pull_off) {
  const std::unique_ptr<SlaveModel> slave = MakeSlaveModel(kind, params);
  ForceCurveParams curve;
  curve.start = 4e-9;
  curve.end = -1e-9;
  curve.retract_end = expected_pull_off / params.cantilever.stiffness + 2e-9;
  curve.speed = 1e-6;
  curve.tick = 1e-5;
  curve.output_interval = 1e-5;
  return RunForceCurve(*slave, curve);
}

struct JkrPoint {
  double force = 0.0;        // N
  double indentation = 0.0;  // m
};

/// The JKR fold on a lever k_c: dF/dδ = −k_c on the parametric curve, i.e. dF/da + k_c·dδ/da = 0 between the
/// displacement-control end a_d (dδ/da = 0) and the load-control pull-off a_c (dF/da = 0). Bisection.
JkrPoint JkrFold(double stiffness) {
  const auto g = [&](double a) {
    const double dforce = 4 * kModulus * a * a / kRadius - 1.5 * std::sqrt(8 * kPi * kWork * kModulus * a);
    const double dindentation = 2 * a / kRadius - 0.5 * std::sqrt(2 * kPi * kWork / (kModulus * a));
    return dforce + stiffness * dindentation;
  };
  const double zero_load = std::cbrt(6 * kPi * kWork * kRadius * kRadius / (4.0 / 3.0 * kModulus));
  double lo = zero_load / std::cbrt(36.0), hi = zero_load / std::cbrt(4.0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? hi : lo) = mid;
  }
  const double a = 0.5 * (lo + hi);
  return {4 * kModulus * a * a * a / (3 * kRadius) - std::sqrt(8 * kPi * kWork * kModulus * a * a * a),
          a * a / kRadius - std::sqrt(2 * kPi * kWork * a / kModulus)};
}

void ExpectJumpInNeckAndPullOff(const ForceCurveResult& r, const SlaveParams& params, double expected_pull_off,
                                double tolerance, const char* what) {
  ASSERT_EQ(r.status, SlaveStatus::kOk) << what << ": " << r.message;
  EXPECT_TRUE(r.summary.jump_in_piezo_position_m.has_value()) << what;
  // The neck: on retraction, tensile contact at gaps beyond the formation gap (> a0), where an approaching tip
  // feels only van der Waals — the tip–sample force is more attractive than −AR/(6d²) there.
  const contact::TipSampleContact model(params.tip_sample);
  int neck_samples = 0;
  for (const ForceCurveSample& s : r.samples) {
    const double van_der_waals = -kHamaker * kRadius / (6 * s.gap_m * s.gap_m);
    if (s.segment == ForceCurveSegment::kRetract && s.gap_m > model.formation_gap() && s.gap_m > kA0 &&
        s.tip_sample_force_N < 1.05 * van_der_waals) {
      ++neck_samples;
    }
  }
  EXPECT_GT(neck_samples, 10) << what;
  ASSERT_EQ(r.summary.pull_off_status, PullOffStatus::kReleased) << what;
  EXPECT_NEAR(*r.summary.pull_off_force_N, expected_pull_off, tolerance * expected_pull_off) << what;
}

// The issue's bar: the model's own pull-off within 0.5 %. On this 0.2 N/m lever the fold lies 5e-5 relative
// above the load-controlled minimum (JkrFold(0.2)); the quasi-static jump event is the branch end itself (the
// dynamic one a tick state, ≤ k_c·10 pm = 2e-12 N late, 4e-4 relative): both inside 0.5 %. The dynamic tip follows the branch quasi-statically at 1 µm/s.
constexpr double kSoftStiffness = 0.2;  // N/m
constexpr double kIssueTolerance = 5e-3;

TEST(AdhesiveForceCurveTest, JkrSoftLeverPullsOffAtLoadControlledForce) {
  // W = 0.04 J/m²: contact forms beyond a0; 0.15 J/m² > A/(8πa0²) = 0.098 J/m²: van der Waals is weaker than JKR's
  // −(4/3)πRW, the contact forms at a0 with an indentation offset.
  for (const double work : {kWork, 0.15}) {
    SlaveParams params = Params(contact::ContactModel::kJkr, kSoftStiffness, 10e3);
    params.tip_sample.contact.work_of_adhesion = work;
    const double expected = 1.5 * kPi * kRadius * work;
    const std::string what = "W " + std::to_string(work);
    ExpectJumpInNeckAndPullOff(RunCurve(SlaveModelKind::kQuasiStatic, params, expected), params, expected,
                               kIssueTolerance, (what + " quasi_static").c_str());
    ExpectJumpInNeckAndPullOff(RunCurve(SlaveModelKind::kDynamic, params, expected), params, expected,
                               kIssueTolerance, (what + " dynamic").c_str());
  }
}

TEST(AdhesiveForceCurveTest, MaugisDugdaleSoftLeverPullsOffAtItsLambda) {
  // λ ≈ 1.1, and λ ≈ 0.46 where Maugis' displacement-stable branch ends at a → 0 (its δ̄ minimum at zero radius).
  for (const double z0 : {0.2e-9, 0.5e-9}) {
    SlaveParams params = Params(contact::ContactModel::kMaugisDugdale, kSoftStiffness, 10e3);
    params.tip_sample.contact.equilibrium_separation = z0;
    const double lambda = contact::CalcMaugisParameter(params.tip_sample.contact);
    ASSERT_GT(lambda, 0.3);
    ASSERT_LT(lambda, 3.0);
    const double expected = -contact::CalcPullOffForce(params.tip_sample.contact);
    // Between DMT's 2πRW and JKR's 1.5πRW, as Maugis' curve is.
    ASSERT_GT(expected, 1.5 * kPi * kRadius * kWork);
    ASSERT_LT(expected, 2.0 * kPi * kRadius * kWork);
    const std::string what = "lambda " + std::to_string(lambda);
    ExpectJumpInNeckAndPullOff(RunCurve(SlaveModelKind::kQuasiStatic, params, expected), params, expected,
                               kIssueTolerance, (what + " quasi_static").c_str());
    ExpectJumpInNeckAndPullOff(RunCurve(SlaveModelKind::kDynamic, params, expected), params, expected,
                               kIssueTolerance, (what + " dynamic").c_str());
  }
}

TEST(AdhesiveForceCurveTest, JkrStiffLeverLeavesAtItsFold) {
  // 10 N/m: the fold is 7 % below the load-controlled value, so this distinguishes the two.
  const double stiffness = 10.0;
  const JkrPoint fold = JkrFold(stiffness);
  ASSERT_LT(-fold.force, 0.95 * 1.5 * kPi * kRadius * kWork);
  const SlaveParams params = Params(contact::ContactModel::kJkr, stiffness, 300e3);

  // The whole curve runs in both models; its largest adhesion is still the load-controlled minimum, passed stably
  // before the fold.
  const double load_controlled = 1.5 * kPi * kRadius * kWork;
  const double formation_gap = std::sqrt(kHamaker / (8 * kPi * kWork));  // van der Waals = −(4/3)πRW there
  const ForceCurveResult r = RunCurve(SlaveModelKind::kQuasiStatic, params, -fold.force);
  ASSERT_EQ(r.status, SlaveStatus::kOk) << r.message;
  ASSERT_EQ(r.summary.pull_off_status, PullOffStatus::kReleased);
  EXPECT_EQ(r.summary.pull_off_branch_end, PullOffBranchEnd::kFold);
  EXPECT_NEAR(*r.summary.pull_off_force_N, load_controlled, kIssueTolerance * load_controlled);
  const ForceCurveResult dynamic = RunCurve(SlaveModelKind::kDynamic, params, -fold.force);
  ASSERT_EQ(dynamic.status, SlaveStatus::kOk) << dynamic.message;
  ASSERT_EQ(dynamic.summary.pull_off_status, PullOffStatus::kReleased);
  EXPECT_NEAR(*dynamic.summary.pull_off_force_N, load_controlled, kIssueTolerance * load_controlled);
  // The dynamic plant switches modes at the formation gap d_f (force continuous: −(4/3)πRW on both sides) and at
  // the end of the neck d_r (the step onto van der Waals). The root sits the switching hysteresis ε = 1e-18 m beyond
  // the surface, plus CVODE's root location (~100 ulp of t ≈ 1e-16 s, < 1e-19 m at these tip speeds): 2e-18 m. The
  // force then differs across the switch by the one-sided gradients (< 100 N/m here) times ε: 2e-16 N.
  const double root_gap_tolerance = 2e-18, root_force_tolerance = 2e-16;
  const contact::TipSampleContact model(params.tip_sample);
  int made = 0, lost = 0;
  for (const SlaveEvent& e : dynamic.events) {
    if (e.type == SlaveEventType::kContactMade) {
      ++made;
      EXPECT_NEAR(e.gap_before, formation_gap, root_gap_tolerance);
      EXPECT_NEAR(e.force_before, e.force_after, root_force_tolerance);
      EXPECT_NEAR(e.force_after, -4.0 / 3.0 * kPi * kRadius * kWork, 1e-6 * kPi * kRadius * kWork);
    } else if (e.type == SlaveEventType::kContactLost) {
      ++lost;
      EXPECT_NEAR(e.gap_before, model.release_gap(), root_gap_tolerance);
    }
  }
  EXPECT_EQ(made, 1);
  EXPECT_EQ(lost, 1);

  // Where it leaves: retract in steps of ΔZ and compare with the independent fold. The equilibrium there is
  // Z_fold = d_fold − F_fold/k_c with d_fold = d_f − δ_fold and d_f = √(A/(8πW)) (van der Waals equal to JKR's
  // −(4/3)πRW at δ = 0). The jump must come at the first step at or past Z_fold (tolerance ΔZ). Near a fold the
  // force varies as the square root of the distance to it, so the last stable force is off by
  // k_c·√(2ΔZ·k_c/|∂²F/∂d²|); at ΔZ = 0.01 pm that is ≈ 0.2 % here (∂²F/∂d² ≈ 5e11 N/m² at this fold): 0.5 % bar.
  const double fold_piezo = formation_gap - fold.indentation - fold.force / stiffness;
  QuasiStaticSlave slave(params.tip_sample, stiffness);
  QuasiStaticState state;
  ASSERT_EQ(slave.Initialize(-0.5e-9, false, &state), QuasiStaticStatus::kOk);
  ASSERT_TRUE(state.in_contact);
  const double coarse = 10e-12, fine = 0.01e-12;
  double z = -0.5e-9;
  QuasiStaticStepResult step;
  double last_stable_force = state.force;
  for (;;) {
    z += z < fold_piezo - 20e-12 ? coarse : fine;
    ASSERT_LT(z, fold_piezo + 1e-9) << "no jump-off";
    const QuasiStaticStatus status = slave.Step(z, &state, &step);
    ASSERT_NE(status, QuasiStaticStatus::kNoEquilibrium) << "z " << z;
    if (status == QuasiStaticStatus::kJumped) break;
    last_stable_force = state.force;
  }
  ASSERT_EQ(step.num_events, 1);
  EXPECT_EQ(step.events[0].type, SlaveEventType::kJumpOffContact);
  EXPECT_GE(z, fold_piezo - 1e-18);  // 1e-18 m: rounding of the fold's own Z
  EXPECT_LT(z, fold_piezo + fine);
  EXPECT_NEAR(last_stable_force, fold.force, kIssueTolerance * std::abs(fold.force));
  // The jump event is the fold itself, located between the steps (a smooth fold on the contact branch): against
  // the independent bisection in the contact radius, to the solver's gap tolerance 1e-17 m (+ 1e-13·d) times
  // ∂F/∂d = k_c there, and Z stationary at the fold (rounding).
  const SlaveEvent& off = step.events[0];
  EXPECT_FALSE(off.branch_ended_at_kink);
  EXPECT_NEAR(off.force_before, fold.force, 2 * stiffness * (1e-17 + 1e-13 * formation_gap) + 1e-12 * std::abs(fold.force));
  EXPECT_NEAR(off.gap_before, formation_gap - fold.indentation, 2e-17 + 1e-13 * formation_gap);
  EXPECT_NEAR(off.piezo_position, fold_piezo, 1e-17);
  EXPECT_FALSE(state.in_contact);
  EXPECT_GE(state.gap, slave.tip_sample().release_gap());
}

}  // namespace
}  // namespace nanoteleop::simulation
