#include "actuators/cantilever_beam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/physical_constants.h"
#include "common/validation.h"

namespace nanoteleop::actuators {
namespace {

using common::kPi;

CantileverBeamParams ContactLever() { return CantileverBeamParams{}; }  // 450 × 50 × 2 µm Si

CantileverBeamParams TappingLever() {
  CantileverBeamParams p;
  p.length = 125e-6;
  p.width = 30e-6;
  p.thickness = 4e-6;
  return p;
}

// V9 and V10 (docs/models.md §7, printed to 3 significant digits → half a unit of the last digit).
TEST(CantileverBeamTest, V9V10SpringConstantAndResonance) {
  EXPECT_NEAR(CalcNormalSpringConstant(ContactLever()), 0.185, 0.0005);
  EXPECT_NEAR(CalcFirstResonanceFrequency(ContactLever()) / 1e3, 13.6, 0.05);
  EXPECT_NEAR(CalcNormalSpringConstant(TappingLever()), 41.5, 0.05);
  EXPECT_NEAR(CalcFirstResonanceFrequency(TappingLever()) / 1e3, 352, 0.5);
}

// f0 = (1.8751²/(2π√12))·(t/L²)·√(E/ρ): the coefficient is 0.1615 to its printed digits and the frequency equals
// the beam formula to the accuracy of the eigenvalue root (relative 1e-13).
TEST(CantileverBeamTest, FirstModeCoefficient) {
  const double x = CalcFlexuralEigenvalue(1);
  const double coefficient = x * x / (2 * kPi * std::sqrt(12.0));
  EXPECT_NEAR(coefficient, 0.1615, 0.00005);
  const CantileverBeamParams p = ContactLever();
  const double f0 = coefficient * p.thickness / (p.length * p.length) * std::sqrt(p.youngs_modulus / p.density);
  EXPECT_NEAR(CalcFirstResonanceFrequency(p), f0, 1e-13 * f0);
}

// β_nL of the clamped–free beam (printed to 4 decimals), f_n = f0·(β_n/β_1)², and the large-n asymptote (n − ½)π.
TEST(CantileverBeamTest, HigherFlexuralModes) {
  const double printed[] = {1.8751, 4.6941, 7.8548, 10.9955};
  for (int n = 1; n <= 4; ++n) EXPECT_NEAR(CalcFlexuralEigenvalue(n), printed[n - 1], 0.00005) << n;
  EXPECT_NEAR(CalcFlexuralEigenvalue(10), 9.5 * kPi, 1e-6);  // deviation ~2e^{-x}: 1e-8
  const CantileverBeamParams p = ContactLever();
  const double b1 = CalcFlexuralEigenvalue(1);
  for (int n = 2; n <= 5; ++n) {
    const double bn = CalcFlexuralEigenvalue(n);
    EXPECT_NEAR(CalcFlexuralModeFrequency(p, n), CalcFirstResonanceFrequency(p) * (bn / b1) * (bn / b1),
                1e-12 * CalcFlexuralModeFrequency(p, n));
  }
  EXPECT_TRUE(std::isnan(CalcFlexuralEigenvalue(0)));
}

// m* = k/ω0² = 3/(β_1L)⁴·m_c = 0.2427·m_c (printed 4 digits). With a tip mass M the frequency equation gives,
// to first order, ω² → ω²(1 − 4M/m_c) (the first mode's modal mass at the tip is m_c/4), so
// m* ≈ 0.2427·m_c + (12/(β_1L)⁴)·M = 0.2427·m_c + 0.9707·M — not "+ M": the static k and the modal stiffness differ
// by the same 0.971 as the equipartition factor. Tolerance at M = 1e-3·m_c: the O(M/m_c) second-order term, 2e-3
// relative on the slope. For M ≫ m_c, m* → M + (33/140)·m_c (Rayleigh with the static shape, error O(m_c²/M)).
TEST(CantileverBeamTest, EffectiveMassAndTipMass) {
  CantileverBeamParams p = ContactLever();
  const double m_c = CalcBeamMass(p);
  EXPECT_NEAR(CalcEffectiveMass(p) / m_c, 0.2427, 0.00005);
  const double x = CalcFlexuralEigenvalue(1);
  EXPECT_NEAR(CalcEffectiveMass(p) / m_c, 3.0 / std::pow(x, 4), 1e-12);
  p.tip_mass = 1e-3 * m_c;
  const double slope = (CalcEffectiveMass(p) - 3.0 / std::pow(x, 4) * m_c) / p.tip_mass;
  EXPECT_NEAR(slope, 12.0 / std::pow(x, 4), 2e-3);
  EXPECT_NEAR(slope, 0.971, 0.0005);
  EXPECT_EQ(CalcNormalSpringConstant(p), CalcNormalSpringConstant(ContactLever()));  // k is static
  p.tip_mass = 1e3 * m_c;
  EXPECT_NEAR(CalcEffectiveMass(p), p.tip_mass + 33.0 / 140.0 * m_c, 1e-3 * m_c);
  EXPECT_LT(CalcFirstResonanceFrequency(p), CalcFirstResonanceFrequency(ContactLever()));
}

// Closed forms (relative 1e-14); reference scenario G = 65 GPa (ν = 0.3), tip height 15 µm.
TEST(CantileverBeamTest, TorsionalLateralAndInPlane) {
  const CantileverBeamParams p = ContactLever();
  const double g = CalcShearModulus(p);
  EXPECT_NEAR(g, 65e9, 0.05e9);
  const double k_phi = g * 50e-6 * 8e-18 / (3 * 450e-6);
  EXPECT_NEAR(CalcTorsionalStiffness(p), k_phi, 1e-14 * k_phi);
  const double h = 15e-6 + 1e-6;
  EXPECT_NEAR(CalcLateralSpringConstant(p), k_phi / (h * h), 1e-14 * k_phi / (h * h));
  const double k_y = 169e9 * 2e-6 * std::pow(50e-6, 3) / (4 * std::pow(450e-6, 3));
  EXPECT_NEAR(CalcInPlaneSpringConstant(p), k_y, 1e-14 * k_y);
  // In-plane/normal = (w/t)²: 625 for 50 × 2 µm.
  EXPECT_NEAR(CalcInPlaneSpringConstant(p) / CalcNormalSpringConstant(p), 625.0, 1e-11);
}

// §7 thermal-noise table (298 K) and V11, printed digits → half units.
TEST(CantileverBeamTest, ThermalNoiseTableAndV11) {
  struct Row {
    double k, x_nm, x_tol, f_pn, f_tol;
  };
  const Row rows[] = {{0.01, 0.64, 0.005, 6, 0.5},     {0.1, 0.20, 0.005, 20, 0.5},  {1, 0.064, 0.0005, 64, 0.5},
                      {10, 0.020, 0.0005, 203, 0.5}, {40, 0.010, 0.0005, 406, 0.5}};
  for (const Row& row : rows) {
    EXPECT_NEAR(CalcThermalRmsDeflection(row.k, 298.0) * 1e9, row.x_nm, row.x_tol) << row.k;
    EXPECT_NEAR(CalcThermalRmsForce(row.k, 298.0) * 1e12, row.f_pn, row.f_tol) << row.k;
  }
  EXPECT_NEAR(CalcThermalRmsDeflection(0.1, 298.0) * 1e9, 0.203, 0.0005);  // V11
}

// Force-noise examples of §7: k = 0.1 N/m, f0 = 13 kHz, Q = 50 → 20 fN/√Hz (0.6 pN in 1 kHz); Q = 2 → 100 fN/√Hz.
TEST(CantileverBeamTest, ForceNoiseDensity) {
  const double s = CalcThermalForceNoiseDensity(0.1, 13e3, 50, 298.0);
  EXPECT_NEAR(s * 1e15, 20, 0.5);
  EXPECT_NEAR(s * std::sqrt(1e3) * 1e12, 0.6, 0.05);
  EXPECT_NEAR(CalcThermalForceNoiseDensity(0.1, 13e3, 2, 298.0) * 1e15, 100, 0.5);
}

// k = χ·k_BT/⟨z²⟩ inverts the rms deflection for χ = 1, and the published factors are carried exactly.
TEST(CantileverBeamTest, ThermalCalibration) {
  const double z = CalcThermalRmsDeflection(0.2, 298.0);
  EXPECT_NEAR(CalcThermalSpringConstant(z * z, 298.0, kAllModesEquipartitionFactor), 0.2, 1e-15);
  EXPECT_NEAR(CalcThermalSpringConstant(z * z, 298.0, kFirstModeEquipartitionFactor), 0.971 * 0.2, 1e-15);
  EXPECT_NEAR(CalcThermalSpringConstant(z * z, 298.0, kObdFirstModeEquipartitionFactor), 0.817 * 0.2, 1e-15);
}

std::string MessageOf(const CantileverBeamParams& p) {
  try {
    p.ValidateOrThrow();
  } catch (const common::ValidationError& error) {
    return error.what();
  }
  return "no error";
}

TEST(CantileverBeamTest, ValidationMessages) {
  EXPECT_EQ(MessageOf(ContactLever()), "no error");
  CantileverBeamParams p = ContactLever();
  p.length = -450e-6;
  EXPECT_EQ(MessageOf(p), "cantilever.length (-450 µm) must be > 0");
  p = ContactLever();
  p.thickness = 0.0;
  EXPECT_EQ(MessageOf(p), "cantilever.thickness (0 m) must be > 0");
  p = ContactLever();
  p.poisson_ratio = 0.7;
  EXPECT_EQ(MessageOf(p), "cantilever.poisson_ratio (0.7) must be in (-1, 0.5]");
  p = ContactLever();
  p.density = -2330;
  EXPECT_EQ(MessageOf(p), "cantilever.density (-2330 kg/m³) must be > 0");
  p = ContactLever();
  p.tip_mass = -1e-12;
  EXPECT_EQ(MessageOf(p), "cantilever.tip_mass (-1e-12 kg) must be >= 0");
}

}  // namespace
}  // namespace nanoteleop::actuators
