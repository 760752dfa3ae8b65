#include "nanophysics/hamaker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/validation.h"

namespace nanoteleop::nanophysics {
namespace {

constexpr double kNm = 1e-9;

TEST(HamakerTest, GeometricCombiningRuleReproducesRecommendedPairs) {
  // docs/models.md §2.1 "Recommended defaults", printed to 2 significant digits → ±0.05e-19 J.
  EXPECT_NEAR(CalcCombinedHamakerConstant(16.7e-20, 9.9e-20), 1.3e-19, 0.05e-19);  // Si3N4 tip / mica
  EXPECT_NEAR(CalcCombinedHamakerConstant(6.5e-20, 40e-20), 1.6e-19, 0.05e-19);    // oxidised Si tip / Au
  EXPECT_NEAR(CalcCombinedHamakerConstant(20e-20, 40e-20), 2.8e-19, 0.05e-19);     // bare Si tip / Au
  // Identical materials: A12 = A11 exactly up to sqrt rounding (1 ulp of A11·A11, ≤ 2 ulps here).
  EXPECT_NEAR(CalcCombinedHamakerConstant(6.5e-20, 6.5e-20), 6.5e-20, 4e-16 * 6.5e-20);
}

TEST(HamakerTest, AcrossMediumRuleHasTheRightSign) {
  // (√1 − √4)(√9 − √4) = (1 − 2)(3 − 2) = −1, in units of 1e-20 J: a medium between the two bodies repels.
  // Exact small integers; tolerance a few ulps of 1e-20 (sqrt and products) → 1e-35 J.
  EXPECT_NEAR(CalcHamakerAcrossMedium(1e-20, 9e-20, 4e-20), -1e-20, 1e-35);
  EXPECT_NEAR(CalcHamakerAcrossMedium(9e-20, 16e-20, 4e-20), 2e-20, 1e-35);  // (3 − 2)(4 − 2) = 2
  // No medium (vacuum, A33 = 0): the two-body rule.
  EXPECT_DOUBLE_EQ(CalcHamakerAcrossMedium(16.7e-20, 9.9e-20, 0.0), CalcCombinedHamakerConstant(16.7e-20, 9.9e-20));
  // A131 is a square: ≥ 0, and (3 − 2)² = 1.
  EXPECT_NEAR(CalcSymmetricHamakerAcrossMedium(9e-20, 4e-20), 1e-20, 1e-35);
  EXPECT_NEAR(CalcSymmetricHamakerAcrossMedium(4e-20, 9e-20), 1e-20, 1e-35);
}

TEST(HamakerTest, TaborWintertonReproducesTabulatedConstants) {
  // Water across vacuum: ε = 80, n = 1.333 → Walstra's 3.7e-20 J (docs/models.md §2.1 table, 2 digits → ±0.05e-20).
  TaborWintertonParams water;
  water.dielectric_constant_body = 80.0;
  water.refractive_index_body = 1.333;
  EXPECT_NEAR(CalcTaborWintertonHamaker(water), 3.7e-20, 0.05e-20);
  // Hydrocarbon (defaults ε = 2, n = 1.41) across vacuum: within the n-decane … n-hexadecane values 4.8–5.2e-20.
  const double hydrocarbon = CalcTaborWintertonHamaker(TaborWintertonParams{});
  EXPECT_GT(hydrocarbon, 4.8e-20);
  EXPECT_LT(hydrocarbon, 5.2e-20);
  // Hydrocarbon across water: within the n-pentane … n-hexadecane values 0.34–0.54e-20.
  TaborWintertonParams in_water;
  in_water.dielectric_constant_medium = 80.0;
  in_water.refractive_index_medium = 1.333;
  const double across_water = CalcTaborWintertonHamaker(in_water);
  EXPECT_GT(across_water, 0.34e-20);
  EXPECT_LT(across_water, 0.54e-20);
}

TEST(HamakerTest, WorkOfAdhesionAndSurfaceEnergyTable) {
  // docs/models.md §2.1 table (D0 = 0.165 nm), printed to 2–3 significant digits → half a unit of the last digit.
  struct Row {
    double hamaker, work, gamma, half_unit;
  };
  const std::vector<Row> table = {{3.7e-20, 0.036, 0.018, 0.0005},
                                  {6.5e-20, 0.063, 0.032, 0.0005},
                                  {1.0e-19, 0.097, 0.049, 0.0005},
                                  {1.9e-19, 0.185, 0.093, 0.0005},
                                  {4.5e-19, 0.438, 0.219, 0.0005}};
  for (const Row& row : table) {
    EXPECT_NEAR(CalcWorkOfAdhesion(row.hamaker), row.work, row.half_unit) << row.hamaker;
    EXPECT_NEAR(CalcSurfaceEnergyFromHamaker(row.hamaker), row.gamma, row.half_unit) << row.hamaker;
  }
  // V3: W = 0.0633 J/m² for A = 6.5e-20 J (4 digits → ±5e-5).
  EXPECT_NEAR(CalcWorkOfAdhesion(6.5e-20, 0.165e-9), 0.0633, 5e-5);
}

TEST(HamakerTest, JumpInTableOfModelsSection8) {
  // d_jtc printed with 2 decimals in nm (±0.005 nm); |F_jtc| = k·d_jtc/2 to its printed significant digits.
  struct Row {
    double hamaker, radius_nm, k, d_nm, force_nn, force_half_unit;
  };
  const std::vector<Row> table = {
      {6.5e-20, 10, 0.01, 2.79, 0.014, 0.0005}, {6.5e-20, 10, 0.1, 1.29, 0.065, 0.0005},
      {6.5e-20, 10, 1, 0.60, 0.30, 0.005},      {6.5e-20, 10, 10, 0.28, 1.39, 0.005},
      {6.5e-20, 10, 40, 0.18, 3.5, 0.05},       {6.5e-20, 20, 0.01, 3.51, 0.018, 0.0005},
      {6.5e-20, 20, 0.1, 1.63, 0.082, 0.0005},  {6.5e-20, 20, 1, 0.76, 0.38, 0.005},
      {6.5e-20, 20, 10, 0.35, 1.76, 0.005},     {6.5e-20, 20, 40, 0.22, 4.4, 0.05},
      {6.5e-20, 50, 0.01, 4.77, 0.024, 0.0005}, {6.5e-20, 50, 0.1, 2.21, 0.111, 0.0005},
      {6.5e-20, 50, 1, 1.03, 0.51, 0.005},      {6.5e-20, 50, 10, 0.48, 2.38, 0.005},
      {6.5e-20, 50, 40, 0.30, 6.0, 0.05},       {1.9e-19, 20, 0.01, 5.02, 0.025, 0.0005},
      {1.9e-19, 20, 0.1, 2.33, 0.117, 0.0005},  {1.9e-19, 20, 1, 1.08, 0.54, 0.005},
      {1.9e-19, 20, 10, 0.50, 2.51, 0.005},     {1.9e-19, 20, 40, 0.32, 6.3, 0.05},
  };
  for (const Row& row : table) {
    const double d = CalcJumpToContactGap(row.hamaker, row.radius_nm * kNm, row.k);
    EXPECT_NEAR(d / kNm, row.d_nm, 0.005) << row.hamaker << " " << row.radius_nm << " " << row.k;
    EXPECT_NEAR(row.k * d / 2.0 / 1e-9, row.force_nn, row.force_half_unit);
  }
  // V2: d_jtc = 1.630 nm (4 digits → ±5e-4 nm).
  EXPECT_NEAR(CalcJumpToContactGap(6.5e-20, 20e-9, 0.1) / kNm, 1.630, 5e-4);
}

TEST(HamakerTest, V22HamakerFromJumpInDeflectionRoundTrips) {
  // A → d_jtc → δ_jtc = −d_jtc/2 → A. cbrt then cube: a few ulps (≤ 8) → 2e-15 relative.
  for (double A : {3.7e-20, 6.5e-20, 1.9e-19, 4.5e-19}) {
    for (double k : {0.01, 0.2, 40.0}) {
      const double R = 20e-9;
      const double d = CalcJumpToContactGap(A, R, k);
      EXPECT_NEAR(CalcHamakerFromJumpInDeflection(k, -d / 2.0, R), A, 2e-15 * A);
      EXPECT_NEAR(CalcHamakerFromJumpInDeflection(k, d / 2.0, R), A, 2e-15 * A);  // sign of δ is irrelevant
    }
  }
  // V2's δ = −0.815 nm on k = 0.1 N/m, R = 20 nm gives back A = 6.5e-20 J to the 3 digits of δ
  // (relative error 3·(0.0005/0.815) ≈ 1.8e-3).
  EXPECT_NEAR(CalcHamakerFromJumpInDeflection(0.1, -0.815e-9, 20e-9), 6.5e-20, 1.8e-3 * 6.5e-20);
}

TEST(HamakerTest, V19GravityCrossoverIsAboutOneMillimetre) {
  const double radius = CalcGravityVanDerWaalsCrossoverRadius(1e-19, 0.4e-9, 2330.0);
  EXPECT_NEAR(radius, 1.0e-3, 0.05e-3);  // "R ≈ 1.0 mm", 2 digits
  // docs/models.md §1 ratio table: F_vdW/weight = (R_c/R)² → 1.1e4 at 10 µm, 1.1e6 at 1 µm (2 digits), ~1e10 at 20 nm
  // (order of magnitude: between 1e9 and 1e11).
  EXPECT_NEAR((radius / 10e-6) * (radius / 10e-6), 1.1e4, 0.05e4);
  EXPECT_NEAR((radius / 1e-6) * (radius / 1e-6), 1.1e6, 0.05e6);
  const double ratio_20nm = (radius / 20e-9) * (radius / 20e-9);
  EXPECT_GT(ratio_20nm, 1e9);
  EXPECT_LT(ratio_20nm, 1e11);
}

TEST(HamakerTest, BadArgumentsThrowValidationErrors) {
  try {
    CalcCombinedHamakerConstant(-1e-20, 1e-20);
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "hamaker_combining.a11 (-1e-20 J) must be >= 0");
  }
  try {
    CalcJumpToContactGap(6.5e-20, 20e-9, 0.0);
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "jump_in.lever_stiffness (0 N/m) must be > 0");
  }
  TaborWintertonParams bad;
  bad.absorption_frequency = -3e15;
  EXPECT_THROW(CalcTaborWintertonHamaker(bad), common::ValidationError);
  EXPECT_THROW(CalcWorkOfAdhesion(6.5e-20, 0.0), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::nanophysics
