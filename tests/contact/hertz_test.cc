#include "contact/hertz.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/physical_constants.h"
#include "contact/effective_properties.h"

namespace nanoteleop::contact {
namespace {

using common::kPi;
const double kESiSi = CalcReducedModulus(ElasticMaterial{169e9, 0.22}, ElasticMaterial{169e9, 0.22});
constexpr double kR = 20e-9;

// docs/models.md §3 Hertz table (R = 20 nm, Si on Si) and V7; tolerances are half a unit of each printed digit.
TEST(HertzTest, TableOfModelsMdAndV7) {
  struct Row {
    double load, a_nm, a_tol, delta_nm, delta_tol, k, k_tol, p0_gpa, p0_tol;
  };
  const Row rows[] = {{1e-9, 0.55, 0.005, 0.015, 0.0005, 98, 0.5, 1.6, 0.05},
                      {10e-9, 1.19, 0.005, 0.071, 0.0005, 212, 0.5, 3.4, 0.05},  // V7
                      {100e-9, 2.57, 0.005, 0.33, 0.005, 456, 0.5, 7.3, 0.05}};
  for (const Row& row : rows) {
    const double a = CalcHertzContactRadiusFromLoad(kESiSi, kR, row.load);
    const double delta = CalcHertzIndentationFromLoad(kESiSi, kR, row.load);
    const ContactSolution<double> s = CalcHertzContact(kESiSi, kR, delta);
    EXPECT_NEAR(a * 1e9, row.a_nm, row.a_tol) << row.load;
    EXPECT_NEAR(delta * 1e9, row.delta_nm, row.delta_tol) << row.load;
    EXPECT_NEAR(s.stiffness, row.k, row.k_tol) << row.load;
    EXPECT_NEAR(CalcHertzMaxPressure(kESiSi, kR, row.load) / 1e9, row.p0_gpa, row.p0_tol) << row.load;
    // Round trip F → δ → F and a(δ) = a(F): closed forms, relative 1e-14 (a few ulps × cube root and sqrt).
    EXPECT_NEAR(s.force, row.load, 1e-14 * row.load);
    EXPECT_NEAR(s.contact_radius, a, 1e-14 * a);
  }
  // Si tip on polystyrene at 10 nN: a = 3.4 nm, δ = 0.58 nm, k_n = 26 N/m.
  const double e_ps = CalcReducedModulus(ElasticMaterial{169e9, 0.22}, ElasticMaterial{3.4e9, 0.35});
  const double a = CalcHertzContactRadiusFromLoad(e_ps, kR, 10e-9);
  EXPECT_NEAR(a * 1e9, 3.4, 0.05);
  EXPECT_NEAR(CalcHertzIndentationFromLoad(e_ps, kR, 10e-9) * 1e9, 0.58, 0.005);
  EXPECT_NEAR(2.0 * a * e_ps, 26, 0.5);
}

// Central difference of F(δ): truncation F'''h²/6 with F''' ~ F/δ³, so relative (h/δ)² ~ 1e-6 at h = 1e-3·δ.
TEST(HertzTest, StiffnessMatchesFiniteDifference) {
  for (double delta : {0.01e-9, 0.1e-9, 1e-9}) {
    const double h = 1e-3 * delta;
    const double fd = (CalcHertzContact(kESiSi, kR, delta + h).force - CalcHertzContact(kESiSi, kR, delta - h).force) /
                      (2 * h);
    const double k = CalcHertzContact(kESiSi, kR, delta).stiffness;
    EXPECT_NEAR(fd, k, 1e-6 * k) << delta;
    EXPECT_NEAR(k, 2.0 * kESiSi * std::sqrt(kR * delta), 1e-14 * k);
  }
}

TEST(HertzTest, OutOfContactAndTouching) {
  const ContactSolution<double> apart = CalcHertzContact(kESiSi, kR, -1e-10);
  EXPECT_FALSE(apart.in_contact);
  EXPECT_EQ(apart.force, 0.0);
  EXPECT_EQ(apart.stiffness, 0.0);
  const ContactSolution<double> touching = CalcHertzContact(kESiSi, kR, 0.0);
  EXPECT_TRUE(touching.in_contact);
  EXPECT_EQ(touching.force, 0.0);
  const ContactSolution<double> dmt = CalcDmtContact(kESiSi, kR, 0.05, 0.0);
  EXPECT_TRUE(dmt.in_contact);
  EXPECT_DOUBLE_EQ(dmt.force, -2 * kPi * kR * 0.05);
  EXPECT_FALSE(CalcDmtContact(kESiSi, kR, 0.05, -1e-12).in_contact);
}

// DMT: a³ = (R/K)(F + 2πRW) must invert F(δ) = Hertz − 2πRW; pull-off table rows of docs/models.md §3 (printed digits).
TEST(HertzTest, DmtLoadAndPullOff) {
  const double w = 0.1;
  for (double delta : {0.01e-9, 0.2e-9, 1e-9}) {
    const ContactSolution<double> s = CalcDmtContact(kESiSi, kR, w, delta);
    const double a = CalcDmtContactRadiusFromLoad(kESiSi, kR, w, s.force);
    EXPECT_NEAR(a, s.contact_radius, 1e-13 * a) << delta;  // closed-form round trip
  }
  EXPECT_EQ(CalcDmtContactRadiusFromLoad(kESiSi, kR, w, CalcDmtPullOffForce(kR, w)), 0.0);
  EXPECT_NEAR(CalcDmtPullOffForce(kR, 0.05) * 1e9, -6.28, 0.005);
  EXPECT_NEAR(CalcDmtPullOffForce(kR, 0.10) * 1e9, -12.6, 0.05);
  EXPECT_NEAR(CalcDmtPullOffForce(kR, 0.144) * 1e9, -18.1, 0.05);
}

// Sphere–sphere: two 14 nm particles behave as a 7 nm sphere on a flat (identical law through R_eff).
TEST(HertzTest, SphereSphereThroughEffectiveRadius) {
  const double r = CalcEffectiveRadius(14e-9, 14e-9);
  const ContactSolution<double> pair = CalcHertzContact(kESiSi, r, 0.1e-9);
  EXPECT_NEAR(pair.force, (4.0 / 3.0) * kESiSi * std::sqrt(7e-9) * std::pow(0.1e-9, 1.5), 1e-13 * pair.force);
}

// Jets over (δ, E*, R, W): values equal the double results bit for bit up to rounding (1e-14 relative), and
// derivatives equal the analytic ones: ∂F/∂δ = k_n, ∂F_Hertz/∂E* = F_Hertz/E*, ∂F_Hertz/∂R = F_Hertz/(2R), ∂F/∂W = −2πR.
TEST(HertzTest, JetMatchesDoubleAndAnalyticDerivatives) {
  using Jet = ceres::Jet<double, 4>;
  const double w = 0.05;
  const double delta = 0.3e-9;
  const Jet jd(delta, 0), je(kESiSi, 1), jr(kR, 2), jw(w, 3);
  const ContactSolution<Jet> s = CalcDmtContact(je, jr, jw, jd);
  const ContactSolution<double> d = CalcDmtContact(kESiSi, kR, w, delta);
  const double hertz = d.force + 2 * kPi * kR * w;
  EXPECT_NEAR(s.force.a, d.force, 1e-14 * hertz);
  EXPECT_NEAR(s.stiffness.a, d.stiffness, 1e-14 * d.stiffness);
  EXPECT_NEAR(s.force.v[0], d.stiffness, 1e-13 * d.stiffness);
  EXPECT_NEAR(s.force.v[1], hertz / kESiSi, 1e-13 * hertz / kESiSi);
  EXPECT_NEAR(s.force.v[2], hertz / (2 * kR) - 2 * kPi * w, 1e-13 * hertz / kR);
  EXPECT_NEAR(s.force.v[3], -2 * kPi * kR, 1e-13 * kR);
  // ∂k_n/∂δ = E*√(R/δ).
  EXPECT_NEAR(s.stiffness.v[0], kESiSi * std::sqrt(kR / delta), 1e-13 * kESiSi * std::sqrt(kR / delta));
}

}  // namespace
}  // namespace nanoteleop::contact
