#include "nanophysics/tip_sample_interaction.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/validation.h"
#include "nanophysics/hamaker.h"
#include "tests/nanophysics/force_law_checks.h"

namespace nanoteleop::nanophysics {
namespace {

using testing::ValidationMessage;
using testing::ExpectGradientMatchesCentralDifference;
using testing::ExpectJetMatchesDouble;
using testing::Jet1;

constexpr double kNm = 1e-9;
constexpr double kNn = 1e-9;

TEST(DmtMTest, V3PullOff) {
  // V3: A = 6.5e-20, R = 20 nm, a0 = 0.165 nm → 7.96 nN = 2πRW, W = 0.0633 J/m²; snap-out deflection on
  // k = 0.1 N/m: 79.6 nm. Printed digits → ±0.005 nN, ±0.05 nm.
  const double pull_off = CalcDmtPullOffForce(6.5e-20, 20e-9, 0.165e-9);
  EXPECT_NEAR(pull_off / kNn, 7.96, 0.005);
  // AR/(6a0²) = 2πR·A/(12πa0²) identically (a few ulps → 1e-15 relative).
  EXPECT_NEAR(pull_off, 2.0 * common::kPi * 20e-9 * CalcWorkOfAdhesion(6.5e-20, 0.165e-9), 1e-15 * pull_off);
  EXPECT_NEAR(pull_off / 0.1 / kNm, 79.6, 0.05);
  // It is the adhesion maximum of the DMT-M law: the force at a0 and the minimum over a fine gap scan.
  double minimum = 0.0;
  for (int i = -200; i <= 2000; ++i) {
    const double gap = 0.165e-9 + i * 0.001e-9;
    minimum = std::min(minimum, CalcDmtMForce(6.5e-20, 20e-9, 52.3e9, 0.165e-9, gap).force);
  }
  EXPECT_NEAR(minimum, -pull_off, 1e-15 * pull_off);
}

TEST(DmtMTest, ClosedFormInContact) {
  // 0.1 nm indentation, E* = 52.3 GPa, R = 20 nm: (4/3)E*√R·δ^{3/2} = 9.861783 nN; minus the 7.958 nN adhesion.
  const double A = 6.5e-20, R = 20e-9, E = 52.3e9, a0 = 0.165e-9;
  const auto f = CalcDmtMForce(A, R, E, a0, a0 - 0.1e-9);
  EXPECT_NEAR(f.force, 9.861783e-9 - CalcDmtPullOffForce(A, R, a0), 1e-6 * 9.86e-9);  // 7 digits of the literal
  EXPECT_NEAR(f.gradient, -2.0 * E * std::sqrt(R) * std::sqrt(0.1e-9), 1e-15 * 2.0 * E * std::sqrt(R * 0.1e-9));
  // Continuous at a0 (both branches give −AR/(6a0²)).
  EXPECT_EQ(CalcDmtMForce(A, R, E, a0, a0).force, -CalcDmtPullOffForce(A, R, a0));
  EXPECT_NEAR(CalcDmtMForce(A, R, E, a0, a0 * (1 - 1e-12)).force, -CalcDmtPullOffForce(A, R, a0), 1e-11 * 8e-9);
}

TEST(DmtMTest, GradientsAndJets) {
  const double A = 6.5e-20, R = 20e-9, E = 52.3e9, a0 = 0.165e-9;
  auto law = [&](auto d) {
    using T = decltype(d);
    return CalcDmtMForce<T>(T(A), T(R), T(E), T(a0), d);
  };
  for (double gap_nm : {0.3, 1.0, 4.0}) {
    ExpectGradientMatchesCentralDifference(law, gap_nm * kNm);
    ExpectJetMatchesDouble(law, gap_nm * kNm);
  }
  // In contact, F ∝ x^{3/2} with x = a0 − d: relative truncation h²/(24x²); h = 1e-4·x gives 4e-10 < 1e-8.
  for (double x_nm : {0.02, 0.1, 0.5}) {
    const double gap = a0 - x_nm * kNm;
    ExpectGradientMatchesCentralDifference(law, gap, 1e-4 * x_nm * kNm);
    ExpectJetMatchesDouble(law, gap);
  }
}

TEST(LennardJonesTest, EquilibriumAndShape) {
  // σ = 0.34 nm → d_e ≈ 0.19 nm (docs/models.md §2.4, 2 digits → ±0.005 nm).
  const double sigma = 0.34e-9;
  const double d_e = CalcLennardJonesEquilibriumGap(sigma);
  EXPECT_NEAR(d_e / kNm, 0.19, 0.005);
  const double A = 6.5e-20, R = 20e-9;
  const auto at_equilibrium = CalcLennardJonesForce(A, R, sigma, d_e);
  const double attraction = CalcSpherePlaneVanDerWaals(A, R, d_e).force;
  // The two terms cancel to rounding: a few ulps of the attraction (1e-14 relative).
  EXPECT_NEAR(at_equilibrium.force, 0.0, 1e-14 * std::abs(attraction));
  EXPECT_LT(at_equilibrium.gradient, 0.0);  // stable wall: repulsion grows as the gap closes
  EXPECT_GT(CalcLennardJonesForce(A, R, sigma, 0.9 * d_e).force, 0.0);
  EXPECT_LT(CalcLennardJonesForce(A, R, sigma, 1.1 * d_e).force, 0.0);
  auto law = [&](auto d) {
    using T = decltype(d);
    return CalcLennardJonesForce<T>(T(A), T(R), T(sigma), d);
  };
  for (double gap_nm : {0.1, 0.19, 0.3, 1.0}) {
    ExpectGradientMatchesCentralDifference(law, gap_nm * kNm);
    // Near d_e the attraction and repulsion cancel: at 0.19 nm the sum is ~1/11 of each term, so a 1-ulp
    // difference (Jet's reciprocal division) in one term shows as ~11 ulps of the sum → allow 16.
    ExpectJetMatchesDouble(law, gap_nm * kNm, 16);
  }
  // Saturated below σ/10: finite and flat.
  const auto floor = CalcLennardJonesRepulsion(A, R, sigma, 0.1 * sigma);
  const auto below = CalcLennardJonesRepulsion(A, R, sigma, -1e-9);
  EXPECT_EQ(below.force, floor.force);
  EXPECT_EQ(below.gradient, 0.0);
  EXPECT_TRUE(std::isfinite(below.force));
}

TEST(DoubleLayerTest, DebyeLengthAndForce) {
  // 0.304 nm/√(I[M]): 1 mM → 9.61 nm, 0.1 M → 0.961 nm (3 digits, ±0.005 / ±0.0005 nm).
  EXPECT_NEAR(CalcDebyeLengthWater25C(1.0) / kNm, 9.61, 0.005);
  EXPECT_NEAR(CalcDebyeLengthWater25C(100.0) / kNm, 0.961, 0.0005);
  // The full expression at 25 °C, εr = 78.4 agrees with the 0.304 nm constant to its 3 digits (±0.0005 nm).
  EXPECT_NEAR(CalcDebyeLength(1000.0, 78.4, 298.15) / kNm, 0.304, 0.0005);
  // Force: R = 20 nm, σ_t = σ_s = −5 mC/m², λ = 9.61 nm, εr = 78.5, d = 0 → 8.687301e-11 N, repulsive.
  const auto f = CalcDoubleLayerForce(20e-9, -0.005, -0.005, 9.61e-9, 78.5, 0.0);
  EXPECT_NEAR(f.force, 8.687301e-11, 1e-6 * 8.687301e-11);  // 7 digits of the literal
  // Decays by e per Debye length (exp rounding, 1e-15).
  const auto g = CalcDoubleLayerForce(20e-9, -0.005, -0.005, 9.61e-9, 78.5, 9.61e-9);
  EXPECT_NEAR(g.force / f.force, std::exp(-1.0), 1e-15);
  // Opposite charges attract.
  EXPECT_LT(CalcDoubleLayerForce(20e-9, -0.005, 0.005, 9.61e-9, 78.5, 1e-9).force, 0.0);
  auto law = [](auto d) {
    using T = decltype(d);
    return CalcDoubleLayerForce<T>(T(20e-9), T(-0.005), T(-0.005), T(9.61e-9), T(78.5), d);
  };
  for (double gap_nm : {0.5, 5.0, 20.0}) {
    ExpectGradientMatchesCentralDifference(law, gap_nm * kNm);
    ExpectJetMatchesDouble(law, gap_nm * kNm);
  }
}

TEST(ViscousContactTest, OpposesMotionAndMatchesClosedForm) {
  // η = 100 Pa·s, R = 20 nm, a0 − d = 0.1 nm, ḋ = −1 mm/s (pressing in): F = η√(2e-18)·1e-3 = 1.414214e-10 N.
  const double eta = 100.0, R = 20e-9, a0 = 0.165e-9;
  const double gap = a0 - 0.1e-9;
  const auto in = CalcViscousContactForce(eta, R, a0, gap, -1e-3);
  EXPECT_NEAR(in.force, 1.414214e-10, 1e-6 * 1.414214e-10);  // 7 digits of √2
  EXPECT_GT(in.force, 0.0);                                   // opposes the approach
  EXPECT_LT(CalcViscousContactForce(eta, R, a0, gap, +1e-3).force, 0.0);  // opposes the retraction
  EXPECT_EQ(CalcViscousContactForce(eta, R, a0, a0 + 1e-10, -1e-3).force, 0.0);  // out of contact
  // F = −c·ḋ (exact: same product).
  EXPECT_NEAR(in.force, -CalcViscousContactDamping(eta, R, a0, gap) * -1e-3, 1e-15 * in.force);
  auto law = [&](auto d) {
    using T = decltype(d);
    return CalcViscousContactForce<T>(T(eta), T(R), T(a0), d, T(-1e-3));
  };
  // F ∝ √x: relative truncation of the gradient h²/(8x²)·… ≤ h²/(2x²); h = 1e-4·x gives 5e-9 < 1e-8.
  for (double x_nm : {0.01, 0.1}) {
    ExpectGradientMatchesCentralDifference(law, a0 - x_nm * kNm, 1e-4 * x_nm * kNm);
    ExpectJetMatchesDouble(law, a0 - x_nm * kNm);
  }
}

TipSampleInteractionParams AllTermsParams() {
  TipSampleInteractionParams p;
  p.electrostatic_enabled = true;
  p.double_layer_enabled = true;
  p.viscous_enabled = true;
  p.viscous.sample_viscosity = 100.0;
  return p;
}

TEST(TipSampleInteractionTest, DefaultIsDmtMPlusCapillary) {
  const TipSampleInteraction model{TipSampleInteractionParams{}};
  ASSERT_NE(model.capillary(), nullptr);
  const double a0 = 0.165e-9;
  for (double gap : {-0.1e-9, 0.05e-9, a0, 0.5e-9, 3e-9}) {
    const auto forces = model.CalcForces(false, gap, 0.0);
    const auto dmt = CalcDmtMForce(6.5e-20, 20e-9, 52.3e9, a0, gap);
    // Same law, different operation order: a few ulps of the larger of the two terms (1e-15 × 10 nN).
    EXPECT_NEAR(forces.Total().force, dmt.force, 1e-23) << gap;
    EXPECT_NEAR(forces.Total().gradient, dmt.gradient, 1e-15 * std::abs(dmt.gradient) + 1e-12) << gap;
    EXPECT_EQ(forces.capillary.force, 0.0);
    EXPECT_EQ(forces.electrostatic.force, 0.0);
    EXPECT_EQ(forces.double_layer.force, 0.0);
    EXPECT_EQ(forces.viscous.force, 0.0);
  }
  EXPECT_NEAR(model.van_der_waals_pull_off_force() / kNn, 7.96, 0.005);
}

TEST(TipSampleInteractionTest, TotalIsTheSumOfTheBreakdown) {
  const TipSampleInteraction model(AllTermsParams());
  const double gap = 0.1e-9;
  const auto f = model.CalcForces(true, gap, -1e-3);
  EXPECT_NE(f.repulsion.force, 0.0);
  EXPECT_LT(f.capillary.force, 0.0);
  EXPECT_LT(f.electrostatic.force, 0.0);
  EXPECT_GT(f.double_layer.force, 0.0);
  EXPECT_GT(f.viscous.force, 0.0);
  const double sum = f.van_der_waals.force + f.repulsion.force + f.capillary.force + f.electrostatic.force +
                     f.double_layer.force + f.viscous.force;
  EXPECT_NEAR(f.Total().force, sum, 1e-15 * 30e-9);  // same additions, at most reordered
  // Each term equals its standalone law (gap clamped where documented).
  EXPECT_EQ(f.van_der_waals.force, CalcVanDerWaalsForce(model.params().van_der_waals, gap).force);
  EXPECT_EQ(f.electrostatic.force, CalcElectrostaticForce(model.params().electrostatic, gap).force);
  EXPECT_EQ(f.capillary.force, model.capillary()->CalcForce(true, gap).force);
  const double a0 = 0.165e-9;
  const auto dl = CalcDoubleLayerForce(20e-9, -0.005, -0.005, 9.61e-9, 78.5, a0);  // clamped at a0
  EXPECT_NEAR(f.double_layer.force, dl.force, 1e-15 * dl.force);
  const auto visc = CalcViscousContactForce(100.0, 20e-9, a0, gap, -1e-3);
  EXPECT_NEAR(f.viscous.force, visc.force, 1e-15 * visc.force);
}

TEST(TipSampleInteractionTest, CompositeGradientsAndJets) {
  for (auto short_range : {ShortRangeModel::kNone, ShortRangeModel::kDmtM, ShortRangeModel::kLennardJones}) {
    TipSampleInteractionParams p = AllTermsParams();
    p.short_range = short_range;
    const TipSampleInteraction model(p);
    SCOPED_TRACE(ToString(short_range));
    for (bool neck : {false, true}) {
      auto law = [&](auto d) {
        using T = decltype(d);
        return model.CalcForces<T>(neck, d, T(-1e-3)).Total();
      };
      // Points away from the kinks at a0 (0.165 nm) and D_rup (2.277 nm); in contact the step is 1e-4 of the
      // indentation (see DmtMTest.GradientsAndJets for the bound).
      // The total is a sum of up to six terms of both signs (attraction, repulsion, double layer): a 1-ulp
      // difference in one term (Jet's reciprocal division) can be a few ulps of the sum → allow 4.
      for (double gap_nm : {0.3, 1.0, 3.0}) {
        ExpectGradientMatchesCentralDifference(law, gap_nm * kNm);
        ExpectJetMatchesDouble(law, gap_nm * kNm, 4);
      }
      // In contact (0.1 nm indentation): h = 1e-6·d keeps the LJ d^-8 truncation at 15·(1e-6)² and the DMT
      // x^{3/2} truncation at h²/(24x²) < 1e-12, both far below 1e-8.
      ExpectGradientMatchesCentralDifference(law, 0.065 * kNm, 1e-6 * 0.065 * kNm);
      ExpectJetMatchesDouble(law, 0.065 * kNm, 4);
    }
  }
}

TEST(TipSampleInteractionTest, NeckStateIsDrivenThroughTheModel) {
  const TipSampleInteraction model{TipSampleInteractionParams{}};
  CapillaryNeckState state;
  state = model.UpdateNeck(state, 1.5e-9, -1e-6);  // above g_f = 1.07 nm
  EXPECT_FALSE(state.formed);
  state = model.UpdateNeck(state, 1.0e-9, -1e-6);
  EXPECT_TRUE(state.formed);
  EXPECT_LT(model.CalcForces(state.formed, 1.5e-9, 0.0).capillary.force, 0.0);
  state = model.UpdateNeck(state, 2.3e-9, +1e-6);  // beyond D_rup = 2.277 nm
  EXPECT_FALSE(state.formed);
  TipSampleInteractionParams dry;
  dry.capillary_enabled = false;
  const TipSampleInteraction no_capillary(dry);
  EXPECT_EQ(no_capillary.capillary(), nullptr);
  EXPECT_FALSE(no_capillary.UpdateNeck(CapillaryNeckState{}, 0.0, 0.0).formed);
  EXPECT_EQ(no_capillary.CalcForces(true, 0.5e-9, 0.0).capillary.force, 0.0);
}

TEST(TipSampleInteractionTest, V21AmbientAdhesionOfASevenNanometreTip) {
  // V21: ~5 nN measured (and MD) for a ~7 nm tip at 25–53 % RH. Our defaults (vdW pull-off AR/(6a0²) = 2.79 nN
  // plus F0 = 4πRγcos20° = 5.95 nN → 8.7 nN) must be of the same order: within a factor 3 of 5 nN. This is an
  // order-of-magnitude check only (roughness, tip shape and water-film state are not modelled).
  TipSampleInteractionParams p;
  p.SetTipRadius(7e-9);
  const TipSampleInteraction model(p);
  const double adhesion = -model.CalcForces(true, p.van_der_waals.cutoff_distance, 0.0).Total().force;
  EXPECT_GT(adhesion, 5e-9 / 3.0);
  EXPECT_LT(adhesion, 5e-9 * 3.0);
  EXPECT_NEAR(adhesion / kNn, 8.74, 0.01);  // 2.785 + 5.951 nN, 3 digits
}

TEST(TipSampleInteractionTest, AdhesionWithCapillaryMatchesModelsSection8) {
  // docs/models.md §8: with θ = 20° the total adhesion ≈ 17.0 + 8.0 = 25 nN (2 digits → ±0.5 nN).
  const TipSampleInteraction model{TipSampleInteractionParams{}};
  const double adhesion = -model.CalcForces(true, 0.165e-9, 0.0).Total().force;
  EXPECT_NEAR(adhesion / kNn, 25.0, 0.5);
}

TEST(TipSampleInteractionTest, ValidationAndConsistency) {
  EXPECT_EQ(ValidationMessage(TipSampleInteractionParams{}), "no error");
  EXPECT_EQ(ValidationMessage(AllTermsParams()), "no error");
  TipSampleInteractionParams p;
  p.capillary.tip_radius = 10e-9;
  EXPECT_EQ(ValidationMessage(p),
            "tip_sample_interaction.capillary.tip_radius (10 nm) must be = van_der_waals.tip_radius (20 nm)");
  p.SetTipRadius(10e-9);
  EXPECT_EQ(ValidationMessage(p), "no error");
  p.capillary_enabled = false;
  p.capillary.tip_radius = 1.0;  // unused terms are not checked
  EXPECT_EQ(ValidationMessage(p), "no error");
  p = TipSampleInteractionParams{};
  p.electrostatic_enabled = true;
  p.electrostatic.cutoff_distance = 0.2e-9;
  EXPECT_EQ(ValidationMessage(p),
            "tip_sample_interaction.electrostatic.cutoff_distance (0.2 nm) must be = "
            "van_der_waals.cutoff_distance (0.165 nm)");
  p.SetContactDistance(0.2e-9);
  EXPECT_EQ(ValidationMessage(p), "no error");
  p = TipSampleInteractionParams{};
  p.reduced_modulus = 0.0;
  EXPECT_EQ(ValidationMessage(p), "tip_sample_interaction.reduced_modulus (0 Pa) must be > 0");
  p.short_range = ShortRangeModel::kNone;  // E* unused
  EXPECT_EQ(ValidationMessage(p), "no error");
  p = TipSampleInteractionParams{};
  p.van_der_waals.tip_radius = -20e-9;
  EXPECT_EQ(ValidationMessage(p), "van_der_waals.tip_radius (-20 nm) must be > 0");
  p = AllTermsParams();
  p.viscous.sample_viscosity = -1.0;
  EXPECT_EQ(ValidationMessage(p), "viscous_contact.sample_viscosity (-1 Pa*s) must be >= 0");
  p = AllTermsParams();
  p.double_layer.debye_length = 0.0;
  EXPECT_EQ(ValidationMessage(p), "double_layer.debye_length (0 m) must be > 0");
  EXPECT_THROW(TipSampleInteraction{p}, common::ValidationError);
  EXPECT_EQ(ParseShortRangeModel("lennard_jones"), ShortRangeModel::kLennardJones);
  EXPECT_THAT([] { ParseShortRangeModel("hertz"); },
              ::testing::ThrowsMessage<common::ValidationError>(::testing::StrEq(
                  "tip_sample_interaction.short_range (\"hertz\") must be one of none, dmt_m, lennard_jones")));
}

}  // namespace
}  // namespace nanoteleop::nanophysics
