#include "nanophysics/capillary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "common/validation.h"
#include "tests/nanophysics/force_law_checks.h"

namespace nanoteleop::nanophysics {
namespace {

using testing::ValidationMessage;
using testing::ExpectGradientMatchesCentralDifference;
using testing::ExpectJetMatchesDouble;

constexpr double kNm = 1e-9;
constexpr double kNn = 1e-9;
constexpr double kDeg = common::kPi / 180.0;

TEST(CapillaryTest, V5KelvinRadiusTableAt20Celsius) {
  // docs/models.md §2.2, γ = 0.0728 N/m at 20 °C; printed to 2–3 significant digits → half a unit of the last digit.
  const double T = common::kZeroCelsius + 20.0;
  const double gamma = common::kWaterSurfaceTension20C;
  struct Row {
    double rh, nm, half_unit;
  };
  for (const Row& row : {Row{0.1, 0.23, 0.005}, Row{0.3, 0.45, 0.005}, Row{0.5, 0.78, 0.005},
                         Row{0.7, 1.51, 0.005}, Row{0.9, 5.1, 0.05}}) {
    EXPECT_NEAR(CalcKelvinRadius(gamma, common::kWaterMolarVolume, T, row.rh) / kNm, row.nm, row.half_unit)
        << row.rh;
  }
  // γV_m/(R_gT) = 0.538 nm at 20 °C and 0.523 nm at 25 °C (r_K at RH = 1/e), ±0.0005 nm.
  EXPECT_NEAR(CalcKelvinRadius(gamma, common::kWaterMolarVolume, T, std::exp(-1.0)) / kNm, 0.538, 0.0005);
  EXPECT_NEAR(CalcKelvinRadius(0.072, common::kWaterMolarVolume, 298.15, std::exp(-1.0)) / kNm, 0.523, 0.0005);
  EXPECT_EQ(CalcKelvinRadius(gamma, common::kWaterMolarVolume, T, 0.0), 0.0);  // dry: no condensation
}

TEST(CapillaryTest, V4ContactForceTable) {
  // F0 = 4πRγcosθ, γ = 0.072 N/m; docs/models.md §2.2 table to 3 significant digits (half a unit of the last digit).
  struct Row {
    double radius_nm, theta_deg, nn, half_unit;
  };
  const std::vector<Row> table = {
      {10, 0, 9.05, 0.005}, {10, 20, 8.50, 0.005}, {10, 30, 7.84, 0.005}, {10, 45, 6.40, 0.005},
      {10, 60, 4.52, 0.005}, {10, 80, 1.57, 0.005}, {20, 0, 18.1, 0.05},  {20, 20, 17.0, 0.05},
      {20, 30, 15.7, 0.05},  {20, 45, 12.8, 0.05},  {20, 60, 9.05, 0.005}, {20, 80, 3.14, 0.005},
      {50, 0, 45.2, 0.05},   {50, 20, 42.5, 0.05},  {50, 30, 39.2, 0.05},  {50, 45, 32.0, 0.05},
      {50, 60, 22.6, 0.05},  {50, 80, 7.86, 0.005},
  };
  for (const Row& row : table) {
    const double theta = row.theta_deg * kDeg;
    EXPECT_NEAR(CalcMeniscusContactForce(row.radius_nm * kNm, 0.072, theta, theta) / kNn, row.nn, row.half_unit)
        << row.radius_nm << " nm, " << row.theta_deg << " deg";
  }
}

CapillaryParams DefaultParams() { return CapillaryParams{}; }

TEST(CapillaryTest, DerivedQuantitiesOfTheDefaultScenario) {
  const CapillaryModel model(DefaultParams());
  // 25 °C, γ = 0.072, RH 40 %: r_K = 0.523 nm/|ln 0.4| = 0.5706 nm (4 digits → ±5e-4 nm). docs/models.md §12's
  // 0.59 nm is the 20 °C value (0.538/0.916 = 0.587).
  EXPECT_NEAR(model.kelvin_radius() / kNm, 0.5706, 5e-4);
  // g_f = r_K·2cos20° = 1.072 nm; D_rup = max(13.8·a0 = 2.277 nm, g_f) = 2.277 nm (4 digits → ±5e-4 nm).
  EXPECT_NEAR(model.formation_gap() / kNm, 1.072, 5e-4);
  EXPECT_NEAR(model.rupture_distance() / kNm, 2.277, 5e-4);
  // F0 = 4π·20 nm·0.072·cos20° = 17.0 nN (V4).
  EXPECT_NEAR(model.contact_force() / kNn, 17.0, 0.05);
  EXPECT_TRUE(model.can_form_neck());
}

TEST(CapillaryTest, HysteresisSequence) {
  const CapillaryModel model(DefaultParams());
  const double g_f = model.formation_gap();
  const double d_rup = model.rupture_distance();
  CapillaryNeckState state;
  // Approach from 5 nm to 0 in 0.01 nm steps: no force until the gap reaches g_f, then an attractive force.
  bool seen_formation = false;
  for (int i = 500; i >= 0; --i) {
    const double gap = i * 0.01 * kNm;
    state = UpdateCapillaryNeck(model, state, gap, -1e-6);
    const double force = CalcCapillaryForce(model, state.formed, gap).force;
    if (gap > g_f) {
      EXPECT_FALSE(state.formed) << gap;
      EXPECT_EQ(force, 0.0) << gap;
    } else {
      if (!seen_formation) {
        EXPECT_GT(gap, g_f - 0.0100001 * kNm);  // formed at the first step at or below g_f
        seen_formation = true;
      }
      EXPECT_TRUE(state.formed) << gap;
      EXPECT_LT(force, 0.0) << gap;
    }
  }
  EXPECT_TRUE(seen_formation);
  // Retract back to 5 nm: the force persists through g_f out to D_rup, then vanishes.
  for (int i = 0; i <= 500; ++i) {
    const double gap = i * 0.01 * kNm;
    state = UpdateCapillaryNeck(model, state, gap, +1e-6);
    const double force = CalcCapillaryForce(model, state.formed, gap).force;
    if (gap < d_rup) {
      EXPECT_TRUE(state.formed) << gap;
      EXPECT_LT(force, 0.0) << gap;
    } else {
      EXPECT_FALSE(state.formed) << gap;
      EXPECT_EQ(force, 0.0) << gap;
    }
  }
  // Moving away below g_f without a neck does not form one (it only forms on approach or at rest).
  CapillaryNeckState fresh;
  EXPECT_FALSE(model.UpdateNeck(fresh, 0.5 * g_f, +1e-6).formed);
  EXPECT_TRUE(model.UpdateNeck(fresh, 0.5 * g_f, 0.0).formed);
}

TEST(CapillaryTest, LinearLawShape) {
  const CapillaryModel model(DefaultParams());
  const double a0 = model.params().contact_distance;
  const double d_rup = model.rupture_distance();
  const double f0 = model.contact_force();
  // −F0 in contact, −F0/2 half way, continuous (→ 0) at rupture; exact arithmetic up to a few ulps (1e-15 rel).
  EXPECT_EQ(model.CalcForce(true, 0.5 * a0).force, -f0);
  EXPECT_EQ(model.CalcForce(true, 0.5 * a0).gradient, 0.0);
  EXPECT_NEAR(model.CalcForce(true, a0).force, -f0, 1e-15 * f0);
  EXPECT_NEAR(model.CalcForce(true, 0.5 * (a0 + d_rup)).force, -0.5 * f0, 1e-15 * f0);
  EXPECT_NEAR(model.CalcForce(true, d_rup * (1.0 - 1e-12)).force, 0.0, 1e-11 * f0);
  EXPECT_EQ(model.CalcForce(true, d_rup).force, 0.0);
  EXPECT_NEAR(model.CalcForce(true, 1e-9).gradient, f0 / (d_rup - a0), 1e-15 * f0 / (d_rup - a0));
  EXPECT_EQ(model.CalcForce(false, 1e-9).force, 0.0);
}

TEST(CapillaryTest, CircularMeniscusLaw) {
  CapillaryParams p = DefaultParams();
  p.distance_law = CapillaryDistanceLaw::kCircularMeniscus;
  const CapillaryModel model(p);
  const double a0 = p.contact_distance;
  const double r_k = model.kelvin_radius();
  const double sum_cos = 2.0 * std::cos(20.0 * kDeg);
  const double prefactor = 2.0 * common::kPi * p.tip_radius * p.surface_tension;
  EXPECT_NEAR(model.rupture_distance(), a0 + r_k * sum_cos, 1e-15 * model.rupture_distance());
  // One Kelvin radius beyond contact the bracket is Σcos − 1 (a few ulps → 1e-14 relative).
  const double expected = -prefactor * (sum_cos - 1.0);
  EXPECT_NEAR(model.CalcForce(true, a0 + r_k).force, expected, 1e-14 * std::abs(expected));
  EXPECT_NEAR(model.CalcForce(true, a0 + r_k).gradient, prefactor / r_k, 1e-15 * prefactor / r_k);
  EXPECT_EQ(model.CalcForce(true, model.rupture_distance() * 1.01).force, 0.0);
  // Never repulsive, even with a user rupture distance beyond the natural end.
  p.rupture_distance = 5e-9;
  const CapillaryModel longer(p);
  EXPECT_EQ(longer.CalcForce(true, 4e-9).force, 0.0);
  EXPECT_EQ(longer.CalcForce(true, 4e-9).gradient, 0.0);
}

TEST(CapillaryTest, GradientsAndJets) {
  for (auto law : {CapillaryDistanceLaw::kLinear, CapillaryDistanceLaw::kCircularMeniscus}) {
    CapillaryParams p = DefaultParams();
    p.distance_law = law;
    const CapillaryModel model(p);
    SCOPED_TRACE(ToString(law));
    // Linear branches: the central difference is exact up to round-off, 1e-8 covers ε/h.
    for (double gap_nm : {0.1, 0.5, 1.0, 1.5}) {
      ExpectGradientMatchesCentralDifference([&](double d) { return model.CalcForce(true, d); }, gap_nm * kNm);
      ExpectJetMatchesDouble([&](auto d) { return model.CalcForce(true, d); }, gap_nm * kNm);
    }
  }
}

TEST(CapillaryTest, HydrophobicSurfacesGiveNoNeck) {
  CapillaryParams p = DefaultParams();
  p.tip_contact_angle = 110 * kDeg;  // PTFE on both sides: cos θ1 + cos θ2 < 0
  p.sample_contact_angle = 110 * kDeg;
  const CapillaryModel model(p);
  EXPECT_FALSE(model.can_form_neck());
  EXPECT_EQ(model.contact_force(), 0.0);
  EXPECT_FALSE(model.UpdateNeck(CapillaryNeckState{}, 0.0, -1.0).formed);
  EXPECT_EQ(model.CalcForce(true, 0.1e-9).force, 0.0);
  // A hydrophilic tip on PTFE still has an attractive neck: F0 = 2πRγ(cos20° + cos110°) = 5.41 nN (±0.005).
  p.tip_contact_angle = 20 * kDeg;
  const CapillaryModel mixed(p);
  EXPECT_TRUE(mixed.can_form_neck());
  EXPECT_NEAR(mixed.contact_force() / kNn, 5.41, 0.005);
  // Dry gas: RH = 0 allowed, no condensation.
  p = DefaultParams();
  p.relative_humidity = 0.0;
  const CapillaryModel dry(p);
  EXPECT_FALSE(dry.can_form_neck());
  EXPECT_FALSE(dry.UpdateNeck(CapillaryNeckState{}, -1e-10, 0.0).formed);
}

TEST(CapillaryTest, ValidationMessages) {
  EXPECT_EQ(ValidationMessage(DefaultParams()), "no error");
  CapillaryParams p = DefaultParams();
  p.relative_humidity = 1.0;
  EXPECT_EQ(ValidationMessage(p), "capillary.relative_humidity (1) must be in [0, 1)");
  p = DefaultParams();
  p.surface_tension = -0.072;
  EXPECT_EQ(ValidationMessage(p), "capillary.surface_tension (-0.072 N/m) must be > 0");
  p = DefaultParams();
  p.rupture_distance = 0.5e-9;  // below g_f = 1.07 nm
  EXPECT_EQ(ValidationMessage(p),
            "capillary.rupture_distance (0.5 nm) must be >= the neck formation gap r_K(cos(theta1) + "
            "cos(theta2)) (" +
                common::FormatQuantity(CalcNeckFormationGap(p), "m") + ")");
  EXPECT_NE(ValidationMessage(p).find("(1.07231 nm)"), std::string::npos) << ValidationMessage(p);
  p.rupture_distance = 3e-9;
  EXPECT_EQ(ValidationMessage(p), "no error");
  EXPECT_EQ(CalcRuptureDistance(p), 3e-9);
  p = DefaultParams();
  p.tip_contact_angle = 200 * kDeg;
  EXPECT_EQ(ValidationMessage(p), "capillary.tip_contact_angle (3.49066 rad) must be in [0 rad, 3.14159 rad]");
  EXPECT_THROW(CapillaryModel{p}, common::ValidationError);
}

// Rough tip (sphere with one apex asperity), parameters away from every default: R = 35 nm, r = 3 nm,
// h = 0.8 nm, θ1 = 30°, θ2 = 10°, 20 °C water, a0 = 0.2 nm, circular-meniscus law.
CapillaryParams RoughTipParams(double relative_humidity) {
  CapillaryParams p;
  p.surface_tension = common::kWaterSurfaceTension20C;
  p.temperature = common::kZeroCelsius + 20.0;
  p.tip_contact_angle = 30 * kDeg;
  p.sample_contact_angle = 10 * kDeg;
  p.tip_radius = 35 * kNm;
  p.contact_distance = 0.2 * kNm;
  p.asperity_radius = 3 * kNm;
  p.asperity_height = 0.8 * kNm;
  p.relative_humidity = relative_humidity;
  p.distance_law = CapillaryDistanceLaw::kCircularMeniscus;
  return p;
}

double KelvinRadiusByHand(const CapillaryParams& p) {
  return p.surface_tension * p.molar_volume / (8.314462618 * p.temperature * std::abs(std::log(p.relative_humidity)));
}

// Independent evaluation of the rough-tip force: the Laplace pressure γ/r_K integrated over the wetted annuli of
// the paraboloid profile D + min(ρ²/(2r), h + ρ²/(2R)) ≤ r_KΣ, by the midpoint rule on `cells` annuli out to the
// smooth sphere's wetted radius. Returns {force, error bound}: only the annulus containing the wetted edge can be
// misclassified (the midpoint rule is exact for the linear integrand 2πρ elsewhere), so the error is at most one
// annulus, (γ/r_K)·2πρ·Δρ with ρ one step beyond the last wetted midpoint.
std::pair<double, double> IntegrateLaplacePressure(const CapillaryParams& p, double separation, int cells) {
  const double r_k = KelvinRadiusByHand(p);
  const double meniscus_height = r_k * (std::cos(p.tip_contact_angle) + std::cos(p.sample_contact_angle));
  const double rho_max = std::sqrt(2.0 * p.tip_radius * meniscus_height) * 1.01;
  const double step = rho_max / cells;
  const double pressure = p.surface_tension / r_k;
  double force = 0.0;
  double last_wetted = 0.0;
  for (int i = 0; i < cells; ++i) {
    const double rho = (i + 0.5) * step;
    const double gap = separation + std::min(rho * rho / (2.0 * p.asperity_radius),
                                             p.asperity_height + rho * rho / (2.0 * p.tip_radius));
    if (gap <= meniscus_height) {
      force -= pressure * 2.0 * common::kPi * rho * step;
      last_wetted = rho;
    }
  }
  return {force, pressure * 2.0 * common::kPi * (last_wetted + step) * step};
}

TEST(CapillaryTest, RoughTipAtLowHumidityHoldsOnlyTheAsperity) {
  // RH 15 %: r_K = 0.284 nm, h_m = r_KΣ = 0.525 nm < z_c = hR/(R − r) = 0.875 nm: only the asperity is wetted and
  // F0 is the closed form 2πrγ(cosθ1 + cosθ2), whatever the humidity below the crossover. Same operations up to
  // association → 1e-14 relative.
  const CapillaryParams p = RoughTipParams(0.15);
  const double asperity = 2 * common::kPi * 3 * kNm * p.surface_tension * (std::cos(30 * kDeg) + std::cos(10 * kDeg));
  EXPECT_NEAR(CapillaryModel(p).contact_force(), asperity, 1e-14 * asperity);
  EXPECT_NEAR(CapillaryModel(RoughTipParams(0.05)).contact_force(), asperity, 1e-14 * asperity);
  EXPECT_NEAR(CalcCapillaryContactForce(p), asperity, 1e-14 * asperity);
  // Far below the smooth sphere's 2πRγΣ (r/R = 3/35).
  EXPECT_LT(CapillaryModel(p).contact_force(), 0.1 * CalcMeniscusContactForce(35 * kNm, p.surface_tension,
                                                                               30 * kDeg, 10 * kDeg));
}

TEST(CapillaryTest, RoughTipAtLargeKelvinRadiusApproachesTheSmoothSphere) {
  // RH 99.99 %: r_K = 5.38 µm ≫ h; F0 = 2πRγ(Σ − h/r_K) lies below the smooth 2πRγΣ by exactly the fraction
  // h/(r_KΣ) = 8.0e-5 (relative 1e-12 covers the round-off of r_K).
  const CapillaryParams p = RoughTipParams(0.9999);
  const double sum_cos = std::cos(30 * kDeg) + std::cos(10 * kDeg);
  const double smooth = 2 * common::kPi * 35 * kNm * p.surface_tension * sum_cos;
  const double fraction = 0.8 * kNm / (KelvinRadiusByHand(p) * sum_cos);
  ASSERT_LT(fraction, 1e-4);
  EXPECT_NEAR(CapillaryModel(p).contact_force(), smooth * (1 - fraction), 1e-12 * smooth);
  // h = 0 is the smooth sphere at every humidity and gap (the asperity then never out-wets the sphere); the two
  // paths use differently ordered arithmetic → 1e-13 relative.
  for (double rh : {0.2, 0.6, 0.9}) {
    CapillaryParams flush = RoughTipParams(rh);
    flush.asperity_height = 0.0;
    CapillaryParams smooth_params = flush;
    smooth_params.asperity_radius = 0.0;
    const CapillaryModel rough(flush);
    const CapillaryModel sphere(smooth_params);
    EXPECT_NEAR(rough.contact_force(), sphere.contact_force(), 1e-13 * sphere.contact_force()) << rh;
    for (double fraction_of_range : {0.1, 0.5, 0.9}) {
      const double gap = flush.contact_distance + fraction_of_range * sphere.formation_gap();
      EXPECT_NEAR(rough.CalcForce(true, gap).force, sphere.CalcForce(true, gap).force,
                  1e-13 * sphere.contact_force())
          << rh << ", " << gap;
    }
  }
}

TEST(CapillaryTest, RoughTipForceMatchesTheIntegratedLaplacePressure) {
  // RH 60 %: r_K = 1.053 nm, h_m = 1.949 nm. D = 0 and 0.5 nm wet the sphere, 1.3 nm only the asperity
  // (x = h_m − D < z_c = 0.875 nm), 1.9 nm a thin ring on the asperity.
  const CapillaryParams p = RoughTipParams(0.6);
  const CapillaryModel model(p);
  for (double separation_nm : {0.0, 0.5, 1.3, 1.9}) {
    const auto [integrated, bound] = IntegrateLaplacePressure(p, separation_nm * kNm, 200000);
    const double gap = p.contact_distance + separation_nm * kNm;
    EXPECT_NEAR(model.CalcForce(true, gap).force, integrated, bound) << separation_nm << " nm";
    EXPECT_LT(bound, 1e-3 * std::abs(integrated)) << separation_nm << " nm";  // the check is sharp
  }
  // Continuous at contact and zero at the natural rupture distance a0 + h_m.
  EXPECT_NEAR(model.CalcForce(true, p.contact_distance * (1 + 1e-12)).force, -model.contact_force(),
              1e-10 * model.contact_force());
  EXPECT_NEAR(model.rupture_distance(), p.contact_distance + model.formation_gap(), 1e-15 * model.rupture_distance());
  EXPECT_NEAR(model.CalcForce(true, model.rupture_distance() * (1 - 1e-12)).force, 0.0, 1e-10 * model.contact_force());
  EXPECT_EQ(model.CalcForce(true, model.rupture_distance()).force, 0.0);
}

TEST(CapillaryTest, RoughTipPullOffRisesWithHumidity) {
  // Non-decreasing in RH over 1 %…95 %, flat (asperity only) below the crossover r_KΣ = z_c, strictly rising
  // above it; each 0.5 % step changes F0 by less than 5 % of the smooth value (continuous across the crossover).
  const double smooth = CalcMeniscusContactForce(35 * kNm, common::kWaterSurfaceTension20C, 30 * kDeg, 10 * kDeg);
  double previous = CapillaryModel(RoughTipParams(0.01)).contact_force();
  for (int i = 3; i <= 190; ++i) {
    const double force = CapillaryModel(RoughTipParams(0.005 * i)).contact_force();
    EXPECT_GE(force, previous) << 0.005 * i;
    EXPECT_LT(force - previous, 0.05 * smooth) << 0.005 * i;
    previous = force;
  }
  EXPECT_GT(CapillaryModel(RoughTipParams(0.7)).contact_force(),
            2 * CapillaryModel(RoughTipParams(0.2)).contact_force());
}

TEST(CapillaryTest, RoughTipGradientsJetsAndLinearLaw) {
  const CapillaryParams p = RoughTipParams(0.6);
  const CapillaryModel model(p);
  // Both branches are linear in the gap: the central difference is exact up to round-off (1e-8 covers ε/h);
  // the 1e-3 nm step keeps both points on one branch (the kink is at D = h_m − z_c = 1.074 nm).
  for (double separation_nm : {0.3, 0.9, 1.3, 1.8}) {
    const double gap = p.contact_distance + separation_nm * kNm;
    ExpectGradientMatchesCentralDifference([&](double d) { return model.CalcForce(true, d); }, gap, 1e-3 * kNm);
    ExpectJetMatchesDouble([&](auto d) { return model.CalcForce(true, d); }, gap);
  }
  // ∂F/∂d = 2πγR/r_K on the sphere branch, 2πγr/r_K on the asperity branch (1e-14: a product of three doubles).
  const double factor = 2 * common::kPi * p.surface_tension / model.kelvin_radius();
  const double sphere_slope = factor * 35 * kNm;
  const double asperity_slope = factor * 3 * kNm;
  EXPECT_NEAR(model.CalcForce(true, p.contact_distance + 0.3 * kNm).gradient, sphere_slope, 1e-14 * sphere_slope);
  EXPECT_NEAR(model.CalcForce(true, p.contact_distance + 1.3 * kNm).gradient, asperity_slope, 1e-14 * asperity_slope);
  // The linear law keeps its shape with the rough F0: −F0 at a0, −F0/2 half way to rupture (few ulps).
  CapillaryParams linear = p;
  linear.distance_law = CapillaryDistanceLaw::kLinear;
  const CapillaryModel linear_model(linear);
  const double f0 = CalcCapillaryContactForce(p);
  EXPECT_NEAR(linear_model.contact_force(), f0, 1e-15 * f0);
  EXPECT_NEAR(linear_model.CalcForce(true, 0.5 * (p.contact_distance + linear_model.rupture_distance())).force,
              -0.5 * f0, 1e-14 * f0);
}

TEST(CapillaryTest, RoughTipValidation) {
  CapillaryParams p = RoughTipParams(0.5);
  EXPECT_EQ(ValidationMessage(p), "no error");
  p.asperity_radius = 40 * kNm;
  EXPECT_EQ(ValidationMessage(p), "capillary.asperity_radius (40 nm) must be < tip_radius (35 nm)");
  p = RoughTipParams(0.5);
  p.asperity_height = -1 * kNm;
  EXPECT_EQ(ValidationMessage(p), "capillary.asperity_height (-1 nm) must be >= 0");
  p = RoughTipParams(0.5);
  p.asperity_radius = 0.0;
  EXPECT_EQ(ValidationMessage(p),
            "capillary.asperity_height (0.8 nm) must be 0 without an asperity (asperity_radius = 0 m)");
}

TEST(CapillaryTest, DistanceLawNames) {
  EXPECT_EQ(ParseCapillaryDistanceLaw("linear"), CapillaryDistanceLaw::kLinear);
  EXPECT_EQ(ParseCapillaryDistanceLaw(ToString(CapillaryDistanceLaw::kCircularMeniscus)),
            CapillaryDistanceLaw::kCircularMeniscus);
  EXPECT_THAT([] { ParseCapillaryDistanceLaw("cubic"); },
              ::testing::ThrowsMessage<common::ValidationError>(
                  ::testing::StrEq("capillary.distance_law (\"cubic\") must be one of linear, circular_meniscus")));
}

}  // namespace
}  // namespace nanoteleop::nanophysics
