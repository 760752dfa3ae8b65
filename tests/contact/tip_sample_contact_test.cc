// The adhesive contact laws joined to van der Waals (contact/tip_sample_contact.h): formation gap, indentation
// offset and the end of the neck against closed forms of the JKR parametric curve, continuity at formation, the
// hysteretic branch state. Parameters are a compliant polymer-like contact, not the Si/SiO₂ defaults.

#include "contact/tip_sample_contact.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/physical_constants.h"

namespace nanoteleop::contact {
namespace {

using common::kPi;

constexpr double kHamaker = 8e-20;     // J
constexpr double kRadius = 30e-9;      // m, tip radius = effective radius (tip on a plane)
constexpr double kA0 = 0.18e-9;        // m, intermolecular distance
constexpr double kModulus = 2.5e9;     // Pa, E*

TipSampleContactParams Params(ContactModel model, double work_of_adhesion) {
  TipSampleContactParams p;
  p.interaction.van_der_waals.hamaker_constant = kHamaker;
  p.interaction.SetTipRadius(kRadius);
  p.interaction.SetContactDistance(kA0);
  p.interaction.capillary_enabled = false;
  p.contact.model = model;
  p.contact.reduced_modulus = kModulus;
  p.contact.effective_radius = kRadius;
  p.contact.work_of_adhesion = work_of_adhesion;
  p.contact.equilibrium_separation = 0.25e-9;
  return p;
}

double Total(const TipSampleContact& model, bool in_contact, double gap) {
  return model.CalcForces<double>(false, in_contact, gap, 0.0).Total().force;
}

// JKR closed forms (Johnson, Kendall & Roberts 1971), written out here independently of contact/jkr.h.
double JkrIndentation(double a, double w) { return a * a / kRadius - std::sqrt(2 * kPi * w * a / kModulus); }
double JkrForce(double a, double w) {
  return 4 * kModulus * a * a * a / (3 * kRadius) - std::sqrt(8 * kPi * w * kModulus * a * a * a);
}

TEST(TipSampleContactTest, JkrFormsWhereVanDerWaalsReachesTheTouchingForce) {
  const double w = 0.04;  // J/m², below A/(8πa0²) = 0.098 J/m²: F_vdW(a0) is the stronger attraction
  ASSERT_LT(-kHamaker * kRadius / (6 * kA0 * kA0), -4.0 / 3.0 * kPi * kRadius * w);
  const TipSampleContact model(Params(ContactModel::kJkr, w));
  // −AR/(6d_f²) = −(4/3)πRW ⇔ d_f = √(A/(8πW)). 1e-12: d_f is bisected to adjacent doubles.
  EXPECT_NEAR(model.formation_gap(), std::sqrt(kHamaker / (8 * kPi * w)), 1e-12 * kA0);
  EXPECT_EQ(model.formation_indentation(), 0.0);
  // The branch ends where dδ/da = 0: a_d³ = πWR²/(8E*), δ_d = δ(a_d). 1e-8: δ_min is taken 1e-9·|δ_min| inside.
  const double a_d = std::cbrt(kPi * w * kRadius * kRadius / (8 * kModulus));
  EXPECT_NEAR(model.release_gap(), model.formation_gap() - JkrIndentation(a_d, w), 1e-8 * std::abs(JkrIndentation(a_d, w)));
  EXPECT_GT(model.release_gap(), model.formation_gap());

  // At d_f the contact law starts at JKR's δ = 0 force −(4/3)πRW (1e-12: the JKR radius solve is exact to rounding).
  const double d_f = model.formation_gap();
  EXPECT_NEAR(Total(model, true, d_f), -4.0 / 3.0 * kPi * kRadius * w, 1e-12 * kPi * kRadius * w);
  // Continuous at d_f: across ±h the force changes by the one-sided gradients times h, JKR's (2/3)E*a at δ = 0
  // (a³ = 2πWR²/E*) inside and van der Waals' AR/(3d_f³) outside; 1 % margin for their variation over h.
  const double h = 1e-15;
  const double a_touch = std::cbrt(2 * kPi * w * kRadius * kRadius / kModulus);
  const double gradients = 2.0 / 3.0 * kModulus * a_touch + kHamaker * kRadius / (3 * d_f * d_f * d_f);
  const double step = Total(model, false, d_f - h) - Total(model, false, d_f + h);
  EXPECT_LE(std::abs(step), 1.01 * h * gradients);
}

TEST(TipSampleContactTest, WeakVanDerWaalsShiftsTheIndentation) {
  // F_vdW(a0) = −AR/(6a0²) is weaker than −(4/3)πRW here: contact forms at a0, already indented by δ_s.
  const double w = 0.12;
  ASSERT_GT(-kHamaker * kRadius / (6 * kA0 * kA0), -4.0 / 3.0 * kPi * kRadius * w);
  const TipSampleContact model(Params(ContactModel::kJkr, w));
  EXPECT_EQ(model.formation_gap(), kA0);
  // Independent: the JKR load F(a) = F_vdW(a0) is a quadratic in u = a^{3/2}, (4E*/3R)u² − √(8πWE*)u − F = 0.
  const double target = -kHamaker * kRadius / (6 * kA0 * kA0);
  const double c2 = 4 * kModulus / (3 * kRadius), c1 = std::sqrt(8 * kPi * w * kModulus);
  const double u = (c1 + std::sqrt(c1 * c1 + 4 * c2 * target)) / (2 * c2);
  const double a = std::cbrt(u * u);
  ASSERT_NEAR(JkrForce(a, w), target, 1e-9 * std::abs(target));
  // 1e-9: bisection to rounding; the closed form itself is good to ~1e-15.
  EXPECT_NEAR(model.formation_indentation(), JkrIndentation(a, w), 1e-9 * std::abs(JkrIndentation(a, w)));
  EXPECT_GT(model.formation_indentation(), 0.0);
  // Continuous at a0 (the total includes van der Waals at the gap on the outside, saturated on the inside).
  const double h = 1e-15;
  EXPECT_NEAR(Total(model, false, kA0 - h), Total(model, false, kA0 + h), 1e-4 * std::abs(target));
}

TEST(TipSampleContactTest, BranchStateSelectsTheNeck) {
  const double w = 0.05;
  const TipSampleContact model(Params(ContactModel::kJkr, w));
  const double d_f = model.formation_gap(), d_r = model.release_gap();
  const double inside_neck = 0.5 * (d_f + d_r);
  // Approaching: out of contact until d_f; in contact: kept until d_r.
  EXPECT_FALSE(model.UpdateContactBranch(false, inside_neck));
  EXPECT_TRUE(model.UpdateContactBranch(false, 0.999 * d_f));
  EXPECT_TRUE(model.UpdateContactBranch(true, inside_neck));
  EXPECT_FALSE(model.UpdateContactBranch(true, d_r));
  // In the neck the law is JKR's tensile branch, on the same gap the approaching tip feels van der Waals only.
  const double vdw = -kHamaker * kRadius / (6 * inside_neck * inside_neck);
  EXPECT_NEAR(Total(model, false, inside_neck), vdw, 1e-12 * std::abs(vdw));
  const ContactSolution<double> jkr = CalcJkrContact<double>(kModulus, kRadius, w, d_f - inside_neck);
  ASSERT_TRUE(jkr.in_contact);
  EXPECT_NEAR(Total(model, true, inside_neck), jkr.force, 1e-12 * std::abs(jkr.force));
  EXPECT_LT(jkr.force, vdw);  // the neck holds the tip harder than van der Waals would
  // The breakdown: van der Waals held at F_vdW(d_f), the contact column the rest.
  const TipSampleForces<double> parts = model.CalcForces<double>(false, true, inside_neck, 0.0);
  EXPECT_NEAR(parts.van_der_waals.force, -4.0 / 3.0 * kPi * kRadius * w, 1e-9 * kPi * kRadius * w);
  EXPECT_EQ(parts.van_der_waals.gradient, 0.0);
  EXPECT_NEAR(parts.contact.gradient, -jkr.stiffness, 1e-12 * std::abs(jkr.stiffness));
}

TEST(TipSampleContactTest, MaugisDugdaleIsContinuousAtFormation) {
  // λ ≈ 1.9, and ≈ 0.76 where the displacement-stable branch ends at a → 0.
  for (const double z0 : {0.12e-9, 0.3e-9}) {
    TipSampleContactParams p = Params(ContactModel::kMaugisDugdale, 0.04);
    p.contact.equilibrium_separation = z0;
    const TipSampleContact model(p);
    const double d_f = model.formation_gap();
    const double touching = CalcContact<double>(p.contact, model.formation_indentation()).force;
    // Either d_f > a0 with F_vdW(d_f) = F_MD(0), or d_f = a0 with F_MD(δ_s) = F_vdW(a0).
    const double vdw = -kHamaker * kRadius / (6 * d_f * d_f);
    EXPECT_NEAR(touching, vdw, 1e-9 * std::abs(vdw)) << "z0 " << z0;
    const double h = 1e-15;
    EXPECT_NEAR(Total(model, false, d_f - h), Total(model, false, d_f + h), 1e-4 * std::abs(vdw)) << "z0 " << z0;
    EXPECT_NEAR(model.release_gap(), model.formation_gap() + model.formation_indentation() -
                                         CalcMinimumIndentation(p.contact),
                1e-8 * std::abs(CalcMinimumIndentation(p.contact)));
  }
}

TEST(TipSampleContactTest, HertzAndDmtKeepTheirLaw) {
  for (const ContactModel m : {ContactModel::kHertz, ContactModel::kDmt}) {
    const TipSampleContact model(Params(m, 0.05));
    EXPECT_EQ(model.formation_gap(), kA0);
    EXPECT_EQ(model.release_gap(), kA0);
    EXPECT_EQ(model.CalcIndentation(0.1e-9), kA0 - 0.1e-9);
    EXPECT_EQ(Total(model, true, 0.1e-9), Total(model, false, 0.1e-9));
  }
}

}  // namespace
}  // namespace nanoteleop::contact
