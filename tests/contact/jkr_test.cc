#include "contact/jkr.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/physical_constants.h"
#include "contact/effective_properties.h"

namespace nanoteleop::contact {
namespace {

using common::kPi;
// Si tip on polystyrene, R = 20 nm, W = 0.1 J/m²: a compliant, strongly adhering contact.
const double kE = CalcReducedModulus(ElasticMaterial{169e9, 0.22}, ElasticMaterial{3.4e9, 0.35});
constexpr double kR = 20e-9;
constexpr double kW = 0.1;

// Identities of the closed forms; tolerance: relative 1e-13 (a few ulps × the cube roots and square roots).
TEST(JkrTest, ZeroLoadAndPullOffIdentities) {
  const double a0 = CalcJkrZeroLoadRadius(kE, kR, kW);
  const double f_scale = kPi * kW * kR;
  EXPECT_NEAR(a0, std::cbrt(4.5 * kPi * kW * kR * kR / kE), 1e-13 * a0);  // libgran's (4.5πWR²/E*)^{1/3}
  EXPECT_NEAR(CalcJkrForceFromRadius(kE, kR, kW, a0), 0.0, 1e-13 * f_scale);
  // Load-control pull-off at a_c = a0/4^{1/3}: F = −(3/2)πWR, and dF/da = 0 there.
  const double a_c = CalcJkrPullOffRadius(kE, kR, kW);
  EXPECT_NEAR(a_c, a0 / std::cbrt(4.0), 1e-13 * a0);
  EXPECT_NEAR(CalcJkrForceFromRadius(kE, kR, kW, a_c), -1.5 * f_scale, 1e-13 * f_scale);
  EXPECT_NEAR(CalcJkrPullOffForce(kR, kW), -1.5 * f_scale, 1e-15 * f_scale);
  const double h = 1e-4 * a_c;  // F(a_c ± h) − F(a_c) = F''h²/2 > 0 at a minimum
  EXPECT_GT(CalcJkrForceFromRadius(kE, kR, kW, a_c + h), CalcJkrForceFromRadius(kE, kR, kW, a_c));
  EXPECT_GT(CalcJkrForceFromRadius(kE, kR, kW, a_c - h), CalcJkrForceFromRadius(kE, kR, kW, a_c));
  // Displacement-control pull-off at a_d = a0/36^{1/3}: F = −(5/6)πWR, δ = −3a_d²/R.
  const double a_d = CalcJkrPullOffRadius(kE, kR, kW, JkrControl::kDisplacement);
  EXPECT_NEAR(CalcJkrForceFromRadius(kE, kR, kW, a_d), -5.0 / 6.0 * f_scale, 1e-13 * f_scale);
  EXPECT_NEAR(CalcJkrPullOffForce(kR, kW, JkrControl::kDisplacement), -5.0 / 6.0 * f_scale, 1e-15 * f_scale);
  EXPECT_NEAR(CalcJkrIndentationFromRadius(kE, kR, kW, a_d), CalcJkrMinimumIndentation(kE, kR, kW),
              1e-13 * a_d * a_d / kR);
  EXPECT_NEAR(CalcJkrMinimumIndentation(kE, kR, kW), -3.0 * a_d * a_d / kR, 1e-13 * a_d * a_d / kR);
}

// V6 and the pull-off table of docs/models.md §3 (printed digits).
TEST(JkrTest, V6PullOffRatioAndTable) {
  EXPECT_NEAR(CalcDmtPullOffForce(kR, kW) / CalcJkrPullOffForce(kR, kW), 4.0 / 3.0, 1e-15);
  EXPECT_NEAR(CalcJkrPullOffForce(kR, 0.05) * 1e9, -4.71, 0.005);
  EXPECT_NEAR(CalcJkrPullOffForce(kR, 0.10) * 1e9, -9.4, 0.05);
  EXPECT_NEAR(CalcJkrPullOffForce(kR, 0.144) * 1e9, -13.6, 0.05);
}

// a(F) from the closed-form cubic must invert F(a) on the stable branch: relative 1e-12 (cancellation in the
// discriminant near pull-off costs a few digits).
TEST(JkrTest, RadiusFromLoadInvertsForceOfRadius) {
  const double f_scale = kPi * kW * kR;
  for (double x : {-1.5, -1.4, -1.0, 0.0, 1.0, 10.0, 100.0}) {
    const double load = x * f_scale;
    const double a = CalcJkrContactRadiusFromLoad(kE, kR, kW, load);
    EXPECT_NEAR(CalcJkrForceFromRadius(kE, kR, kW, a), load, 1e-12 * f_scale * (1 + std::abs(x))) << x;
    EXPECT_GE(a, CalcJkrPullOffRadius(kE, kR, kW) * (1 - 1e-7)) << x;  // stable branch a >= a_c
  }
  EXPECT_EQ(CalcJkrContactRadiusFromLoad(kE, kR, kW, -1.6 * f_scale), 0.0);
}

TEST(JkrTest, ContactAtIndentationSolvesTheBranch) {
  const double d_min = CalcJkrMinimumIndentation(kE, kR, kW);
  for (double delta : {0.999 * d_min, 0.5 * d_min, 0.0, 0.1e-9, 1e-9, 5e-9}) {
    const ContactSolution<double> s = CalcJkrContact(kE, kR, kW, delta);
    ASSERT_TRUE(s.in_contact) << delta;
    // δ(a) reproduces δ: the Newton iteration stops at a relative step of 4e-16, so |Δδ| ~ 1e-15·a²/R.
    const double scale = s.contact_radius * s.contact_radius / kR;
    EXPECT_NEAR(CalcJkrIndentationFromRadius(kE, kR, kW, s.contact_radius), delta, 1e-13 * scale) << delta;
    EXPECT_GT(s.contact_radius, CalcJkrPullOffRadius(kE, kR, kW, JkrControl::kDisplacement)) << delta;
    // Stiffness vs a central difference: truncation (h/δ-scale)² ~ 1e-8 at h = 1e-4·a²/R, but near δ_min the
    // curvature of F(δ) grows like (δ − δ_min)^{-3/2}; 1e-5 relative covers both.
    const double h = 1e-4 * scale;
    const double fd =
        (CalcJkrContact(kE, kR, kW, delta + h).force - CalcJkrContact(kE, kR, kW, delta - h).force) / (2 * h);
    if (delta > 0.9 * d_min) {
      EXPECT_NEAR(fd, s.stiffness, 1e-5 * std::abs(s.stiffness)) << delta;
    }
  }
  // At δ = 0 (the snap-in point): a = (2πWR²/E*)^{1/3}, F = −(4/3)πWR. Closed forms, 1e-12 relative.
  const ContactSolution<double> touch = CalcJkrContact(kE, kR, kW, 0.0);
  const double a_touch = std::cbrt(2 * kPi * kW * kR * kR / kE);
  EXPECT_NEAR(touch.contact_radius, a_touch, 1e-12 * a_touch);
  EXPECT_NEAR(touch.force, -4.0 / 3.0 * kPi * kW * kR, 1e-12 * kPi * kW * kR);
  // Below the end of the branch there is no contact.
  EXPECT_FALSE(CalcJkrContact(kE, kR, kW, 1.001 * d_min).in_contact);
  // At large indentation the adhesive correction fades: F → Hertz, with relative difference O((δ_adh/δ)^{1/2}).
  const double deep = 50e-9;
  const double hertz = CalcHertzContact(kE, kR, deep).force;
  EXPECT_NEAR(CalcJkrContact(kE, kR, kW, deep).force / hertz, 1.0, 0.1);
}

TEST(JkrTest, ZeroWorkOfAdhesionIsHertz) {
  const ContactSolution<double> jkr = CalcJkrContact(kE, kR, 0.0, 1e-9);
  const ContactSolution<double> hertz = CalcHertzContact(kE, kR, 1e-9);
  EXPECT_EQ(jkr.force, hertz.force);
  EXPECT_EQ(jkr.stiffness, hertz.stiffness);
}

// Jets over (δ, E*, R, W): value equal to double (1e-14 relative), ∂F/∂δ equal to the analytic stiffness
// (1e-12 relative: implicit-function step), and ∂F/∂W, ∂F/∂E*, ∂F/∂R equal to central differences of the double
// law (relative step 1e-5, truncation ~1e-10 relative; the double solve's own noise ~1e-15/1e-5 = 1e-10).
TEST(JkrTest, JetMatchesDoubleAndDerivatives) {
  using Jet = ceres::Jet<double, 4>;
  for (double delta : {-0.5e-9, 0.0, 0.7e-9}) {
    const ContactSolution<Jet> s = CalcJkrContact(Jet(kE, 1), Jet(kR, 2), Jet(kW, 3), Jet(delta, 0));
    const ContactSolution<double> d = CalcJkrContact(kE, kR, kW, delta);
    const double f_scale = kPi * kW * kR;
    EXPECT_NEAR(s.force.a, d.force, 1e-14 * f_scale) << delta;
    EXPECT_NEAR(s.stiffness.a, d.stiffness, 1e-12 * std::abs(d.stiffness)) << delta;
    EXPECT_NEAR(s.force.v[0], d.stiffness, 1e-12 * std::abs(d.stiffness)) << delta;
    const double a = d.contact_radius;
    const double d_delta_da = 2 * a / kR - 0.5 * std::sqrt(2 * kPi * kW / (kE * a));
    EXPECT_NEAR(s.contact_radius.v[0], 1.0 / d_delta_da, 1e-12 / d_delta_da) << delta;  // da/dδ = 1/(dδ/da)
    const auto fd = [&](int which) {
      double e = kE, r = kR, w = kW;
      double* p = which == 1 ? &e : which == 2 ? &r : &w;
      const double h = 1e-5 * *p;
      *p += h;
      const double plus = CalcJkrContact(e, r, w, delta).force;
      *p -= 2 * h;
      const double minus = CalcJkrContact(e, r, w, delta).force;
      return (plus - minus) / (2 * h);
    };
    EXPECT_NEAR(s.force.v[1], fd(1), 1e-7 * f_scale / kE) << delta;
    EXPECT_NEAR(s.force.v[2], fd(2), 1e-7 * f_scale / kR) << delta;
    EXPECT_NEAR(s.force.v[3], fd(3), 1e-7 * f_scale / kW) << delta;
  }
}

}  // namespace
}  // namespace nanoteleop::contact
