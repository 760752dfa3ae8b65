#include "contact/effective_properties.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <string>

#include "common/validation.h"

namespace nanoteleop::contact {
namespace {

const ElasticMaterial kSi{169e9, 0.22};

// docs/models.md §3 "Reduced modulus E*, Si tip (169 GPa, ν = 0.22)" table; tolerance: half a unit of the printed
// digit.
TEST(EffectivePropertiesTest, ReducedModulusTableOfModelsMd) {
  struct Row {
    const char* name;
    ElasticMaterial sample;
    double printed_gpa;
    double half_unit_gpa;
  };
  // Si₃N₄ row matches 250 GPa/0.23 and Au matches 78 GPa/0.44 (the ends of the table's ranges).
  const Row rows[] = {{"Si", kSi, 88.8, 0.05},          {"SiO2", {72e9, 0.17}, 52.3, 0.05},
                      {"Si3N4", {250e9, 0.23}, 106, 0.5}, {"Au", {78e9, 0.44}, 62.6, 0.05},
                      {"mica", {60e9, 0.25}, 47.0, 0.05},  {"polystyrene", {3.4e9, 0.35}, 3.8, 0.05},
                      {"HOPG", {36e9, 0.24}, 31.4, 0.05}};
  for (const Row& row : rows) {
    EXPECT_NEAR(CalcReducedModulus(kSi, row.sample) / 1e9, row.printed_gpa, row.half_unit_gpa) << row.name;
  }
}

// Closed forms: a few ulps × the handful of operations.
TEST(EffectivePropertiesTest, ShearModuliClosedForms) {
  const ElasticMaterial m{72e9, 0.17};
  EXPECT_NEAR(CalcShearModulus(m.youngs_modulus, m.poisson_ratio), 72e9 / 2.34, 1e-14 * 72e9);
  // Identical bodies: 1/G* = 2(2 − ν)/G.
  const double g = CalcShearModulus(kSi.youngs_modulus, kSi.poisson_ratio);
  EXPECT_NEAR(CalcEffectiveShearModulus(kSi, kSi), g / (2.0 * (2.0 - 0.22)), 1e-14 * g);
  // Symmetric in the two bodies.
  EXPECT_NEAR(CalcEffectiveShearModulus(kSi, m), CalcEffectiveShearModulus(m, kSi), 1e-14 * g);
  EXPECT_NEAR(CalcReducedModulus(kSi, m), CalcReducedModulus(m, kSi), 1e-14 * 1e11);
}

TEST(EffectivePropertiesTest, EffectiveRadiusSphereSphereAndPlane) {
  EXPECT_EQ(CalcEffectiveRadius(20e-9, kPlane), 20e-9);  // tip on a flat
  EXPECT_EQ(CalcEffectiveRadius(kPlane, 14e-9), 14e-9);  // flat on a particle
  // Two equal 14 nm particles: R/2. Tip 20 nm on a 14 nm Au particle: 20·14/34 nm. Tolerance: a few ulps.
  EXPECT_NEAR(CalcEffectiveRadius(14e-9, 14e-9), 7e-9, 1e-24);
  EXPECT_NEAR(CalcEffectiveRadius(20e-9, 14e-9), 280e-9 / 34.0, 1e-24);
  EXPECT_NEAR(CalcEffectiveRadius(20e-9, 14e-9), CalcEffectiveRadius(14e-9, 20e-9), 1e-24);
  EXPECT_EQ(CalcEffectiveRadius(kPlane, kPlane), kPlane);
}

// Jet derivative of E* against the analytic ∂E*/∂E1 = E*²(1 − ν1²)/E1²; tolerance a few ulps (relative 1e-13).
TEST(EffectivePropertiesTest, JetDerivativeOfReducedModulus) {
  using Jet = ceres::Jet<double, 1>;
  const Jet e1(169e9, 0);
  const Jet e_star = CalcReducedModulus(e1, Jet(0.22), Jet(72e9), Jet(0.17));
  const double expected = CalcReducedModulus(kSi, {72e9, 0.17});
  EXPECT_NEAR(e_star.a, expected, 1e-13 * expected);
  const double analytic = expected * expected * (1 - 0.22 * 0.22) / (169e9 * 169e9);
  EXPECT_NEAR(e_star.v[0], analytic, 1e-12 * analytic);
}

std::string MessageOf(const auto& thing) {
  try {
    thing.ValidateOrThrow();
  } catch (const common::ValidationError& error) {
    return error.what();
  }
  return "no error";
}

TEST(EffectivePropertiesTest, ValidationMessages) {
  EXPECT_EQ(MessageOf(ElasticMaterial{-169e9, 0.22}), "material.youngs_modulus (-169 GPa) must be > 0");
  EXPECT_EQ(MessageOf(ElasticMaterial{169e9, 0.6}), "material.poisson_ratio (0.6) must be in (-1, 0.5]");
  EXPECT_EQ(MessageOf(ElasticMaterial{}), "no error");

  ContactPair pair;
  EXPECT_EQ(MessageOf(pair), "no error");
  pair.radius1 = -20e-9;
  EXPECT_EQ(MessageOf(pair), "contact_pair.radius1 (-20 nm) must be > 0");
  pair.radius1 = kPlane;
  EXPECT_EQ(MessageOf(pair),
            "contact_pair.radius2 (inf m) must be finite when radius1 is a plane (flat-on-flat has no Hertzian "
            "contact)");
  pair = ContactPair{};
  pair.body2.youngs_modulus = 0.0;
  EXPECT_EQ(MessageOf(pair), "contact_pair.body2.youngs_modulus (0 Pa) must be > 0");
  pair = ContactPair{};
  pair.work_of_adhesion = -0.1;
  EXPECT_EQ(MessageOf(pair), "contact_pair.work_of_adhesion (-0.1 J/m²) must be >= 0");
  pair = ContactPair{};
  pair.equilibrium_separation = 0.0;
  EXPECT_EQ(MessageOf(pair), "contact_pair.equilibrium_separation (0 m) must be > 0");
}

}  // namespace
}  // namespace nanoteleop::contact
