#include "nanophysics/van_der_waals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/validation.h"
#include "tests/nanophysics/force_law_checks.h"

namespace nanoteleop::nanophysics {
namespace {

using testing::ValidationMessage;
using testing::ExpectForceIsMinusEnergyDerivative;
using testing::ExpectGradientMatchesCentralDifference;
using testing::ExpectJetMatchesDouble;
using testing::Jet1;

constexpr double kNm = 1e-9;
constexpr double kNn = 1e-9;

VanDerWaalsParams Params(VanDerWaalsGeometry geometry) {
  VanDerWaalsParams p;
  p.geometry = geometry;
  return p;
}

// docs/models.md §2.1 "Example forces", sphere–plane, R = 20 nm, printed to 3 significant digits (2 for 6.0 and
// 0.025/0.060 etc.): each tolerance is half a unit of the last printed digit.
struct TableEntry {
  double hamaker;
  double gap_nm;
  double magnitude_nn;
  double half_unit_nn;
};

TEST(VanDerWaalsTest, ReproducesExampleForceTableOfModelsSection21) {
  const std::vector<TableEntry> table = {
      {6.5e-20, 0.165, 7.96, 0.005},  {6.5e-20, 0.3, 2.41, 0.005},    {6.5e-20, 0.5, 0.867, 0.0005},
      {6.5e-20, 1.0, 0.217, 0.0005},  {6.5e-20, 2.0, 0.054, 0.0005},  {6.5e-20, 5.0, 0.0087, 0.00005},
      {1.9e-19, 0.165, 23.3, 0.05},   {1.9e-19, 0.3, 7.04, 0.005},    {1.9e-19, 0.5, 2.53, 0.005},
      {1.9e-19, 1.0, 0.633, 0.0005},  {1.9e-19, 2.0, 0.158, 0.0005},  {1.9e-19, 5.0, 0.025, 0.0005},
      {4.5e-19, 0.165, 55.1, 0.05},   {4.5e-19, 0.3, 16.7, 0.05},     {4.5e-19, 0.5, 6.0, 0.05},
      {4.5e-19, 1.0, 1.50, 0.005},    {4.5e-19, 2.0, 0.375, 0.0005},  {4.5e-19, 5.0, 0.060, 0.0005},
  };
  for (const TableEntry& row : table) {
    VanDerWaalsParams p = Params(VanDerWaalsGeometry::kSpherePlane);
    p.hamaker_constant = row.hamaker;
    const auto f = CalcVanDerWaalsForce(p, row.gap_nm * kNm);
    EXPECT_LT(f.force, 0.0);
    EXPECT_NEAR(-f.force / kNn, row.magnitude_nn, row.half_unit_nn) << "A " << row.hamaker << " D " << row.gap_nm;
  }
}

TEST(VanDerWaalsTest, V1DerjaguinAndExactSpherePlane) {
  // V1: A = 6.5e-20 J, R = 20 nm, D = 1 nm → 0.217 nN (Derjaguin), 0.206 nN (exact); printed digits ±0.0005 nN.
  const auto derjaguin = CalcVanDerWaalsForce(Params(VanDerWaalsGeometry::kSpherePlane), 1.0 * kNm);
  const auto exact = CalcVanDerWaalsForce(Params(VanDerWaalsGeometry::kSpherePlaneExact), 1.0 * kNm);
  EXPECT_NEAR(derjaguin.force / kNn, -0.217, 0.0005);
  EXPECT_NEAR(exact.force / kNn, -0.206, 0.0005);
}

TEST(VanDerWaalsTest, ExactAndDerjaguinAgreeWithinFivePercentUpToOneNanometre) {
  // docs/models.md §2.1: "approximate vs exact formula agree within 5% for D ≤ 1 nm" (R = 20 nm); beyond, they part.
  for (double gap_nm : {0.165, 0.3, 0.5, 1.0}) {
    const double a = CalcVanDerWaalsForce(Params(VanDerWaalsGeometry::kSpherePlane), gap_nm * kNm).force;
    const double e = CalcVanDerWaalsForce(Params(VanDerWaalsGeometry::kSpherePlaneExact), gap_nm * kNm).force;
    EXPECT_LT(std::abs(e / a - 1.0), 0.05) << gap_nm;
    EXPECT_LT(std::abs(e), std::abs(a));  // the exact form is always the weaker one
  }
  const double a = CalcVanDerWaalsForce(Params(VanDerWaalsGeometry::kSpherePlane), 5.0 * kNm).force;
  const double e = CalcVanDerWaalsForce(Params(VanDerWaalsGeometry::kSpherePlaneExact), 5.0 * kNm).force;
  EXPECT_GT(std::abs(e / a - 1.0), 0.05);
}

TEST(VanDerWaalsTest, ClosedFormPointValuesOfOtherGeometries) {
  // Literals computed by hand from the header equations, to 6–7 digits; tolerance 1e-6 relative (their digits).
  VanDerWaalsParams ss = Params(VanDerWaalsGeometry::kSphereSphere);
  ss.tip_radius = 20 * kNm;
  ss.second_radius = 50 * kNm;
  EXPECT_NEAR(CalcVanDerWaalsForce(ss, 1.0 * kNm).force, -1.547619e-10, 1e-6 * 1.547619e-10);

  // Two spheres of 40 nm = a 20 nm sphere on a plane (Derjaguin reduced radius).
  ss.tip_radius = ss.second_radius = 40 * kNm;
  EXPECT_DOUBLE_EQ(CalcVanDerWaalsForce(ss, 1.0 * kNm).force,
                   CalcVanDerWaalsForce(Params(VanDerWaalsGeometry::kSpherePlane), 1.0 * kNm).force);

  VanDerWaalsParams cyl = Params(VanDerWaalsGeometry::kCylinderPlane);
  cyl.tip_radius = 10 * kNm;
  cyl.cylinder_length = 100 * kNm;
  EXPECT_NEAR(CalcVanDerWaalsForce(cyl, 1.0 * kNm).force, -1.816805e-9, 1e-6 * 1.816805e-9);

  VanDerWaalsParams cone = Params(VanDerWaalsGeometry::kConePlane);  // θ = 20° by default
  EXPECT_NEAR(CalcVanDerWaalsForce(cone, 1.0 * kNm).force, -1.435139e-12, 1e-6 * 1.435139e-12);

  // Plane–plane pressure at 1 nm: −A/(6πD³) = −3.448357 MPa.
  const auto p = CalcPlanePlaneVanDerWaalsPressure(6.5e-20, 1.0 * kNm);
  EXPECT_NEAR(p.force, -3.448357e6, 1e-6 * 3.448357e6);
}

TEST(VanDerWaalsTest, GregoryRetardationFactors) {
  // At D = λ/14 (sD = 1): W is halved and F = −(AR/6D²)·(1 + 2)/(1 + 1)² = 3/4 of the non-retarded force;
  // exact ratios of small integers, so only rounding (4 ulps) separates them.
  VanDerWaalsParams p = Params(VanDerWaalsGeometry::kSpherePlane);
  p.retarded = true;
  const double gap = p.retardation_wavelength / 14.0;
  const VanDerWaalsParams plain = Params(VanDerWaalsGeometry::kSpherePlane);
  EXPECT_NEAR(CalcVanDerWaalsForce(p, gap).force / CalcVanDerWaalsForce(plain, gap).force, 0.75, 1e-15);
  EXPECT_NEAR(CalcVanDerWaalsEnergy(p, gap) / CalcVanDerWaalsEnergy(plain, gap), 0.5, 1e-15);
  // Algebra: F_ret/F = (1 + 2x)/(1 + x)² = 1 − x²/(1 + x)² with x = 14D/λ, so the force correction is second
  // order. At D = 0.165 nm: x = 0.0231, correction 5.098e-4 (printed to 4 digits → ±5e-8).
  const double near_ratio = CalcVanDerWaalsForce(p, 0.165 * kNm).force / CalcVanDerWaalsForce(plain, 0.165 * kNm).force;
  EXPECT_NEAR(1.0 - near_ratio, 5.098e-4, 5e-8);
}

TEST(VanDerWaalsTest, GradientsMatchCentralDifferences) {
  std::vector<VanDerWaalsParams> all;
  for (auto g : {VanDerWaalsGeometry::kSpherePlane, VanDerWaalsGeometry::kSpherePlaneExact,
                 VanDerWaalsGeometry::kSphereSphere, VanDerWaalsGeometry::kCylinderPlane,
                 VanDerWaalsGeometry::kConePlane}) {
    all.push_back(Params(g));
  }
  VanDerWaalsParams retarded = Params(VanDerWaalsGeometry::kSpherePlane);
  retarded.retarded = true;
  all.push_back(retarded);
  for (const VanDerWaalsParams& p : all) {
    for (double gap_nm : {0.2, 0.5, 1.0, 3.0, 10.0, 50.0}) {
      SCOPED_TRACE(std::string(ToString(p.geometry)) + (p.retarded ? " retarded" : ""));
      ExpectGradientMatchesCentralDifference([&](double d) { return CalcVanDerWaalsForce(p, d); },
                                             gap_nm * kNm);
    }
  }
  // The plane–plane pressure law (not in the dispatcher).
  ExpectGradientMatchesCentralDifference([](double d) { return CalcPlanePlaneVanDerWaalsPressure(6.5e-20, d); },
                                         1.0 * kNm);
}

TEST(VanDerWaalsTest, JetEvaluationEqualsDoubleAndItsDerivativeIsTheGradient) {
  for (auto g : {VanDerWaalsGeometry::kSpherePlane, VanDerWaalsGeometry::kSpherePlaneExact,
                 VanDerWaalsGeometry::kSphereSphere, VanDerWaalsGeometry::kCylinderPlane,
                 VanDerWaalsGeometry::kConePlane}) {
    for (bool retarded : {false, true}) {
      VanDerWaalsParams p = Params(g);
      p.retarded = retarded && (g == VanDerWaalsGeometry::kSpherePlane || g == VanDerWaalsGeometry::kSphereSphere);
      SCOPED_TRACE(ToString(g));
      for (double gap_nm : {0.1, 0.3, 1.0, 7.0}) {  // 0.1 nm is in the clamped region
        ExpectJetMatchesDouble([&](auto d) { return CalcVanDerWaalsForce(p, d); }, gap_nm * kNm);
      }
    }
  }
  ExpectJetMatchesDouble(
      [](auto d) {
        using T = decltype(d);
        return CalcPlanePlaneVanDerWaalsPressure<T>(T(6.5e-20), d);
      },
      1.0 * kNm);
}

TEST(VanDerWaalsTest, JetThroughParametersGivesDerivativeWithRespectToHamakerAndRadius) {
  // F = −AR/(6D²) is linear in A and in R: ∂F/∂A = F/A, ∂F/∂R = F/R (exact up to rounding → 1e-15 relative).
  using Jet2 = ceres::Jet<double, 2>;
  const Jet2 A(6.5e-20, 0), R(20e-9, 1), D(1e-9);
  const auto f = CalcSpherePlaneVanDerWaals<Jet2>(A, R, D);
  EXPECT_NEAR(f.force.v[0], f.force.a / 6.5e-20, 1e-15 * std::abs(f.force.a / 6.5e-20));
  EXPECT_NEAR(f.force.v[1], f.force.a / 20e-9, 1e-15 * std::abs(f.force.a / 20e-9));
}

TEST(VanDerWaalsTest, ForceIsMinusEnergyDerivative) {
  for (auto g : {VanDerWaalsGeometry::kSpherePlane, VanDerWaalsGeometry::kSpherePlaneExact,
                 VanDerWaalsGeometry::kSphereSphere, VanDerWaalsGeometry::kCylinderPlane}) {
    for (bool retarded : {false, true}) {
      if (retarded && g != VanDerWaalsGeometry::kSpherePlane && g != VanDerWaalsGeometry::kSphereSphere) continue;
      VanDerWaalsParams p = Params(g);
      p.retarded = retarded;
      SCOPED_TRACE(ToString(g));
      for (double gap_nm : {0.1, 0.165, 0.5, 2.0, 10.0}) {  // includes the linear continuation below a0
        ExpectForceIsMinusEnergyDerivative([&](auto d) { return CalcVanDerWaalsEnergy(p, d); },
                                           [&](double d) { return CalcVanDerWaalsForce(p, d); }, gap_nm * kNm);
      }
    }
  }
  ExpectForceIsMinusEnergyDerivative(
      [](auto d) {
        using T = decltype(d);
        return CalcPlanePlaneVanDerWaalsEnergyPerArea<T>(T(6.5e-20), d);
      },
      [](double d) { return CalcPlanePlaneVanDerWaalsPressure(6.5e-20, d); }, 1.0 * kNm);
  EXPECT_FALSE(HasVanDerWaalsEnergy(VanDerWaalsGeometry::kConePlane));
  EXPECT_TRUE(std::isnan(CalcVanDerWaalsEnergy(Params(VanDerWaalsGeometry::kConePlane), 1e-9)));
}

TEST(VanDerWaalsTest, GapIsClampedAtTheCutoffWithZeroGradient) {
  const VanDerWaalsParams p = Params(VanDerWaalsGeometry::kSpherePlane);
  const auto at_a0 = CalcVanDerWaalsForce(p, p.cutoff_distance);
  EXPECT_GT(at_a0.gradient, 0.0);
  for (double gap : {0.1e-9, 0.0, -0.5e-9}) {
    const auto f = CalcVanDerWaalsForce(p, gap);
    EXPECT_EQ(f.force, at_a0.force);
    EXPECT_EQ(f.gradient, 0.0);
  }
  // A negative (repulsive across a medium) Hamaker constant flips the sign.
  VanDerWaalsParams repulsive = p;
  repulsive.hamaker_constant = -1e-21;
  EXPECT_NO_THROW(repulsive.ValidateOrThrow());
  EXPECT_GT(CalcVanDerWaalsForce(repulsive, 1e-9).force, 0.0);
}

TEST(VanDerWaalsTest, ValidationMessages) {
  EXPECT_EQ(ValidationMessage(VanDerWaalsParams{}), "no error");
  VanDerWaalsParams p;
  p.tip_radius = -20e-9;
  EXPECT_EQ(ValidationMessage(p), "van_der_waals.tip_radius (-20 nm) must be > 0");
  p = VanDerWaalsParams{};
  p.hamaker_constant = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ValidationMessage(p), "van_der_waals.hamaker_constant (inf J) must be finite");
  p = VanDerWaalsParams{};
  p.cutoff_distance = 0.0;
  EXPECT_EQ(ValidationMessage(p), "van_der_waals.cutoff_distance (0 m) must be > 0");
  p = Params(VanDerWaalsGeometry::kConePlane);
  p.cone_half_angle = common::kPi / 2.0;
  EXPECT_EQ(ValidationMessage(p), "van_der_waals.cone_half_angle (1.5708 rad) must be in (0 rad, 1.5708 rad)");
  p = Params(VanDerWaalsGeometry::kSphereSphere);
  p.second_radius = 0.0;
  EXPECT_EQ(ValidationMessage(p), "van_der_waals.second_radius (0 m) must be > 0");
  // second_radius is not checked when it is unused.
  p.geometry = VanDerWaalsGeometry::kSpherePlane;
  EXPECT_EQ(ValidationMessage(p), "no error");
  p = Params(VanDerWaalsGeometry::kSpherePlaneExact);
  p.retarded = true;
  EXPECT_EQ(ValidationMessage(p),
            "van_der_waals.retarded (1) must be false for geometry sphere_plane_exact (Gregory's retardation is "
            "for sphere_plane and sphere_sphere)");
}

TEST(VanDerWaalsTest, GeometryNamesRoundTrip) {
  for (auto g : {VanDerWaalsGeometry::kSpherePlane, VanDerWaalsGeometry::kSpherePlaneExact,
                 VanDerWaalsGeometry::kSphereSphere, VanDerWaalsGeometry::kCylinderPlane,
                 VanDerWaalsGeometry::kConePlane}) {
    EXPECT_EQ(ParseVanDerWaalsGeometry(ToString(g)), g);
  }
  try {
    ParseVanDerWaalsGeometry("sphere");
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(),
                 "van_der_waals.geometry (\"sphere\") must be one of sphere_plane, sphere_plane_exact, "
                 "sphere_sphere, cylinder_plane, cone_plane");
  }
}

}  // namespace
}  // namespace nanoteleop::nanophysics
