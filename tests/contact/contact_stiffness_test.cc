// The contact stiffness at an operating load (contact/contact_stiffness.h) against closed forms (Hertz, DMT, the
// JKR zero-load value), a JKR curve solved here by a separately written bisection on the parametric F(a), and the
// Maugis–Dugdale displacement-control solution differentiated numerically; V7 for Hertz.
#include "contact/contact_stiffness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "common/physical_constants.h"

namespace nanoteleop::contact {
namespace {

using common::kPi;

ContactParams Params(ContactModel model, double e, double r, double w) {
  ContactParams p;
  p.model = model;
  p.reduced_modulus = e;
  p.effective_radius = r;
  p.work_of_adhesion = w;
  return p;
}

// V7 (docs/models.md §11): Hertz Si–Si, R = 20 nm, F = 10 nN: a = 1.19 nm, δ = 0.071 nm, k_n = 212 N/m. Tolerance: half
// a unit of each printed digit.
TEST(ContactStiffnessTest, HertzReproducesV7) {
  const ElasticMaterial si{169e9, 0.22};
  const auto point = CalcContactAtLoad(Params(ContactModel::kHertz, CalcReducedModulus(si, si), 20e-9, 0.0), 10e-9);
  ASSERT_TRUE(point.has_value());
  EXPECT_NEAR(point->contact_radius * 1e9, 1.19, 0.005);
  EXPECT_NEAR(point->indentation * 1e9, 0.071, 0.0005);
  EXPECT_NEAR(point->stiffness, 212.0, 0.5);
}

// k_n = 2E*a with a³ = 3FR/(4E*) is k_n = (6E*²R·F)^{1/3}; DMT replaces F by F + 2πRW. Different operations on the
// same numbers: a few ulps (1e-14 relative). Parameters: not the defaults.
TEST(ContactStiffnessTest, HertzAndDmtMatchTheClosedForm) {
  const double e = 31e9, r = 47e-9, w = 0.11;
  for (double load : {0.4e-9, 3.3e-9, 25e-9}) {
    const auto hertz = CalcContactAtLoad(Params(ContactModel::kHertz, e, r, w), load);
    const auto dmt = CalcContactAtLoad(Params(ContactModel::kDmt, e, r, w), load);
    ASSERT_TRUE(hertz && dmt);
    const double k_hertz = std::cbrt(6.0 * e * e * r * load);
    const double k_dmt = std::cbrt(6.0 * e * e * r * (load + 2.0 * kPi * r * w));
    EXPECT_NEAR(hertz->stiffness, k_hertz, 1e-14 * k_hertz) << load;
    EXPECT_NEAR(dmt->stiffness, k_dmt, 1e-14 * k_dmt) << load;
  }
}

// The defect of issue 11.7: at zero load a Hertz contact has no radius and no stiffness (and no contact to stand
// on: std::nullopt), while DMT keeps its adhesion-loaded radius. Below pull-off no model is in contact.
TEST(ContactStiffnessTest, ZeroLoadAndPullOff) {
  const double e = 31e9, r = 47e-9, w = 0.11;
  EXPECT_FALSE(CalcContactAtLoad(Params(ContactModel::kHertz, e, r, w), 0.0).has_value());
  const auto dmt = CalcContactAtLoad(Params(ContactModel::kDmt, e, r, w), 0.0);
  ASSERT_TRUE(dmt.has_value());
  EXPECT_GT(dmt->stiffness, 0.0);
  for (ContactModel model : {ContactModel::kDmt, ContactModel::kJkr}) {
    const ContactParams p = Params(model, e, r, w);
    EXPECT_FALSE(CalcContactAtLoad(p, 1.01 * CalcPullOffForce(p)).has_value());
    EXPECT_TRUE(CalcContactAtLoad(p, 0.99 * CalcPullOffForce(p)).has_value());
  }
}

// JKR at zero load: a0³ = 9πWR²/(2E*) makes dF/da = 9πWR/a0 and dδ/da = 5a0/(3R), so k_n = (6/5)·E*·a0 (derived
// from the parametric curve of contact/jkr.h). Closed form: 1e-13 relative (cube roots and square roots).
TEST(ContactStiffnessTest, JkrZeroLoadClosedForm) {
  const double e = 2.1e9, r = 33e-9, w = 0.09;
  const auto point = CalcContactAtLoad(Params(ContactModel::kJkr, e, r, w), 0.0);
  ASSERT_TRUE(point.has_value());
  const double a0 = std::cbrt(9.0 * kPi * w * r * r / (2.0 * e));
  EXPECT_NEAR(point->contact_radius, a0, 1e-13 * a0);
  EXPECT_NEAR(point->stiffness, 1.2 * e * a0, 1e-13 * 1.2 * e * a0);
}

// JKR against its parametric curve, solved here independently: F(a) = 4E*a³/(3R) − √(8πWE*a³) increases for
// a > a_c = a0/4^{1/3}, so a bisection (200 halvings, to the double spacing) finds a(F); the stiffness is the chord
// (F(a+h) − F(a−h))/(δ(a+h) − δ(a−h)), h = 1e-5·a, whose O(h²) truncation is ~1e-10 relative: tolerance 1e-8.
// Loads: tensile between pull-off and zero, zero, and compressive.
TEST(ContactStiffnessTest, JkrMatchesTheParametricCurve) {
  const double e = 2.1e9, r = 33e-9, w = 0.09;
  const auto force = [&](double a) { return 4.0 * e * a * a * a / (3.0 * r) - std::sqrt(8.0 * kPi * w * e * a * a * a); };
  const auto indentation = [&](double a) { return a * a / r - std::sqrt(2.0 * kPi * w * a / e); };
  const double a_c = std::cbrt(9.0 * kPi * w * r * r / (2.0 * e)) / std::cbrt(4.0);
  for (double load : {-1.2 * kPi * w * r, -0.3e-9, 0.0, 4.0e-9, 40e-9}) {
    double lo = a_c, hi = 100.0 * a_c;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (force(mid) < load ? lo : hi) = mid;
    }
    const double a = 0.5 * (lo + hi), h = 1e-5 * a;
    const double expected = (force(a + h) - force(a - h)) / (indentation(a + h) - indentation(a - h));
    const auto point = CalcContactAtLoad(Params(ContactModel::kJkr, e, r, w), load);
    ASSERT_TRUE(point.has_value()) << load;
    EXPECT_NEAR(point->contact_radius, a, 1e-12 * a) << load;
    EXPECT_NEAR(point->indentation, indentation(a), 1e-12 * a) << load;
    EXPECT_NEAR(point->stiffness, expected, 1e-8 * expected) << load;
  }
}

// Maugis–Dugdale against an independent evaluation: the displacement-control solution of the same law
// (CalcMaugisDugdaleContact, which solves for Ā at a given δ̄ instead of at a given F̄) at the operating point's
// indentation must give back the load, and its force chord over δ ± h (h = 1e-4·δ_s) the stiffness. The chord's
// O(h²) truncation is ~1e-8 relative and both solvers converge to ~1e-12: tolerances 1e-9 (load, relative to πWR)
// and 1e-6 (stiffness). λ = 0.20, 0.51 and 1.18 (transition regime), loads tensile, zero and compressive.
TEST(ContactStiffnessTest, MaugisDugdaleMatchesTheDisplacementSolution) {
  const double e = 10e9, r = 25e-9, w = 0.12;
  for (double z0 : {0.9e-9, 0.35e-9, 0.15e-9}) {
    ContactParams p = Params(ContactModel::kMaugisDugdale, e, r, w);
    p.equilibrium_separation = z0;
    p.ValidateOrThrow();
    const MaugisDugdaleScales scales = CalcMaugisDugdaleScales(e, r, w);
    for (double fraction : {0.5, 0.0, -3.0}) {
      const double load = fraction * CalcPullOffForce(p);
      const auto point = CalcContactAtLoad(p, load);
      ASSERT_TRUE(point.has_value()) << z0 << " " << load;
      const double h = 1e-4 * scales.indentation;
      const auto at = [&](double delta) { return CalcMaugisDugdaleContact(e, r, w, z0, delta); };
      const ContactSolution<double> centre = at(point->indentation);
      ASSERT_TRUE(centre.in_contact);
      EXPECT_NEAR(centre.force, load, 1e-9 * scales.force) << z0 << " " << load;
      const double chord = (at(point->indentation + h).force - at(point->indentation - h).force) / (2.0 * h);
      EXPECT_NEAR(point->stiffness, chord, 1e-6 * chord) << "λ = " << CalcMaugisParameter(p) << ", F = " << load;
      EXPECT_NEAR(point->stiffness, centre.stiffness, 1e-6 * chord);
    }
  }
}

}  // namespace
}  // namespace nanoteleop::contact
