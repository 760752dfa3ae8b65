#include "nanophysics/electrostatic.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>
#include <string>

#include "common/validation.h"
#include "tests/nanophysics/force_law_checks.h"

namespace nanoteleop::nanophysics {
namespace {

using testing::ValidationMessage;
using testing::ExpectGradientMatchesCentralDifference;
using testing::ExpectJetMatchesDouble;

constexpr double kNm = 1e-9;
constexpr double kNn = 1e-9;

ElectrostaticParams Params(ElectrostaticGeometry geometry) {
  ElectrostaticParams p;
  p.geometry = geometry;
  return p;
}

TEST(ElectrostaticTest, V20AndModelsSection23Values) {
  // V20: R = 20 nm, V = 1 V, d = 1 nm → 0.556 nN (proximity form), Hudlet 0.530 nN; ±0.0005 nN (3 digits).
  const ElectrostaticParams proximity = Params(ElectrostaticGeometry::kSpherePlane);
  const ElectrostaticParams hudlet = Params(ElectrostaticGeometry::kSpherePlaneHudlet);
  EXPECT_NEAR(CalcElectrostaticForce(proximity, 1.0 * kNm).force / kNn, -0.556, 0.0005);
  EXPECT_NEAR(CalcElectrostaticForce(hudlet, 1.0 * kNm).force / kNn, -0.530, 0.0005);
  // docs/models.md §2.3: 0.11 nN at 5 nm (2 digits, ±0.005), 13.9 nN at 1 nm and 5 V (±0.05).
  EXPECT_NEAR(CalcElectrostaticForce(proximity, 5.0 * kNm).force / kNn, -0.11, 0.005);
  ElectrostaticParams five_volts = proximity;
  five_volts.bias_voltage = 5.0;
  EXPECT_NEAR(CalcElectrostaticForce(five_volts, 1.0 * kNm).force / kNn, -13.9, 0.05);
  // "For R = 50 nm, multiply by 2.5": the proximity form is linear in R (exact up to 2 ulps).
  ElectrostaticParams big = proximity;
  big.tip_radius = 50e-9;
  const double f20 = CalcElectrostaticForce(proximity, 1.0 * kNm).force;
  EXPECT_NEAR(CalcElectrostaticForce(big, 1.0 * kNm).force, 2.5 * f20, 1e-15 * std::abs(2.5 * f20));
}

TEST(ElectrostaticTest, OnlyTheVoltageDifferenceMattersAndTheForceAlwaysAttracts) {
  ElectrostaticParams shifted = Params(ElectrostaticGeometry::kSpherePlane);
  shifted.bias_voltage = 1.5;
  shifted.contact_potential = 0.5;
  EXPECT_EQ(CalcEffectiveVoltage(shifted), 1.0);
  EXPECT_EQ(CalcElectrostaticForce(shifted, 1e-9).force,
            CalcElectrostaticForce(Params(ElectrostaticGeometry::kSpherePlane), 1e-9).force);
  ElectrostaticParams negative = Params(ElectrostaticGeometry::kSpherePlane);
  negative.bias_voltage = -1.0;
  EXPECT_LT(CalcElectrostaticForce(negative, 1e-9).force, 0.0);
  ElectrostaticParams nulled = Params(ElectrostaticGeometry::kSpherePlane);
  nulled.contact_potential = nulled.bias_voltage;  // Kelvin-probe nulling: no force
  EXPECT_EQ(CalcElectrostaticForce(nulled, 1e-9).force, 0.0);
}

TEST(ElectrostaticTest, HudletLimits) {
  // The closed forms (no a0 clamp, which would hide the d ≪ R limit). R = 20 nm, V = 1 V, εr = 1.
  const double R = 20e-9;
  auto hudlet = [&](double d) { return CalcSpherePlaneHudletElectrostatic(1.0, R, 1.0, d).force; };
  auto proximity = [&](double d) { return CalcSpherePlaneElectrostatic(1.0, R, 1.0, d).force; };
  // d ≪ R: the ratio to the proximity form is R/(d + R): at d = 1e-4·R, 1/(1 + 1e-4) = 1 − 1e-4 + 1e-8.
  const double small = 1e-4 * R;
  EXPECT_NEAR(hudlet(small) / proximity(small), 1.0 - 1e-4, 2e-8);
  // d ≫ R: → −πε0R²V²/d², relative deviation d/(d + R) − 1 ≈ −1e-4 at d = 1e4·R.
  const double large = 1e4 * R;
  const double far_field = -common::kPi * common::kVacuumPermittivity * R * R / (large * large);
  EXPECT_NEAR(hudlet(large) / far_field, 1.0, 1.1e-4);
  // The dispatcher uses the same law above a0.
  EXPECT_EQ(CalcElectrostaticForce(Params(ElectrostaticGeometry::kSpherePlaneHudlet), 1e-9).force, hudlet(1e-9));
}

// The exact sphere–plane law against a separate high-accuracy solution: F = ½V²·dC/dd with the capacitance series
// C = 4πε0R·sinh α·Σ 1/sinh nα summed and differentiated numerically at 40 significant digits (mpmath 1.3,
// mp.dps = 40, mpmath.diff; printed to 17 digits), for R = 37 nm, V = 3 V − 0.5 V, ε0 of common/. The force series
// here is summed in double: round-off of ≲ 300 terms and of the recurrence, bounded by 1e-12 relative.
TEST(ElectrostaticTest, ExactSpherePlaneMatchesHighPrecisionCapacitanceDerivative) {
  ElectrostaticParams p = Params(ElectrostaticGeometry::kSpherePlaneExact);
  p.tip_radius = 37e-9;
  p.bias_voltage = 3.0;
  p.contact_potential = 0.5;
  p.ValidateOrThrow();
  struct Row {
    double gap, force, gradient;
  };
  const Row rows[] = {{0.4e-9, -1.5731520498957067e-8, 40.057622343607724},
                      {3e-9, -1.9121976744653157e-9, 0.69516798988388057},
                      {12e-9, -3.849024978073804e-10, 0.039896727279072099},
                      {60e-9, -3.9924108187118958e-11, 0.0010618985685019437},
                      {400e-9, -1.3593341650430619e-12, 6.499150661432211e-6}};
  for (const Row& row : rows) {
    const auto f = CalcElectrostaticForce(p, row.gap);
    EXPECT_NEAR(f.force, row.force, 1e-12 * std::abs(row.force)) << row.gap;
    EXPECT_NEAR(f.gradient, row.gradient, 1e-12 * row.gradient) << row.gap;
  }
}

// A second, separately written evaluation in long double: dC/dα = 4πε0R·Σ [cosh α·sinh nα − n·sinh α·cosh nα]/
// sinh² nα with every sinh/cosh from the library (no recurrence; α = 2·asinh√(d/2R)), F = ½V²·(dC/dα)/(R sinh α), summed until the
// terms fall below 1e-22 of the sum; and its gradient as a long-double central difference (h = 1e-6·d: O(h²)
// truncation ~1e-12, round-off 1e-19/1e-6). Over d/R from 1e-5 to 1e3 on R = 80 nm, V = 1.7 V, εr = 2.5:
// 1e-12 relative for the force, 1e-9 for the gradient.
TEST(ElectrostaticTest, ExactSpherePlaneMatchesLongDoubleCapacitanceSeries) {
  const long double R = 80e-9L, V = 1.7L, eps = 2.5L * static_cast<long double>(common::kVacuumPermittivity);
  const auto reference = [&](long double d) {
    const long double alpha = 2.0L * std::asinh(std::sqrt(d / (2.0L * R)));  // acosh(1 + d/R) without forming 1 + d/R
    long double sum = 0.0L;
    for (int n = 1; n < 10000000; ++n) {
      const long double sn = std::sinh(n * alpha), cn = std::cosh(n * alpha);
      const long double term = (std::cosh(alpha) * sn - n * std::sinh(alpha) * cn) / (sn * sn);
      sum += term;
      if (n > 2 && std::fabs(term) < 1e-22L * std::fabs(sum)) break;
    }
    return 0.5L * V * V * 4.0L * static_cast<long double>(common::kPi) * eps * R * sum / (R * std::sinh(alpha));
  };
  for (double u : {1e-5, 1e-3, 0.05, 0.2, 1.0, 7.0, 1e3}) {
    const double d = u * 80e-9;
    const auto f = CalcSpherePlaneExactElectrostatic(2.5, 80e-9, 1.7, d);
    const long double expected = reference(d), h = 1e-6L * d;
    const long double gradient = (reference(d + h) - reference(d - h)) / (2.0L * h);
    EXPECT_NEAR(f.force, static_cast<double>(expected), 1e-12 * std::fabs(static_cast<double>(expected))) << u;
    EXPECT_NEAR(f.gradient, static_cast<double>(gradient), 1e-9 * static_cast<double>(gradient)) << u;
  }
}

// Limits, R = 45 nm, V = 1 V. d ≪ R: → −πε0RV²/d with a first correction of order (d/R)·ln(R/d) (its coefficient
// is ≈ −0.39…−0.44 for d/R in 1e-4…1e-2), so |ratio − 1| ≤ (d/R)·ln(R/d) and the ratio is below 1. d ≫ R: the
// sphere's charge 4πε0RV·(1 + R/2D) and its image at 2D, D = d + R, give −πε0R²V²/d²·(1 − R/d + O((R/d)²)).
TEST(ElectrostaticTest, ExactSpherePlaneLimits) {
  const double R = 45e-9;
  const auto exact = [&](double d) { return CalcSpherePlaneExactElectrostatic(1.0, R, 1.0, d).force; };
  for (double u : {1e-4, 1e-3, 1e-2}) {
    const double ratio = exact(u * R) / CalcSpherePlaneElectrostatic(1.0, R, 1.0, u * R).force;
    EXPECT_LT(ratio, 1.0) << u;
    EXPECT_NEAR(ratio, 1.0, u * std::log(1.0 / u)) << u;
  }
  for (double u : {1e2, 1e3, 1e4}) {
    const double d = u * R;
    const double far_field = -common::kPi * common::kVacuumPermittivity * R * R / (d * d);
    EXPECT_NEAR(exact(d) / far_field, 1.0 - 1.0 / u, 1.0 / (u * u)) << u;
  }
}

// Issue 11 quotes the proximity law's excess over the exact series on a 55 nm tip: +24 % at 10 nm, +98 % at 50 nm,
// +368 % at 200 nm. It depends on d/R only, so on R = 30 nm at the same d/R it is the same to the printed digits
// (±0.5 %).
TEST(ElectrostaticTest, ProximityLawExcessOverTheExactSeries) {
  const double R = 30e-9;
  const std::pair<double, double> cases[] = {{10.0, 24.0}, {50.0, 98.0}, {200.0, 368.0}};
  for (const auto& [gap_on_55nm, excess_percent] : cases) {
    const double d = gap_on_55nm / 55.0 * R;
    const double excess = CalcSpherePlaneElectrostatic(1.0, R, 1.0, d).force /
                              CalcSpherePlaneExactElectrostatic(1.0, R, 1.0, d).force - 1.0;
    EXPECT_NEAR(100.0 * excess, excess_percent, 0.5) << gap_on_55nm;
  }
}

// The once-per-run warning: only for the proximity law, only beyond d = R/5, and it names the gap, R/5 and the
// proximity law's excess there (R = 25 nm, largest gap 40 nm: excess computed by the series, 166 %).
TEST(ElectrostaticTest, ProximityWarningBeyondAFifthOfTheRadius) {
  ElectrostaticParams p = Params(ElectrostaticGeometry::kSpherePlane);
  p.tip_radius = 25e-9;
  EXPECT_FALSE(CalcProximityElectrostaticWarning(p, 5e-9).has_value());  // exactly R/5
  const std::optional<std::string> warning = CalcProximityElectrostaticWarning(p, 40e-9);
  ASSERT_TRUE(warning.has_value());
  EXPECT_NE(warning->find("up to a gap of 40 nm, beyond R/5 = 5 nm for R = 25 nm"), std::string::npos) << *warning;
  const double excess = CalcSpherePlaneElectrostatic(1.0, 25e-9, 1.0, 40e-9).force /
                            CalcSpherePlaneExactElectrostatic(1.0, 25e-9, 1.0, 40e-9).force - 1.0;
  char expected[32];
  std::snprintf(expected, sizeof expected, "by %.0f %%", 100.0 * excess);
  EXPECT_NE(warning->find(expected), std::string::npos) << *warning;
  for (auto g : {ElectrostaticGeometry::kSpherePlaneHudlet, ElectrostaticGeometry::kSpherePlaneExact,
                 ElectrostaticGeometry::kParallelPlates}) {
    ElectrostaticParams other = p;
    other.geometry = g;
    EXPECT_FALSE(CalcProximityElectrostaticWarning(other, 40e-9).has_value()) << ToString(g);
  }
}

TEST(ElectrostaticTest, ParallelPlates) {
  // A_p = 1 µm², V = 1 V, d = 1 µm: ε0·A_p·V²/(2d²) = 4.4270939e-12 N (8 digits of ε0 → 1e-7 relative).
  ElectrostaticParams plates = Params(ElectrostaticGeometry::kParallelPlates);
  plates.plate_area = 1e-12;
  EXPECT_NEAR(CalcElectrostaticForce(plates, 1e-6).force, -4.4270939e-12, 1e-7 * 4.4270939e-12);
  // εr scales the force linearly (exact up to 2 ulps).
  ElectrostaticParams water = plates;
  water.relative_permittivity = 80.0;
  EXPECT_NEAR(CalcElectrostaticForce(water, 1e-6).force, 80.0 * CalcElectrostaticForce(plates, 1e-6).force,
              1e-15 * 80.0 * 4.43e-12);
}

TEST(ElectrostaticTest, GradientsJetsAndClamp) {
  for (auto g : {ElectrostaticGeometry::kSpherePlane, ElectrostaticGeometry::kSpherePlaneHudlet,
                 ElectrostaticGeometry::kParallelPlates, ElectrostaticGeometry::kSpherePlaneExact}) {
    const ElectrostaticParams p = Params(g);
    SCOPED_TRACE(ToString(g));
    for (double gap_nm : {0.2, 1.0, 5.0, 30.0}) {
      ExpectGradientMatchesCentralDifference([&](double d) { return CalcElectrostaticForce(p, d); }, gap_nm * kNm);
      ExpectJetMatchesDouble([&](auto d) { return CalcElectrostaticForce(p, d); }, gap_nm * kNm);
    }
    ExpectJetMatchesDouble([&](auto d) { return CalcElectrostaticForce(p, d); }, 0.05 * kNm);  // clamped
    const auto at_a0 = CalcElectrostaticForce(p, p.cutoff_distance);
    const auto inside = CalcElectrostaticForce(p, 0.0);
    EXPECT_EQ(inside.force, at_a0.force);
    EXPECT_EQ(inside.gradient, 0.0);
  }
}

TEST(ElectrostaticTest, ValidationMessages) {
  EXPECT_EQ(ValidationMessage(ElectrostaticParams{}), "no error");
  ElectrostaticParams p;
  p.relative_permittivity = 0.5;
  EXPECT_EQ(ValidationMessage(p), "electrostatic.relative_permittivity (0.5) must be >= 1");
  p = ElectrostaticParams{};
  p.tip_radius = -20e-9;
  EXPECT_EQ(ValidationMessage(p), "electrostatic.tip_radius (-20 nm) must be > 0");
  p = Params(ElectrostaticGeometry::kParallelPlates);
  p.plate_area = 0.0;
  EXPECT_EQ(ValidationMessage(p), "electrostatic.plate_area (0 m^2) must be > 0");
  p = ElectrostaticParams{};
  p.bias_voltage = std::nan("");
  EXPECT_EQ(ValidationMessage(p), "electrostatic.bias_voltage (nan V) must be finite");
  p = Params(ElectrostaticGeometry::kSpherePlaneExact);
  p.tip_radius = 2e-3;  // a0 = 0.165 nm is below 1e-7·R = 0.2 nm
  EXPECT_EQ(ValidationMessage(p), "electrostatic.cutoff_distance (0.165 nm) must be >= 1e-7·tip_radius (0.2 nm) for "
                                  "the sphere_plane_exact series to converge");
  EXPECT_EQ(ParseElectrostaticGeometry("sphere_plane_hudlet"), ElectrostaticGeometry::kSpherePlaneHudlet);
  EXPECT_EQ(ParseElectrostaticGeometry("sphere_plane_exact"), ElectrostaticGeometry::kSpherePlaneExact);
  EXPECT_THAT([] { ParseElectrostaticGeometry("cone"); },
              ::testing::ThrowsMessage<common::ValidationError>(::testing::StrEq(
                  "electrostatic.geometry (\"cone\") must be one of sphere_plane, sphere_plane_hudlet, "
                  "parallel_plates, sphere_plane_exact")));
}

}  // namespace
}  // namespace nanoteleop::nanophysics
