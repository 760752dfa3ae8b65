#include "contact/contact_model.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.h"
#include "common/physical_constants.h"
#include "common/validation.h"

namespace nanoteleop::contact {
namespace {

using common::kPi;
constexpr ContactModel kAllModels[] = {ContactModel::kHertz, ContactModel::kDmt, ContactModel::kJkr,
                                       ContactModel::kMaugisDugdale};

// Si tip (R = 20 nm) on a 14 nm-radius polystyrene particle: a sphere–sphere contact in the Maugis–Dugdale range.
ContactPair TipOnParticle() {
  ContactPair pair;
  pair.body1 = {169e9, 0.22};
  pair.radius1 = 20e-9;
  pair.body2 = {3.4e9, 0.35};
  pair.radius2 = 14e-9;
  pair.work_of_adhesion = 0.1;
  pair.equilibrium_separation = 0.2e-9;
  return pair;
}

TEST(ContactModelTest, NamesRoundTrip) {
  for (ContactModel model : kAllModels) {
    EXPECT_EQ(ParseContactModel(ContactModelName(model)), model);
  }
  EXPECT_EQ(ContactModelName(ContactModel::kMaugisDugdale), "maugis_dugdale");
  try {
    ParseContactModel("hertzian");
    ADD_FAILURE() << "no error";
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "contact.model (\"hertzian\") must be one of hertz, dmt, jkr, maugis_dugdale");
  }
}

TEST(ContactModelTest, MakeContactParamsUsesEffectiveQuantities) {
  const ContactPair pair = TipOnParticle();
  const ContactParams p = MakeContactParams(pair, ContactModel::kJkr);
  EXPECT_EQ(p.model, ContactModel::kJkr);
  EXPECT_NEAR(p.effective_radius, 20e-9 * 14e-9 / 34e-9, 1e-24);
  EXPECT_EQ(p.reduced_modulus, CalcReducedModulus(pair.body1, pair.body2));
  EXPECT_EQ(p.effective_shear_modulus, CalcEffectiveShearModulus(pair.body1, pair.body2));
  EXPECT_EQ(p.work_of_adhesion, 0.1);
  EXPECT_NO_THROW(p.ValidateOrThrow());
  // The default params are Si on SiO₂: E* = 52.3 GPa and G* = 11.7 GPa to their printed digits.
  const ContactParams d;
  ContactPair si_sio2;
  EXPECT_NEAR(d.reduced_modulus, CalcReducedModulus(si_sio2.body1, si_sio2.body2), 0.05e9);
  EXPECT_NEAR(d.effective_shear_modulus, CalcEffectiveShearModulus(si_sio2.body1, si_sio2.body2), 0.05e9);
}

// Every model on the sphere–sphere pair: identical to its own header's law with R_eff, gradient = dF/dδ, the gap
// form has gradient −dF/dδ, and the stiffness matches a central difference (truncation ≪ 1e-5 relative at
// h = 1e-13 m for indentations ≥ 0.2 nm).
TEST(ContactModelTest, EveryModelOnSphereSphereContact) {
  for (ContactModel model : kAllModels) {
    const ContactParams p = MakeContactParams(TipOnParticle(), model);
    for (double delta : {0.2e-9, 1e-9, 3e-9}) {
      const ContactSolution<double> s = CalcContact(p, delta);
      ASSERT_TRUE(s.in_contact) << ContactModelName(model);
      const common::ForceGradient<double> fg = CalcContactForce(p, delta);
      EXPECT_EQ(fg.force, s.force);
      EXPECT_EQ(fg.gradient, s.stiffness);
      const double a0 = common::kUniversalContactSeparation;
      const common::ForceGradient<double> at_gap = CalcContactForceAtGap(p, a0 - delta, a0);
      EXPECT_NEAR(at_gap.force, s.force, 1e-12 * std::abs(s.force) + 1e-20);  // δ = a0 − gap rounds once
      EXPECT_NEAR(at_gap.gradient, -s.stiffness, 1e-9 * std::abs(s.stiffness));
      EXPECT_EQ(CalcContactRadius(p, delta), s.contact_radius);
      EXPECT_EQ(CalcNormalContactStiffness(p, delta), s.stiffness);
      const double h = 1e-13;
      const double fd = (CalcContact(p, delta + h).force - CalcContact(p, delta - h).force) / (2 * h);
      EXPECT_NEAR(fd, s.stiffness, 1e-5 * std::abs(s.stiffness)) << ContactModelName(model) << " " << delta;
    }
  }
  const ContactParams hertz = MakeContactParams(TipOnParticle(), ContactModel::kHertz);
  const ContactSolution<double> direct =
      CalcHertzContact(hertz.reduced_modulus, hertz.effective_radius, 1e-9);
  EXPECT_EQ(CalcContact(hertz, 1e-9).force, direct.force);
}

// Jets through the dispatcher: value equal to double, ∂F/∂δ equal to the returned gradient (relative 1e-12).
// For Maugis–Dugdale the Jet part of the stiffness is a central difference (relative step 1e-5 → 1e-4 tolerance
// against a coarser difference of the double law).
TEST(ContactModelTest, JetEqualsDoubleForEveryModel) {
  using Jet = ceres::Jet<double, 1>;
  for (ContactModel model : kAllModels) {
    const ContactParams p = MakeContactParams(TipOnParticle(), model);
    for (double delta : {0.0, 0.5e-9, 2e-9}) {
      const common::ForceGradient<Jet> j = CalcContactForce(p, Jet(delta, 0));
      const common::ForceGradient<double> d = CalcContactForce(p, delta);
      const double f_scale = kPi * p.work_of_adhesion * p.effective_radius;
      EXPECT_NEAR(j.force.a, d.force, 1e-13 * (f_scale + std::abs(d.force))) << ContactModelName(model);
      EXPECT_NEAR(j.gradient.a, d.gradient, 1e-12 * std::abs(d.gradient)) << ContactModelName(model);
      EXPECT_NEAR(j.force.v[0], d.gradient, 1e-12 * std::abs(d.gradient) + 1e-12) << ContactModelName(model);
      if (delta > 0.0) {
        const double h = 1e-12;
        const double curvature = (CalcContactForce(p, delta + h).gradient - CalcContactForce(p, delta - h).gradient) /
                                 (2 * h);
        EXPECT_NEAR(j.gradient.v[0], curvature, 1e-4 * std::abs(curvature)) << ContactModelName(model);
      }
    }
  }
}

// V6 (docs/models.md §11) through ContactParams, and every model's pull-off and branch end.
TEST(ContactModelTest, PullOffAndBranchEnds) {
  ContactParams p = MakeContactParams(TipOnParticle(), ContactModel::kDmt);
  const double f_scale = kPi * p.work_of_adhesion * p.effective_radius;
  const double dmt = CalcPullOffForce(p);
  p.model = ContactModel::kJkr;
  const double jkr = CalcPullOffForce(p);
  EXPECT_NEAR(dmt / jkr, 4.0 / 3.0, 1e-15);  // V6
  EXPECT_NEAR(jkr, -1.5 * f_scale, 1e-15 * f_scale);
  EXPECT_NEAR(CalcMinimumIndentation(p),
              CalcJkrMinimumIndentation(p.reduced_modulus, p.effective_radius, p.work_of_adhesion), 1e-25);
  p.model = ContactModel::kHertz;
  EXPECT_EQ(CalcPullOffForce(p), 0.0);
  EXPECT_EQ(CalcMinimumIndentation(p), 0.0);
  p.model = ContactModel::kMaugisDugdale;
  const double lambda = CalcMaugisParameter(p);
  const double md = CalcPullOffForce(p);
  EXPECT_NEAR(md / f_scale, CalcMaugisDugdaleCriticalPoints(lambda).load_pull_off.load, 1e-12);
  EXPECT_LT(md, jkr);  // intermediate λ: between JKR (1.5) and DMT (2)
  EXPECT_GT(md, dmt);
  const double d_min = CalcMinimumIndentation(p);
  EXPECT_LT(d_min, 0.0);
  EXPECT_TRUE(CalcContact(p, 0.99 * d_min).in_contact);
  EXPECT_FALSE(CalcContact(p, 1.01 * d_min).in_contact);
  // Contact radius from load round-trips through the force law on the load-stable branch (relative 1e-9: the
  // Maugis inversions converge to 1e-15 in ln s).
  for (ContactModel model : kAllModels) {
    p.model = model;
    const ContactSolution<double> s = CalcContact(p, 1e-9);
    EXPECT_NEAR(CalcContactRadiusFromLoad(p, s.force), s.contact_radius, 1e-9 * s.contact_radius)
        << ContactModelName(model);
  }
}

TEST(ContactModelTest, RegimeRecommendation) {
  ContactParams p = MakeContactParams(TipOnParticle(), ContactModel::kDmt);
  EXPECT_EQ(RecommendAdhesionRegime(p), AdhesionRegime::kMaugisDugdale);
  ContactPair si_si;
  si_si.body2 = si_si.body1;
  si_si.work_of_adhesion = 0.05;
  si_si.equilibrium_separation = 0.3e-9;
  EXPECT_EQ(RecommendAdhesionRegime(MakeContactParams(si_si, ContactModel::kDmt)), AdhesionRegime::kDmt);
  EXPECT_NEAR(CalcTaborParameter(p) * MaugisPerTaborFactor(), CalcMaugisParameter(p), 1e-15);
}

// Approach from outside, retraction into the adhesive neck, separation below δ_min, and no re-formation until δ >= 0.
TEST(ContactModelTest, ContactBranchHysteresis) {
  const double d_min = -0.4e-9;
  ContactBranchState state;
  EXPECT_FALSE(UpdateContactBranch(d_min, -0.1e-9, &state));  // approaching, not yet touching
  EXPECT_TRUE(UpdateContactBranch(d_min, 0.0, &state));       // snap-in at δ = 0
  EXPECT_TRUE(UpdateContactBranch(d_min, -0.3e-9, &state));   // retracting on the neck
  EXPECT_FALSE(UpdateContactBranch(d_min, -0.41e-9, &state)); // separated
  EXPECT_FALSE(UpdateContactBranch(d_min, -0.3e-9, &state));  // approaching again: still apart
}

// k_lat = 8G*a (closed form).
TEST(ContactModelTest, LateralContactStiffness) {
  const ContactParams p;
  EXPECT_NEAR(CalcLateralContactStiffness(p, 1e-9), 8 * p.effective_shear_modulus * 1e-9, 1e-15);
  using Jet = ceres::Jet<double, 1>;
  EXPECT_NEAR(CalcLateralContactStiffness(p, Jet(1e-9, 0)).v[0], 8 * p.effective_shear_modulus, 1e-3);
}

std::string MessageOf(const ContactParams& p) {
  try {
    p.ValidateOrThrow();
  } catch (const common::ValidationError& error) {
    return error.what();
  }
  return "no error";
}

TEST(ContactModelTest, ValidationMessages) {
  ContactParams p;
  EXPECT_EQ(MessageOf(p), "no error");
  p.effective_radius = -20e-9;
  EXPECT_EQ(MessageOf(p), "contact.effective_radius (-20 nm) must be > 0");
  p = ContactParams{};
  p.reduced_modulus = -52.3e9;
  EXPECT_EQ(MessageOf(p), "contact.reduced_modulus (-52.3 GPa) must be > 0");
  p = ContactParams{};
  p.work_of_adhesion = -0.05;
  EXPECT_EQ(MessageOf(p), "contact.work_of_adhesion (-0.05 J/m²) must be >= 0");
  p = ContactParams{};
  p.model = ContactModel::kMaugisDugdale;
  p.work_of_adhesion = 0.0;
  EXPECT_EQ(MessageOf(p), "contact.work_of_adhesion (0 J/m²) must be > 0");
  p.work_of_adhesion = 0.05;
  p.equilibrium_separation = 1e-6;
  const std::string message = MessageOf(p);
  EXPECT_EQ(message.rfind("contact.equilibrium_separation (1 µm) must be such that the Maugis parameter λ (", 0), 0u)
      << message;
  EXPECT_NE(message.find("is in [0.001, 1000] for the maugis_dugdale model"), std::string::npos) << message;
}

}  // namespace
}  // namespace nanoteleop::contact
