#include "contact/particle_pushing.h"

#include <ceres/jet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/physical_constants.h"
#include "common/validation.h"

namespace nanoteleop::contact {
namespace {

using common::kPi;

// Independent closed forms of the JKR and DMT radii (not the library's functions).
double JkrRadius(double e_star, double r, double w, double load) {
  const double k = 4.0 / 3.0 * e_star;
  const double c = 3.0 * kPi * w * r;
  return std::cbrt(r / k * (load + c + std::sqrt(6.0 * kPi * w * r * load + c * c)));
}
double DmtRadius(double e_star, double r, double w, double load) {
  return std::cbrt(r / (4.0 / 3.0 * e_star) * (load + 2.0 * kPi * w * r));
}

ParticlePushingParams DefaultParams() { return MakeParticlePushingParams(ParticlePushingSetup{}); }

// The material-derived constants of a 14 nm Au particle on Si pushed by a Si tip. E*: docs/models.md §3 table
// (62.6 GPa, printed digits); W = √(40e-20 · 6.5e-20)/(12π·(0.165 nm)²) = 0.15710 J/m² by hand; m·g from ρ = 19300.
TEST(ParticlePushingTest, MaterialDerivedInterfaces) {
  const ParticlePushingParams p = DefaultParams();
  EXPECT_NEAR(p.particle_substrate.reduced_modulus * 1e-9, 62.6, 0.05);
  EXPECT_NEAR(p.tip_particle.reduced_modulus, p.particle_substrate.reduced_modulus, 1e-6);  // Si both sides
  const double w = std::sqrt(40e-20 * 6.5e-20) / (12.0 * kPi * 0.165e-9 * 0.165e-9);
  EXPECT_NEAR(p.particle_substrate.work_of_adhesion, w, 1e-12 * w);
  EXPECT_NEAR(p.particle_substrate.work_of_adhesion, 0.15710, 5e-6);
  EXPECT_NEAR(p.tip_particle.effective_radius, 20e-9 * 14e-9 / 34e-9, 1e-22);
  EXPECT_NEAR(p.particle_substrate.effective_radius, 14e-9, 0.0);
  const double weight = 4.0 / 3.0 * kPi * std::pow(14e-9, 3) * 19300.0 * common::kStandardGravity;
  EXPECT_NEAR(p.particle_weight, weight, 1e-12 * weight);
  EXPECT_EQ(p.tip_particle.capillary_force, 0.0);
}

// Geometry: sin θ = (h + R_t − R_p)/(R_t + R_p), z_P = R_p(1 + sin θ), ρ_c = (R_t + R_p)cos θ. Relative 1e-14:
// a few ulps of the arithmetic.
TEST(ParticlePushingTest, ContactGeometry) {
  const ParticlePushingParams p = DefaultParams();
  for (double h : {0.0, 3e-9, 10e-9, 20e-9}) {
    const PushingThresholds t = CalcPushingThresholds(p, h);
    const double s = (h + 6e-9) / 34e-9;
    EXPECT_NEAR(t.sin_theta, s, 1e-14);
    EXPECT_NEAR(t.contact_height, 14e-9 * (1.0 + s), 1e-14 * 28e-9);
    EXPECT_NEAR(t.contact_distance, 34e-9 * std::sqrt(1.0 - s * s), 1e-14 * 34e-9);
  }
  // h < 0 is the tip touching the substrate.
  EXPECT_EQ(CalcPushingThresholds(p, -1e-9).sin_theta, CalcPushingThresholds(p, 0.0).sin_theta);
  // At or above h = 2R_p the apex passes above the particle.
  EXPECT_EQ(CalcPushingThresholds(p, 28e-9).mode, PushingMode::kNone);
}

// Sliding: F = τ_ps·π·a_ps² with the JKR radius under the load; rolling: the moment about the front edge of the
// particle–substrate contact vanishes at F_roll (checked as a cross product of lever arm and force);
// sticking: the tangential demand equals the tip–particle Bowden–Tabor friction at F_stick. Tolerance relative
// 1e-12: the closed forms agree to rounding; the bisected root is converged to 1e-15 relative.
TEST(ParticlePushingTest, ThresholdsMatchClosedFormsWithLoadAndCapillary) {
  ParticlePushingSetup setup;
  setup.capillary = true;
  setup.tip_vertical_load = 0.2e-9;
  setup.particle_substrate_shear_strength = 150e6;
  const ParticlePushingParams p = MakeParticlePushingParams(setup);
  const PushingInterface& ps = p.particle_substrate;
  const PushingInterface& tp = p.tip_particle;
  // Meniscus: 2πRγ(cos 70° + cos 20°) (gold 70°, silicon 20°).
  const double cos_sum = std::cos(70.0 * kPi / 180.0) + std::cos(20.0 * kPi / 180.0);
  EXPECT_NEAR(ps.capillary_force, 2.0 * kPi * 14e-9 * 0.072 * cos_sum, 1e-12 * ps.capillary_force);
  for (double h : {0.0, 4e-9, 12e-9}) {
    const PushingThresholds t = CalcPushingThresholds(p, h);
    const double load = 0.2e-9 + p.particle_weight + ps.capillary_force;
    const double a_ps = JkrRadius(ps.reduced_modulus, 14e-9, ps.work_of_adhesion, load);
    EXPECT_NEAR(t.substrate_contact_radius, a_ps, 1e-12 * a_ps);
    EXPECT_NEAR(t.sliding_force, 150e6 * kPi * a_ps * a_ps, 1e-12 * t.sliding_force);
    EXPECT_NEAR(t.substrate_adhesion, 1.5 * kPi * ps.work_of_adhesion * 14e-9, 1e-14 * t.substrate_adhesion);

    // Moment about the pivot E = (a_ps, 0) of the tip force (F, −V) at P = (−R_p cos θ, z_P) and of the holding
    // load (adhesion + meniscus + weight) at the contact centre (0, 0): (r × f)_y = r_z f_x − r_x f_z.
    const double s = t.sin_theta;
    const double c = std::sqrt(1.0 - s * s);
    const Eigen::Vector2d pivot(a_ps, 0.0);
    const Eigen::Vector2d r_tip = Eigen::Vector2d(-14e-9 * c, t.contact_height) - pivot;
    const Eigen::Vector2d r_hold = Eigen::Vector2d(0.0, 0.0) - pivot;
    const double hold = t.substrate_adhesion + ps.capillary_force + p.particle_weight;
    const auto moment = [](const Eigen::Vector2d& r, const Eigen::Vector2d& f) {
      return r.y() * f.x() - r.x() * f.y();
    };
    const double net = moment(r_tip, {t.rolling_force, -0.2e-9}) + moment(r_hold, {0.0, -hold});
    EXPECT_NEAR(net, 0.0, 1e-12 * t.rolling_force * t.contact_height) << h;

    const double normal = t.sticking_force * c + 0.2e-9 * s + tp.capillary_force;
    const double a_tp = JkrRadius(tp.reduced_modulus, tp.effective_radius, tp.work_of_adhesion, normal);
    const double demand = t.sticking_force * s - 0.2e-9 * c;
    EXPECT_NEAR(demand, tp.shear_strength * kPi * a_tp * a_tp, 1e-12 * t.sticking_force) << h;
  }
}

// DMT law: radius ((R/K)(L + 2πWR))^{1/3} and adhesion 2πWR.
TEST(ParticlePushingTest, DmtLaw) {
  ParticlePushingSetup setup;
  setup.contact_law = PushingContactLaw::kDmt;
  const ParticlePushingParams p = MakeParticlePushingParams(setup);
  const PushingThresholds t = CalcPushingThresholds(p, 3e-9);
  const PushingInterface& ps = p.particle_substrate;
  const double a = DmtRadius(ps.reduced_modulus, 14e-9, ps.work_of_adhesion, p.particle_weight);
  EXPECT_NEAR(t.substrate_contact_radius, a, 1e-12 * a);
  EXPECT_NEAR(t.substrate_adhesion, 2.0 * kPi * ps.work_of_adhesion * 14e-9, 1e-14 * t.substrate_adhesion);
  EXPECT_EQ(ParsePushingContactLaw("dmt"), PushingContactLaw::kDmt);
  EXPECT_EQ(ToString(PushingContactLaw::kJkr), "jkr");
  EXPECT_THAT([] { ParsePushingContactLaw("hertz"); },
              ::testing::ThrowsMessage<common::ValidationError>(
                  ::testing::StrEq("particle_pushing.contact_law (\"hertz\") must be one of jkr, dmt")));
}

// Without a meniscus the modes follow the tip height: sliding low (1.14 nN < 1.17 nN rolling at 1 nm, by hand
// from the closed forms), rolling in the middle, sticking high (the tangential demand F·sin θ grows with θ).
TEST(ParticlePushingTest, ModeFollowsTipHeight) {
  const ParticlePushingParams p = DefaultParams();
  EXPECT_EQ(CalcPushingThresholds(p, 0.0).mode, PushingMode::kSliding);
  EXPECT_EQ(CalcPushingThresholds(p, 8e-9).mode, PushingMode::kRolling);
  EXPECT_EQ(CalcPushingThresholds(p, 24e-9).mode, PushingMode::kSticking);
  const PushingThresholds t = CalcPushingThresholds(p, 1e-9);
  EXPECT_NEAR(t.sliding_force * 1e9, 1.14, 0.005);
  EXPECT_NEAR(t.rolling_force * 1e9, 1.17, 0.005);
  EXPECT_NEAR(t.critical_force, t.sliding_force, 0.0);
}

// Limits: τ_ps → 0 always slides; a strongly bonded substrate interface rolls (F_roll/F_slide =
// F_hold/(τ_ps·π·a_ps·z_P): a large τ_ps, not a small a_ps, favours rolling); a slippery tip contact high on the
// particle sticks; a contact at or below the particle's equator (sin θ ≤ 0) can never slip upward.
TEST(ParticlePushingTest, LimitingCases) {
  ParticlePushingParams p = DefaultParams();
  p.particle_substrate.shear_strength = 1e3;
  for (double h : {0.0, 5e-9, 15e-9, 25e-9}) EXPECT_EQ(CalcPushingThresholds(p, h).mode, PushingMode::kSliding) << h;

  p = DefaultParams();
  p.particle_substrate.shear_strength = 2e9;
  for (double h : {0.0, 5e-9}) EXPECT_EQ(CalcPushingThresholds(p, h).mode, PushingMode::kRolling) << h;

  p = DefaultParams();
  p.tip_particle.shear_strength = 1e6;
  EXPECT_EQ(CalcPushingThresholds(p, 10e-9).mode, PushingMode::kSticking);

  p = DefaultParams();
  p.tip_radius = 5e-9;  // sin θ = (0 + 5 − 14)/19 < 0 at h = 0
  const PushingThresholds low = CalcPushingThresholds(p, 0.0);
  EXPECT_LT(low.sin_theta, 0.0);
  EXPECT_TRUE(std::isinf(low.sticking_force));
  EXPECT_NE(low.mode, PushingMode::kSticking);
}

// The rolling force is a template: its Jet derivative with respect to V is (a_ps + R_p cos θ)/z_P exactly.
TEST(ParticlePushingTest, RollingForceDifferentiates) {
  using Jet = ceres::Jet<double, 1>;
  const double s = 0.3;
  const Jet f = CalcRollingPushForce(Jet(14e-9), Jet(s), Jet(2e-9), Jet(0.1e-9, 0), Jet(10e-9));
  const double expected = (2e-9 + 14e-9 * std::sqrt(1.0 - s * s)) / (14e-9 * (1.0 + s));
  EXPECT_NEAR(f.v[0], expected, 1e-14 * expected);
}

// Lateral plant, sliding: below F_c the particle stays and F = k·overlap; beyond, the particle keeps the overlap
// at F_c/k, so it trails the tip by exactly ρ_c − F_c/k; the reaction on the tip is −F·e. Tolerances: relative
// 1e-12 of the lengths (sums of nm-scale steps).
TEST(ParticlePushingTest, PlantSlidesAtTheCriticalForce) {
  const ParticlePushingParams p = DefaultParams();
  const double h = 0.0;
  const PushingThresholds t = CalcPushingThresholds(p, h);
  ASSERT_EQ(t.mode, PushingMode::kSliding);
  ParticlePushState state;
  state.p_PS = Eigen::Vector2d(0.0, 0.0);
  // Out of reach.
  ParticlePushStep step = StepParticlePush(p, Eigen::Vector2d(-t.contact_distance - 1e-9, 0.0), h, &state);
  EXPECT_FALSE(step.in_contact);
  EXPECT_EQ(step.mode, PushingMode::kNone);
  // Loaded below the threshold: overlap 0.5·F_c/k.
  const double small = 0.5 * t.critical_force / p.lateral_stiffness;
  step = StepParticlePush(p, Eigen::Vector2d(-t.contact_distance + small, 0.0), h, &state);
  EXPECT_TRUE(step.in_contact);
  EXPECT_EQ(step.mode, PushingMode::kNone);
  EXPECT_NEAR(step.push_force, 0.5 * t.critical_force, 1e-9 * t.critical_force);
  EXPECT_EQ(state.p_PS.x(), 0.0);
  // Pushed 0.5 nm at a time through 10 nm.
  double tip_x = -t.contact_distance + small;
  for (int i = 0; i < 20; ++i) {
    tip_x += 0.5e-9;
    step = StepParticlePush(p, Eigen::Vector2d(tip_x, 0.0), h, &state);
    EXPECT_EQ(step.mode, PushingMode::kSliding);
    EXPECT_NEAR(step.push_force, t.critical_force, 1e-12 * t.critical_force);
    EXPECT_NEAR(step.f_T_S.x(), -t.critical_force, 1e-12 * t.critical_force);
    EXPECT_NEAR(step.f_T_S.y(), 0.0, 1e-30);
  }
  EXPECT_NEAR(state.p_PS.x() - tip_x, t.contact_distance - t.critical_force / p.lateral_stiffness, 1e-12 * 34e-9);
  EXPECT_NEAR(state.travelled, state.p_PS.x(), 1e-12 * 34e-9);
  EXPECT_EQ(state.rolled_angle, 0.0);
  // An oblique approach pushes the particle along the line of centres.
  ParticlePushState oblique;
  const Eigen::Vector2d dir = Eigen::Vector2d(1.0, 1.0).normalized();
  StepParticlePush(p, -dir * (t.contact_distance - 2.0 * t.critical_force / p.lateral_stiffness), h, &oblique);
  EXPECT_NEAR(oblique.p_PS.x(), oblique.p_PS.y(), 1e-12 * 34e-9);
  EXPECT_GT(oblique.p_PS.x(), 0.0);
}

// In-plane friction at the tip contact: a slightly off-centre push (φ = asin(2 nm/ρ) ≈ 3.5°) is carried along
// the tip's motion, keeping the offset of the line of centres (no growth), with the reaction −F_c·d; a strongly
// off-centre push (φ = 60°: in-plane demand F_c·sin φ = 0.99 nN > τ_tp·π·a_tp² ≈ 0.6 nN) slips off along the line of
// centres, so the offset grows. Tolerances: relative 1e-12 of the nm-scale lengths.
TEST(ParticlePushingTest, PlantCarriesSmallOffsetsAndSlipsLargeOnes) {
  const ParticlePushingParams p = DefaultParams();
  const double h = 0.0;
  const PushingThresholds t = CalcPushingThresholds(p, h);
  ASSERT_EQ(t.mode, PushingMode::kSliding);
  const double loaded = t.contact_distance - t.critical_force / p.lateral_stiffness;
  {
    ParticlePushState state;
    const double offset = 2e-9;
    Eigen::Vector2d tip(-std::sqrt(loaded * loaded - offset * offset), offset);
    StepParticlePush(p, tip, h, &state);  // at the loaded distance: F = F_c, no motion (up to rounding)
    EXPECT_LT(state.p_PS.norm(), 1e-20);
    ParticlePushStep step;
    for (int i = 0; i < 20; ++i) {
      tip.x() += 0.5e-9;
      step = StepParticlePush(p, tip, h, &state);
    }
    EXPECT_EQ(step.mode, PushingMode::kSliding);
    EXPECT_NEAR(state.p_PS.x(), 10e-9, 1e-12 * 34e-9);
    EXPECT_NEAR(state.p_PS.y(), 0.0, 1e-12 * 34e-9);
    EXPECT_NEAR(step.f_T_S.x(), -t.critical_force, 1e-12 * t.critical_force);
    EXPECT_NEAR(step.f_T_S.y(), 0.0, 1e-12 * t.critical_force);
  }
  {
    ParticlePushState state;
    const double phi = 60.0 * kPi / 180.0;
    Eigen::Vector2d tip = -loaded * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    StepParticlePush(p, tip, h, &state);
    const Eigen::Vector2d e = (state.p_PS - (tip + Eigen::Vector2d(0.5e-9, 0.0))).normalized();
    tip.x() += 0.5e-9;
    StepParticlePush(p, tip, h, &state);
    EXPECT_GT(state.p_PS.norm(), 0.0);
    EXPECT_NEAR(state.p_PS.x() * e.y() - state.p_PS.y() * e.x(), 0.0, 1e-12 * 34e-9);  // moved along e
    EXPECT_GT(state.p_PS.y(), 0.0);  // away from the tip's line of motion
  }
}

// Rolling: the particle moves like in sliding and the rolled angle is the travel over R_p.
TEST(ParticlePushingTest, PlantRolls) {
  const ParticlePushingParams p = DefaultParams();
  const double h = 8e-9;
  const PushingThresholds t = CalcPushingThresholds(p, h);
  ASSERT_EQ(t.mode, PushingMode::kRolling);
  ParticlePushState state;
  const double tip_x = -t.contact_distance + 5e-9;
  const ParticlePushStep step = StepParticlePush(p, Eigen::Vector2d(tip_x, 0.0), h, &state);
  EXPECT_EQ(step.mode, PushingMode::kRolling);
  const double advance = 5e-9 - t.critical_force / p.lateral_stiffness;
  EXPECT_NEAR(state.p_PS.x(), advance, 1e-12 * 34e-9);
  EXPECT_NEAR(state.rolled_angle, advance / 14e-9, 1e-12);
}

// Sticking: the particle stays; at the threshold the tip rides over (force 0) until it leaves the footprint; then
// contact starts afresh.
TEST(ParticlePushingTest, PlantSticksAndTheTipRidesOver) {
  const ParticlePushingParams p = DefaultParams();
  const double h = 24e-9;
  const PushingThresholds t = CalcPushingThresholds(p, h);
  ASSERT_EQ(t.mode, PushingMode::kSticking);
  ParticlePushState state;
  state.p_PS = Eigen::Vector2d(1e-9, 2e-9);
  const Eigen::Vector2d start = state.p_PS - Eigen::Vector2d(t.contact_distance - 1e-12, 0.0);
  ParticlePushStep step = StepParticlePush(p, start, h, &state);
  EXPECT_EQ(step.mode, PushingMode::kNone);
  EXPECT_FALSE(state.riding_over);
  step = StepParticlePush(p, start + Eigen::Vector2d(1e-9, 0.0), h, &state);
  EXPECT_EQ(step.mode, PushingMode::kSticking);
  EXPECT_NEAR(step.push_force, t.critical_force, 1e-12 * t.critical_force);
  EXPECT_TRUE(state.riding_over);
  step = StepParticlePush(p, start + Eigen::Vector2d(t.contact_distance, 0.0), h, &state);  // over the centre
  EXPECT_EQ(step.push_force, 0.0);
  EXPECT_EQ(step.mode, PushingMode::kSticking);
  step = StepParticlePush(p, start + Eigen::Vector2d(2.0 * t.contact_distance + 1e-9, 0.0), h, &state);
  EXPECT_FALSE(step.in_contact);
  EXPECT_FALSE(state.riding_over);
  EXPECT_EQ(state.p_PS, Eigen::Vector2d(1e-9, 2e-9));
  // Above the particle there is never contact.
  EXPECT_FALSE(StepParticlePush(p, state.p_PS, 28e-9, &state).in_contact);
}

// Refusals, with the message naming struct, field, value and rule.
TEST(ParticlePushingTest, RefusesBadConfiguration) {
  ParticlePushingParams p = DefaultParams();
  p.particle_radius = -14e-9;
  try {
    p.ValidateOrThrow();
    FAIL() << "expected a ValidationError";
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "particle_pushing.particle_radius (-14 nm) must be > 0");
  }
  p = DefaultParams();
  p.particle_substrate.shear_strength = 0.0;
  EXPECT_THROW(p.ValidateOrThrow(), common::ValidationError);
  p = DefaultParams();
  p.tip_vertical_load = 1e-6;  // 1 µN pushes the tip down the particle's side
  try {
    p.ValidateOrThrow();
    FAIL() << "expected a ValidationError";
  } catch (const common::ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("particle_pushing.tip_vertical_load (1 µN) must be <= the tip–particle "
                                         "friction that holds the tip on the particle's side"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace nanoteleop::contact
