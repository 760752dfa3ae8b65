// Tests of identification/models_indentation.h: closed forms, limits and derivatives.
#include "identification/models_indentation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include <ceres/jet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/validation.h"
#include "contact/jkr.h"

namespace nanoteleop::identification {
namespace {

TEST(ModelsIndentationTest, NamesRoundTrip) {
  for (IndentationModel m : {IndentationModel::kHertzParaboloid, IndentationModel::kHertzCone,
                             IndentationModel::kHertzPyramid, IndentationModel::kHertzPyramid4,
                             IndentationModel::kSneddonSphere, IndentationModel::kDmt, IndentationModel::kJkr,
                             IndentationModel::kMaugisDugdale}) {
    EXPECT_EQ(ParseIndentationModel(ToString(m)), m);
  }
  EXPECT_THAT([] { ParseIndentationModel("hertz"); },
              ::testing::ThrowsMessage<common::ValidationError>(::testing::StrEq(
                  "fit.model (\"hertz\") must be one of hertz-paraboloid, hertz-cone, hertz-pyramid, "
                  "hertz-pyramid4, sneddon-sphere, dmt, jkr, maugis-dugdale")));
}

TEST(ModelsIndentationTest, ClosedForms) {
  const double e = 1e6 / 0.75, r = 1e-6, d = 100e-9, alpha = 0.5;
  // Closed forms re-evaluated: tolerance a few ulps.
  EXPECT_NEAR(CalcHertzParaboloidForce(e, r, d), 4.0 / 3.0 * e * std::sqrt(r) * std::pow(d, 1.5), 1e-15 * 1e-7);
  EXPECT_DOUBLE_EQ(CalcConicalForce(kConeCoefficient, e, alpha, d), 2.0 / common::kPi * e * std::tan(alpha) * d * d);
  EXPECT_EQ(CalcHertzParaboloidForce(e, r, -1e-9), 0.0);
  EXPECT_EQ(CalcSneddonSphereForce(e, r, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(CalcRigidIndenterReducedModulus(1e6, 0.5), 1e6 / 0.75);
}

TEST(ModelsIndentationTest, PyramidCoefficientsAgainstAreaEquivalentCone) {
  // A regular n-sided pyramid with face angle θ has inradius δ·tanθ and cross-section area n·tan(π/n)·(δ tanθ)².
  // The cone with the same area has tan α = √(n·tan(π/n)/π)·tanθ and force (2/π)·tan α. Bilodeau's four-sided
  // coefficient 0.7453 is 3.8 % above that; the three-sided 0.8887 is 8.5 % above it: the equivalent-area cone
  // underestimates pyramids (the boundary-element test below is the check of both coefficients).
  auto equivalent = [](int n) { return 2.0 / common::kPi * std::sqrt(n * std::tan(common::kPi / n) / common::kPi); };
  EXPECT_NEAR(equivalent(4), 0.7183, 1e-4);
  EXPECT_NEAR(equivalent(3), 0.8187, 1e-4);
  EXPECT_NEAR(kFourSidedPyramidCoefficient / equivalent(4), 1.0376, 1e-3);
  EXPECT_NEAR(kThreeSidedPyramidCoefficient / equivalent(3), 1.0855, 1e-3);
}

// Independent check of the conical and three-sided pyramidal coefficients: a boundary-element solution of the
// rigid frictionless punch on an elastic half-space (E* = 1, tan θ = 1, depth 1, so F equals the coefficient).
// Uniform pressure on square cells of side 0.1, displacement from the exact integral of the Boussinesq kernel over
// each cell (Love's rectangle formula), contact set by the active-set iteration p >= 0, gap >= 0. At this cell size
// the cone comes out 0.02 % below 2/π; refining to 0.033 moves the three-sided value by 0.1 % (0.8818 → 0.8826,
// header). Tolerance: 1 % for the pyramid (discretisation 0.1 % plus the 0.7 % by which 0.8887 exceeds the
// converged solution), 0.1 % for the cone.
double CalcPunchForceByBoundaryElements(const std::function<double(double, double)>& profile, double extent) {
  constexpr double kCell = 0.1;
  std::vector<double> x, y, h;
  for (double px = -extent; px <= extent + 1e-12; px += kCell) {
    for (double py = -extent; py <= extent + 1e-12; py += kCell) {
      const double depth = profile(px, py);
      if (depth < 1.0) {
        x.push_back(px);
        y.push_back(py);
        h.push_back(depth);
      }
    }
  }
  const auto n = static_cast<Eigen::Index>(x.size());
  // ∬ dA/r over [0, a]×[0, b] from the corner: a·asinh(b/a) + b·asinh(a/b); signed corners give any rectangle.
  const auto corner = [](double a, double b) {
    const double r = std::hypot(a, b);
    double value = 0.0;
    if (a != 0.0) value += a * std::log(std::abs(b + r));
    if (b != 0.0) value += b * std::log(std::abs(a + r));
    return value;
  };
  Eigen::MatrixXd influence(n, n);
  const double c = 0.5 * kCell;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const double dx = x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)];
      const double dy = y[static_cast<std::size_t>(i)] - y[static_cast<std::size_t>(j)];
      influence(i, j) = (corner(dx + c, dy + c) - corner(dx - c, dy + c) - corner(dx + c, dy - c) +
                         corner(dx - c, dy - c)) /
                        common::kPi;
    }
  }
  std::vector<bool> active(x.size(), true);
  Eigen::VectorXd pressure = Eigen::VectorXd::Zero(n);
  for (int iteration = 0; iteration < 100; ++iteration) {
    std::vector<Eigen::Index> index;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (active[static_cast<std::size_t>(i)]) index.push_back(i);
    }
    const auto m = static_cast<Eigen::Index>(index.size());
    Eigen::MatrixXd a(m, m);
    Eigen::VectorXd rhs(m);
    for (Eigen::Index r = 0; r < m; ++r) {
      rhs(r) = 1.0 - h[static_cast<std::size_t>(index[static_cast<std::size_t>(r)])];
      for (Eigen::Index k = 0; k < m; ++k) {
        a(r, k) = influence(index[static_cast<std::size_t>(r)], index[static_cast<std::size_t>(k)]);
      }
    }
    const Eigen::VectorXd solution = a.ldlt().solve(rhs);
    pressure.setZero();
    for (Eigen::Index r = 0; r < m; ++r) pressure(index[static_cast<std::size_t>(r)]) = solution(r);
    const Eigen::VectorXd gap = Eigen::Map<const Eigen::VectorXd>(h.data(), n) - Eigen::VectorXd::Ones(n) +
                                influence * pressure;
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (active[k] && pressure(i) < 0.0) {
        active[k] = false;
        changed = true;
      } else if (!active[k] && gap(i) < -1e-12) {
        active[k] = true;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return pressure.sum() * kCell * kCell;
}

TEST(ModelsIndentationTest, ConeAndPyramidsAgainstBoundaryElements) {
  const double cone = CalcPunchForceByBoundaryElements([](double x, double y) { return std::hypot(x, y); }, 1.05);
  EXPECT_NEAR(cone / kConeCoefficient, 1.0, 1e-3);
  const auto three_sided = [](double x, double y) {
    double h = -1e300;
    for (int k = 0; k < 3; ++k) {
      const double t = 2.0 * common::kPi * k / 3.0;
      h = std::max(h, x * std::cos(t) + y * std::sin(t));
    }
    return h;
  };
  const double pyramid = CalcPunchForceByBoundaryElements(three_sided, 2.05) / (cone / kConeCoefficient);
  EXPECT_NEAR(pyramid / kThreeSidedPyramidCoefficient, 1.0, 0.01);
  // Four-sided: height max(|x|, |y|) for tan θ = 1 (corners at √2). The solution is ≈ 0.738 (header), 1 % below
  // 0.7453 as the three-sided one is 0.7 % below 0.8887 — and 4 % above the 1/√2 also quoted, which this rules
  // out: tolerance 1.5 % (the 1 % plus discretisation).
  const auto four_sided = [](double x, double y) { return std::max(std::abs(x), std::abs(y)); };
  const double square = CalcPunchForceByBoundaryElements(four_sided, 1.45) / (cone / kConeCoefficient);
  std::printf("  boundary elements: cone %.5f (2/pi %.5f), three-sided %.5f, four-sided %.5f\n", cone,
              kConeCoefficient, pyramid, square);
  EXPECT_NEAR(square / kFourSidedPyramidCoefficient, 1.0, 0.015);
  EXPECT_GT(std::abs(square / (1.0 / std::sqrt(2.0)) - 1.0), 0.03);
}

TEST(ModelsIndentationTest, SneddonSphereLimitsAndStiffness) {
  const double e = 2e6, r = 500e-9;
  // δ ≪ R: Sneddon → Hertz; the relative difference is O(δ/R) (series: F_s/F_H − 1 ≈ −0.1·δ/R), so at δ/R = 1e-4
  // a 1e-4 tolerance is generous.
  for (double ratio : {1e-8, 1e-6, 1e-4}) {
    const double d = ratio * r;
    EXPECT_NEAR(CalcSneddonSphereForce(e, r, d) / CalcHertzParaboloidForce(e, r, d), 1.0, 1e-4) << ratio;
  }
  // δ(a) = (a/2) ln((R+a)/(R−a)) inverts.
  for (double d : {1e-9, 50e-9, 300e-9, 2e-6}) {
    const double a = CalcSneddonSphereContactRadius(r, d);
    EXPECT_NEAR(0.5 * a * std::log((r + a) / (r - a)), d, 1e-12 * d + 1e-24) << d;
    // dF/dδ = 2E*a (any axisymmetric indenter); central difference, h = 1e-6·δ: O(h²) truncation ≈ 1e-12.
    const double h = 1e-6 * d;
    const double slope = (CalcSneddonSphereForce(e, r, d + h) - CalcSneddonSphereForce(e, r, d - h)) / (2 * h);
    EXPECT_NEAR(slope / (2.0 * e * a), 1.0, 1e-7) << d;
    // Both closed-form branches (series below u = 0.1) agree with the textbook bracket.
    const double u = a / r;
    const double bracket = 0.5 * ((a * a + r * r) * std::log((r + a) / (r - a)) - 2 * a * r) / (r * r);
    EXPECT_NEAR(internal::SneddonSphereBracket(u), bracket, 1e-9 * bracket + 1e-18) << d;
  }
}

TEST(ModelsIndentationTest, SneddonJetDerivativesFollowImplicitFunction) {
  using Jet = ceres::Jet<double, 2>;
  const double e = 3e6, r = 200e-9, d = 80e-9;
  const Jet ej(e, 0), dj(d, 1);
  const Jet f = CalcSneddonSphereForce(ej, r, dj);
  const double a = CalcSneddonSphereContactRadius(r, d);
  EXPECT_NEAR(f.a, CalcSneddonSphereForce(e, r, d), 1e-15 * f.a);
  EXPECT_NEAR(f.v[0], f.a / e, 1e-12 * f.a / e);         // ∂F/∂E* = F/E*
  EXPECT_NEAR(f.v[1], 2.0 * e * a, 1e-9 * 2.0 * e * a);  // ∂F/∂δ = 2E*a
}

TEST(ModelsIndentationTest, AdhesiveModelsDelegateToContact) {
  IndenterGeometry g;
  g.tip_radius = 1e-6;
  const double e = 50e6, w = 0.05, d = 20e-9;
  EXPECT_DOUBLE_EQ(CalcIndentationForce(IndentationModel::kJkr, g, e, w, d),
                   contact::CalcJkrContact(e, 1e-6, w, d).force);
  EXPECT_DOUBLE_EQ(CalcIndentationForce(IndentationModel::kDmt, g, e, w, d),
                   CalcHertzParaboloidForce(e, 1e-6, d) - 2 * common::kPi * 1e-6 * w);
  // Maugis–Dugdale → DMT for λ → 0 and → JKR for λ → ∞ (full solution, contact/maugis_dugdale.h): the distance
  // to each limit shrinks as λ moves towards it, and is below 10 % at λ = 1e-3 / 1e3.
  const double e2 = 1e9, r2 = 50e-9, d2 = 2e-9;
  const double dmt = CalcIndentationForce(IndentationModel::kDmt, IndenterGeometry{r2}, e2, w, d2);
  const double jkr = CalcIndentationForce(IndentationModel::kJkr, IndenterGeometry{r2}, e2, w, d2);
  auto md = [&](double lambda) { return CalcMaugisDugdaleIndentationForce(e2, r2, w, lambda, d2); };
  EXPECT_LT(std::abs(md(1e-3) - dmt), std::abs(md(1e-2) - dmt));
  EXPECT_LT(std::abs(md(1e-3) - dmt), 0.1 * std::abs(dmt));
  EXPECT_LT(std::abs(md(1e3) - jkr), std::abs(md(1e2) - jkr));
  EXPECT_LT(std::abs(md(1e3) - jkr), 0.1 * std::abs(jkr));
}

// The stated depth limits (models_indentation.h) against what they claim, with parameters off the defaults
// (R = 350 nm, E* = 2.3 MPa): at δ/R = 0.1 the Hertz paraboloid's force is 1.0 % above the exact sphere's, computed
// by an independent bisection of the sphere's δ(a) = R·u·atanh u here (not the model's Newton solver); the
// sneddon-sphere limit is where a = R/2. Tolerances: 1e-3 absolute on the 1.01 ratio (the header quotes 1.0 %,
// the value is 1.0112 %); 1e-9 on a/R (bisection to 1e-15, the model's solver to rounding).
TEST(ModelsIndentationTest, DepthLimitsOfTheSphericalTipModels) {
  const double radius = 350e-9, reduced = 2.3e6;
  const auto bisect_u = [](double delta_over_r) {
    double lo = 0.0, hi = 1.0 - 1e-15;
    for (int i = 0; i < 200; ++i) (0.5 * (lo + hi) * std::atanh(0.5 * (lo + hi)) < delta_over_r ? lo : hi) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi);
  };
  const double paraboloid_limit = MaxValidIndentationOverRadius(IndentationModel::kHertzParaboloid).value();
  EXPECT_EQ(paraboloid_limit, 0.1);
  const double u = bisect_u(paraboloid_limit);
  const double sphere = reduced * radius * radius * ((1.0 + u * u) * std::atanh(u) - u);
  const double hertz = CalcHertzParaboloidForce(reduced, radius, paraboloid_limit * radius);
  EXPECT_NEAR(hertz / sphere, 1.010, 1e-3);
  for (IndentationModel m : {IndentationModel::kDmt, IndentationModel::kJkr, IndentationModel::kMaugisDugdale}) {
    EXPECT_EQ(MaxValidIndentationOverRadius(m), paraboloid_limit) << ToString(m);
    EXPECT_FALSE(IndentationValidityRule(m).empty());
  }
  const double sphere_limit = MaxValidIndentationOverRadius(IndentationModel::kSneddonSphere).value();
  EXPECT_NEAR(bisect_u(sphere_limit), 0.5, 1e-9);
  EXPECT_NEAR(CalcSneddonSphereContactRadius(radius, sphere_limit * radius) / radius, 0.5, 1e-9);
  for (IndentationModel m : {IndentationModel::kHertzCone, IndentationModel::kHertzPyramid,
                             IndentationModel::kHertzPyramid4}) {
    EXPECT_FALSE(MaxValidIndentationOverRadius(m).has_value()) << ToString(m);
    EXPECT_TRUE(IndentationValidityRule(m).empty());
  }
}

TEST(ModelsIndentationTest, GeometryValidation) {
  IndenterGeometry g;
  EXPECT_NO_THROW(g.ValidateOrThrow());
  g.tip_radius = -1.0;
  EXPECT_THROW(g.ValidateOrThrow(), common::ValidationError);
  g = IndenterGeometry{};
  g.half_angle = 2.0;
  EXPECT_THROW(g.ValidateOrThrow(), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::identification
