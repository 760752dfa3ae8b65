#include "scaling/scaling_design.h"

#include <gtest/gtest.h>

#include "common/validation.h"

namespace nanoteleop::scaling {
namespace {

// docs/models.md §9.5 worked numbers. Inputs are decimal; outputs are products/quotients of a few decimals, so the
// relative tolerance is a few ulps (1e-12 leaves ample room).
constexpr double kRel = 1e-12;

TEST(ScalingDesignTest, ReferenceScenarioGivesTheSection95Numbers) {
  ScalingDesignInputs in;  // §12 device, k_c = 0.2 N/m, 25 nN pull-off
  in.thermal_noise_force_rms = 20e-12;
  const ScalingDesign d = ProposeScaleFactors(in);
  // α_p: resolution bound 0.1 nm / 55 µm = 1.82e-6 → 1e-6 (piezo bound 10 µm / 70 mm = 1.43e-4).
  EXPECT_NEAR(d.max_alpha_p_resolution, 0.1e-9 / 55e-6, kRel * 1e-6);
  EXPECT_NEAR(d.max_alpha_p_range, 10e-6 / 0.07, kRel * 1e-4);
  EXPECT_EQ(d.position_binding, PositionScaleConstraint::kTipResolution);
  EXPECT_NEAR(d.slave_meters_per_master_meter, 1e-6, kRel * 1e-6);
  // α_f: peak force 3 N / 25 nN = 1.2e8 binds (noise 0.02/20e-12 = 1e9; stiffness 1000/(1e-6·0.2) = 5e9) → 1e8.
  EXPECT_NEAR(d.max_alpha_f_force, 1.2e8, kRel * 1e8);
  EXPECT_NEAR(d.max_alpha_f_noise, 1e9, kRel * 1e9);
  EXPECT_NEAR(d.max_alpha_f_stiffness, 5e9, kRel * 5e9);
  EXPECT_EQ(d.force_binding, ForceScaleConstraint::kAdhesionForce);
  EXPECT_NEAR(d.master_newtons_per_tip_newton, 1e8, kRel * 1e8);
  // 2b/T = 2·0.5·1000 = 1000 N/m ties with the 1 N/mm rating; the rating wins ties.
  EXPECT_NEAR(d.max_renderable_stiffness, 1000.0, kRel * 1000.0);
  // Consequences: 100·k_c = 20 N/m; 2.5 N pull-off; 2 mN noise; 0.055 nm tip resolution.
  EXPECT_NEAR(d.felt_contact_stiffness, 20.0, kRel * 20.0);
  EXPECT_NEAR(d.felt_pull_off_force, 2.5, kRel * 2.5);
  EXPECT_NEAR(d.felt_noise_rms, 2e-3, kRel * 2e-3);
  EXPECT_NEAR(d.tip_resolution, 0.055e-9, kRel * 0.055e-9);
  EXPECT_NEAR(d.slave_stroke, 70e-9, kRel * 70e-9);
  EXPECT_TRUE(d.needs_indexing);
  EXPECT_TRUE(d.pull_off_exceeds_continuous);  // 2.5 N > 0.9 N: near the 3 N peak (§9.5 step 5)
  EXPECT_FALSE(d.pull_off_exceeds_peak);
  EXPECT_FALSE(d.stiffness_exceeds_limit);
  EXPECT_FALSE(d.noise_detectable);
}

TEST(ScalingDesignTest, DefaultThermalNoiseIsEquipartition) {
  const ScalingDesign d = ProposeScaleFactors(ScalingDesignInputs{});
  // √(k_B·298.15 K·0.2 N/m) = 28.69 pN → felt 2.87 mN ("≈ 3 mN", §9.5 step 5). Printed digits: 4.
  EXPECT_NEAR(d.thermal_noise_force_rms, 28.69e-12, 0.01e-12);
  EXPECT_NEAR(d.felt_noise_rms, 2.869e-3, 0.001e-3);
  EXPECT_NEAR(CalcThermalForceNoiseRms(0.1, 298.15), 20.29e-12, 0.01e-12);  // 20 pN for k = 0.1 N/m
}

TEST(ScalingDesignTest, StiffLeverMakesStiffnessBind) {
  ScalingDesignInputs in;
  in.cantilever_stiffness = 40.0;
  in.thermal_noise_force_rms = 20e-12;
  // With α_f = 1e8 a 40 N/m lever would be felt as 4000 N/m (§9.5 step 4, "too stiff").
  EXPECT_TRUE(EvaluateScaleFactors(in, 1e-6, 1e8).stiffness_exceeds_limit);
  EXPECT_NEAR(EvaluateScaleFactors(in, 1e-6, 1e8).felt_contact_stiffness, 4000.0, kRel * 4000.0);
  const ScalingDesign d = ProposeScaleFactors(in);
  // 1000 N/m / (1e-6·40 N/m) = 2.5e7 → 2e7 (1–2–5).
  EXPECT_EQ(d.force_binding, ForceScaleConstraint::kStiffness);
  EXPECT_NEAR(d.max_alpha_f_stiffness, 2.5e7, kRel * 2.5e7);
  EXPECT_NEAR(d.master_newtons_per_tip_newton, 2e7, kRel * 2e7);
  EXPECT_NEAR(d.felt_contact_stiffness, 800.0, kRel * 800.0);
  EXPECT_FALSE(d.stiffness_exceeds_limit);
}

TEST(ScalingDesignTest, LowDampingAndLagSetTheStiffnessLimit) {
  ScalingDesignInputs in;
  in.device_damping = 0.01;  // 2b/T = 20 N/m (docs/models.md §9.4 example)
  ScalingDesign d = ProposeScaleFactors(in);
  EXPECT_EQ(d.stiffness_limit, StiffnessLimit::kSampledDataPassivity);
  EXPECT_NEAR(d.max_renderable_stiffness, 20.0, kRel * 20.0);
  in.device_damping = 2.0;
  in.device_max_stiffness = 1e5;
  in.slave_lag_time_constant = 5e-3;  // b/τ = 400 N/m < 2b/T = 4000 N/m
  d = ProposeScaleFactors(in);
  EXPECT_EQ(d.stiffness_limit, StiffnessLimit::kSlaveLag);
  EXPECT_NEAR(d.max_renderable_stiffness, 400.0, kRel * 400.0);
}

TEST(ScalingDesignTest, ContinuousRatingAndNoiseBinding) {
  ScalingDesignInputs in;
  in.adhesion_rating = AdhesionForceRating::kContinuous;
  in.thermal_noise_force_rms = 20e-12;
  ScalingDesign d = ProposeScaleFactors(in);
  // 0.9 N / 25 nN = 3.6e7 → 2e7 (§9.5 step 2: α_f ≤ 1e7–5e7 for full pull-off rendering).
  EXPECT_NEAR(d.max_alpha_f_force, 3.6e7, kRel * 3.6e7);
  EXPECT_NEAR(d.master_newtons_per_tip_newton, 2e7, kRel * 2e7);
  EXPECT_FALSE(d.pull_off_exceeds_continuous);
  in = {};
  in.thermal_noise_force_rms = 1e-9;  // a noisy sensor: 0.02 N / 1 nN = 2e7 binds
  d = ProposeScaleFactors(in);
  EXPECT_EQ(d.force_binding, ForceScaleConstraint::kNoise);
  EXPECT_NEAR(d.master_newtons_per_tip_newton, 2e7, kRel * 2e7);
}

TEST(ScalingDesignTest, PiezoRangeBindsForCoarsePositioning) {
  ScalingDesignInputs in;
  in.target_tip_resolution = 50e-9;  // positioning, not touching
  in.piezo_range = 100e-6;
  in.master_workspace = 0.1;
  const ScalingDesign d = ProposeScaleFactors(in);
  // Resolution bound 50 nm / 55 µm = 9.09e-4 < range bound 100 µm / 0.1 m = 1e-3: resolution binds → 5e-4.
  EXPECT_EQ(d.position_binding, PositionScaleConstraint::kTipResolution);
  EXPECT_NEAR(d.slave_meters_per_master_meter, 5e-4, kRel * 5e-4);
  in.target_tip_resolution = 100e-9;  // 1.8e-3 > 1e-3 → range binds → 1e-3, no indexing needed
  const ScalingDesign r = ProposeScaleFactors(in);
  EXPECT_EQ(r.position_binding, PositionScaleConstraint::kPiezoRange);
  EXPECT_NEAR(r.slave_meters_per_master_meter, 1e-3, kRel * 1e-3);
  EXPECT_FALSE(r.needs_indexing);
}

TEST(ScalingDesignTest, RoundDownToPreferred) {
  EXPECT_EQ(RoundDownToPreferred(1e8), 1e8);
  EXPECT_EQ(RoundDownToPreferred(1.2e8), 1e8);
  EXPECT_EQ(RoundDownToPreferred(1.999e-6), 1e-6);
  EXPECT_EQ(RoundDownToPreferred(2e-6), 2e-6);
  EXPECT_EQ(RoundDownToPreferred(4.99), 2.0);
  EXPECT_EQ(RoundDownToPreferred(5.0), 5.0);
  EXPECT_EQ(RoundDownToPreferred(9.99e7), 5e7);
}

TEST(ScalingDesignTest, ValidationMessages) {
  ScalingDesignInputs in;
  in.cantilever_stiffness = 0.0;
  try {
    ProposeScaleFactors(in);
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_STREQ(error.what(), "scaling_design.cantilever_stiffness (0 N/m) must be > 0");
  }
  in = {};
  in.continuous_force = 5.0;
  EXPECT_THROW(ProposeScaleFactors(in), common::ValidationError);
  EXPECT_THROW(EvaluateScaleFactors(ScalingDesignInputs{}, 0.0, 1e8), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::scaling
