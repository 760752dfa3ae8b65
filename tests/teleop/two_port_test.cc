#include "teleop/two_port.h"

#include <gtest/gtest.h>

#include "common/validation.h"
#include "scaling/scale_factors.h"

namespace nanoteleop::teleop {
namespace {

// V15 (docs/models.md §11) with the ESRF factors: Z_t = α_f·α_p·Z_e (×100), power ×α_f/α_p (×1e14).
TEST(TwoPort, V15ScaledIdealTransmitsScaledImpedanceAndPower) {
  const double alpha_p = 1e-6, alpha_f = 1e8;
  const HybridParameters h = IdealScaledTeleoperator(alpha_p, alpha_f);
  for (const double omega : {1.0, 10.0, 100.0, 1000.0}) {
    const Complex s(0.0, omega);
    for (const Complex z_e : {Complex(0.2) / s, Complex(40.0) / s + 1e-6, 1e-9 * s + 1e-5}) {
      const Complex z_t = TransmittedImpedance(h, z_e);
      // Closed form: a few ulps relative.
      EXPECT_NEAR(std::abs(z_t / (100.0 * z_e) - 1.0), 0.0, 1e-14);
      // Power: with v_s = −h21·v_m = α_p·v_m and F_h = h12·F_e = α_f·F_e, P_m/P_s = α_f/α_p.
      const Complex v_m = 1e-3;
      const Complex v_s = -h.h21 * v_m;
      const Complex f_e = z_e * v_s;
      const Complex f_h = h.h11 * v_m + h.h12 * f_e;
      // Complex power S = F·v* (its real part vanishes for a pure spring): S_m/S_s = α_f/α_p, a few ulps.
      EXPECT_NEAR(std::abs((f_h * std::conj(v_m)) / (f_e * std::conj(v_s)) / 1e14 - 1.0), 0.0, 1e-14);
    }
  }
  scaling::ScaleFactors scales;
  EXPECT_NEAR(scales.ImpedanceScale().z(), 100.0, 1e-12);
  EXPECT_NEAR(scales.PowerScale().z(), 1e14, 1.0);
}

TEST(TwoPort, TransparencyErrorDetectsAMismatch) {
  const std::vector<ImpedanceFunction> envs = {[](Complex s) { return 1.0 / s; }};
  const auto grid = LogFrequencyGrid(1.0, 100.0, 50);
  const auto ideal = [](Complex) { return IdealScaledTeleoperator(1e-6, 1e8); };
  EXPECT_LT(CalcTransparencyError(ideal, envs, 1e-6, 1e8, grid).max_error, 1e-14);
  // A 10 % force-scale error shows up as 10 %.
  const auto off = [](Complex) { return IdealScaledTeleoperator(1e-6, 1.1e8); };
  EXPECT_NEAR(CalcTransparencyError(off, envs, 1e-6, 1e8, grid).max_error, 0.1, 1e-12);
  EXPECT_THROW(LogFrequencyGrid(10.0, 1.0, 5), common::ValidationError);
}

TEST(TwoPort, LlewellynIdealIsMarginalWithEquality) {
  const auto grid = LogFrequencyGrid(0.1, 1e5, 200);
  const auto r = CheckLlewellyn([](Complex) { return IdealScaledTeleoperator(1e-6, 1e8); }, grid,
                                PoleCondition::kVerifiedByStructure);
  EXPECT_EQ(r.verdict, LlewellynVerdict::kMarginal);
  EXPECT_NEAR(r.min_margin, 0.0, 1e-15);  // η = α_f·α_p/|α_f·α_p| exactly 1
  // A pure damper added on both sides makes it strictly absolutely stable: η = 1 + 2·b·g/(α_f·α_p).
  const auto damped = CheckLlewellyn(
      [](Complex) {
        HybridParameters h = IdealScaledTeleoperator(1e-6, 1e8);
        h.h11 = 1.0;
        h.h22 = 1e-3;
        return h;
      },
      grid, PoleCondition::kVerifiedByStructure);
  EXPECT_EQ(damped.verdict, LlewellynVerdict::kAbsolutelyStable);
  EXPECT_NEAR(damped.min_margin, 2.0 * 1.0 * 1e-3 / 100.0, 1e-15);
  // A known RHP pole overrides the frequency test.
  EXPECT_EQ(CheckLlewellyn([](Complex) { return IdealScaledTeleoperator(1e-6, 1e8); }, grid, PoleCondition::kViolated)
                .verdict,
            LlewellynVerdict::kNotAbsolutelyStable);
}

}  // namespace
}  // namespace nanoteleop::teleop
