#include "actuators/cantilever_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "actuators/cantilever_beam.h"
#include "common/random.h"
#include "common/validation.h"

namespace nanoteleop::actuators {
namespace {

using common::RandomGenerator;

std::string ValidationMessage(const CantileverSensorParams& p) {
  try {
    p.ValidateOrThrow();
  } catch (const common::ValidationError& e) {
    return e.what();
  }
  return "";
}

// Default LSB: 2·10 V/2^16 = 305.17578125 µV (exact in binary).
constexpr double kLsb = 20.0 / 65536.0;

TEST(CantileverSensorTest, DefaultsAreTheReferenceScenario) {
  const CantileverSensorParams p;
  EXPECT_NO_THROW(p.ValidateOrThrow());
  EXPECT_EQ(p.optical_lever.inverse_sensitivity, 50e-9);  // §12: InvOLS 50 nm/V
  EXPECT_EQ(p.adc.bits, 16);                              // §12: ADC 16 bit
  EXPECT_EQ(p.normal_spring_constant, 0.2);               // §12: contact lever 0.2 N/m
  EXPECT_EQ(CalcAdcLsb(p.adc), kLsb);
  // The lateral defaults are cantilever_beam.h's values for the §12 lever (450 × 50 × 2 µm, G = 65 GPa, tip 15 µm),
  // to the 15 digits they are written with.
  const CantileverBeamParams beam;
  EXPECT_NEAR(p.lateral_spring_constant, CalcLateralSpringConstant(beam), 1e-13 * p.lateral_spring_constant);
  EXPECT_DOUBLE_EQ(p.tip_lever_arm, beam.tip_height + 0.5 * beam.thickness);
  EXPECT_DOUBLE_EQ(p.optical_lever.lateral_inverse_sensitivity, CalcAngularInverseSensitivity(50e-9, beam.length));
}

// From a beam: k, k_lat from cantilever_beam.h; k_lat·h² = k_φ (closed form, a few ulps).
TEST(CantileverSensorTest, MakeFromBeamReusesBeamMechanics) {
  CantileverBeamParams beam;
  beam.length = 125e-6;
  beam.width = 30e-6;
  beam.thickness = 4e-6;
  beam.tip_height = 10e-6;
  const CantileverSensorParams p = MakeCantileverSensorParams(beam);
  EXPECT_EQ(p.normal_spring_constant, CalcNormalSpringConstant(beam));
  EXPECT_EQ(p.lateral_spring_constant, CalcLateralSpringConstant(beam));
  EXPECT_NEAR(p.lateral_spring_constant * p.tip_lever_arm * p.tip_lever_arm, CalcTorsionalStiffness(beam),
              1e-14 * CalcTorsionalStiffness(beam));
  EXPECT_DOUBLE_EQ(p.optical_lever.lateral_inverse_sensitivity, 1.5 * 50e-9 / 125e-6);
  OpticalLeverParams lever;
  lever.lateral_inverse_sensitivity = 2e-4;
  EXPECT_EQ(MakeCantileverSensorParams(beam, lever, {}, false).optical_lever.lateral_inverse_sensitivity, 2e-4);
  // Torsion angle φ = F·h/k_φ.
  EXPECT_NEAR(CalcTorsionAngle(p, 1e-9), 1e-9 * p.tip_lever_arm / CalcTorsionalStiffness(beam),
              1e-14 * CalcTorsionAngle(p, 1e-9));
}

// θ = 3δ/(2L) is the Euler–Bernoulli end load result θ = PL²/(2EI) with δ = PL³/(3EI) (closed form, few ulps).
TEST(CantileverSensorTest, EndSlopeOfAnEndLoadedBeam) {
  const CantileverBeamParams beam;
  const double inertia = beam.width * std::pow(beam.thickness, 3) / 12.0;
  const double load = 1e-9;
  const double deflection = load / CalcNormalSpringConstant(beam);
  const double slope = load * beam.length * beam.length / (2.0 * beam.youngs_modulus * inertia);
  EXPECT_NEAR(CalcEndSlope(deflection, beam.length), slope, 1e-14 * slope);
  static_assert(CalcEndSlope(2.0, 3.0) == 1.0);
}

// Mid-tread ADC: zero is a code, ±half an LSB rounds away from zero, codes span [−2^15, 2^15 − 1], −V_range is code
// −32768 exactly (not clipped), +V_range saturates, NaN is flagged. All exact (binary LSB).
TEST(CantileverSensorTest, AdcQuantisationAndClipping) {
  const AdcParams adc;
  EXPECT_EQ(QuantizeAdc(adc, 0.0).code, 0);
  EXPECT_EQ(QuantizeAdc(adc, 0.49 * kLsb).code, 0);
  EXPECT_EQ(QuantizeAdc(adc, 0.5 * kLsb).code, 1);
  EXPECT_EQ(QuantizeAdc(adc, -0.5 * kLsb).code, -1);
  EXPECT_EQ(QuantizeAdc(adc, -0.49 * kLsb).code, 0);
  EXPECT_EQ(QuantizeAdc(adc, 1.2 * kLsb).voltage, kLsb);
  EXPECT_EQ(QuantizeAdc(adc, 32767 * kLsb).code, 32767);
  EXPECT_FALSE(QuantizeAdc(adc, 32767 * kLsb).clipped);
  EXPECT_FALSE(QuantizeAdc(adc, 32767.49 * kLsb).clipped);
  EXPECT_TRUE(QuantizeAdc(adc, 10.0).clipped);
  EXPECT_EQ(QuantizeAdc(adc, 10.0).code, 32767);
  EXPECT_EQ(QuantizeAdc(adc, -10.0).code, -32768);
  EXPECT_FALSE(QuantizeAdc(adc, -10.0).clipped);
  EXPECT_TRUE(QuantizeAdc(adc, -10.0 - kLsb).clipped);
  EXPECT_EQ(QuantizeAdc(adc, -1e300).code, -32768);
  const AdcSample nan = QuantizeAdc(adc, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(nan.non_finite);
  EXPECT_EQ(nan.code, 0);
  // Smallest and largest ADCs.
  const AdcParams two_bit{2, 1.0};
  EXPECT_EQ(QuantizeAdc(two_bit, 0.9).code, 1);
  EXPECT_TRUE(QuantizeAdc(two_bit, 0.9).clipped);
  EXPECT_EQ(QuantizeAdc(two_bit, -1.0).code, -2);
  const AdcParams wide{32, 10.0};
  EXPECT_EQ(QuantizeAdc(wide, 10.0).code, 2147483647);
}

// Noise-free transfer: the reported deflection differs from the true one by at most half an LSB in deflection,
// LSB·S_def/2 = 7.63 pm, and F = k·δ_r. V2 (docs/models.md §11): the jump-in deflection −0.815 nm on a 0.1 N/m lever
// reads as −81.5 pN within k·LSB·S_def/2 = 0.76 pN (quantisation) + 0.05 pN (printed half-digit).
TEST(CantileverSensorTest, NormalChannelRoundTrip) {
  CantileverSensorParams p;
  const double half_lsb_deflection = 0.5 * kLsb * p.optical_lever.inverse_sensitivity;
  for (double deflection = -400e-9; deflection <= 400e-9; deflection += 0.7137e-9) {
    const ForceSensorReading r = ReadForceSensorNoiseless(p, deflection, 0.0);
    EXPECT_LE(std::abs(r.deflection - deflection), half_lsb_deflection * (1 + 1e-12)) << deflection;
    EXPECT_EQ(r.normal_force, p.normal_spring_constant * r.deflection);
    EXPECT_EQ(r.normal_voltage, r.normal_code * kLsb);
    EXPECT_EQ(r.flags, sensor_flags::kNone);
  }
  p.normal_spring_constant = 0.1;
  const ForceSensorReading v2 = ReadForceSensorNoiseless(p, -0.815e-9, 0.0);
  EXPECT_NEAR(v2.normal_force, -81.5e-12, 0.1 * half_lsb_deflection + 0.05e-12);
  EXPECT_LT(v2.normal_force, 0.0);  // attractive stays attractive
  EXPECT_EQ(v2.normal_code, std::lround(-0.815e-9 / 50e-9 / kLsb));
}

// Lateral channel: φ = F/(k_lat·h), V = φ/S_φ, F_r = k_lat·h·φ_r; error ≤ k_lat·h·S_φ·LSB/2 = 30.6 pN for the
// defaults. Sign: +F → +φ → +V.
TEST(CantileverSensorTest, LateralChannelRoundTrip) {
  const CantileverSensorParams p;
  const double half_lsb_force =
      0.5 * kLsb * p.optical_lever.lateral_inverse_sensitivity * p.lateral_spring_constant * p.tip_lever_arm;
  EXPECT_NEAR(half_lsb_force, 30.6e-12, 0.05e-12);
  for (double force = -50e-9; force <= 50e-9; force += 0.3331e-9) {
    const ForceSensorReading r = ReadForceSensorNoiseless(p, 0.0, force);
    EXPECT_LE(std::abs(r.lateral_force - force), half_lsb_force * (1 + 1e-12)) << force;
    EXPECT_NEAR(r.torsion_angle, CalcTorsionAngle(p, force), 0.5 * kLsb * p.optical_lever.lateral_inverse_sensitivity);
  }
  const ForceSensorReading r = ReadForceSensorNoiseless(p, 0.0, 10e-9);
  EXPECT_GT(r.torsion_angle, 0.0);
  EXPECT_GT(r.lateral_voltage, 0.0);
  EXPECT_EQ(r.normal_code, 0);
}

// An uncompensated detector offset reads as deflection: 0.1 V ↔ 5 nm with InvOLS 50 nm/V (±half LSB).
TEST(CantileverSensorTest, OffsetIsNotRemoved) {
  CantileverSensorParams p;
  p.optical_lever.normal_offset = 0.1;
  p.optical_lever.lateral_offset = -0.2;
  const ForceSensorReading r = ReadForceSensorNoiseless(p, 0.0, 0.0);
  EXPECT_NEAR(r.deflection, 5e-9, 0.5 * kLsb * 50e-9);
  EXPECT_NEAR(r.lateral_voltage, -0.2, 0.5 * kLsb);
}

TEST(CantileverSensorTest, ClippingAndNonFiniteFlags) {
  const CantileverSensorParams p;
  const ForceSensorReading big = ReadForceSensorNoiseless(p, 1e-6, 0.0);  // 20 V > 10 V
  EXPECT_EQ(big.flags, sensor_flags::kNormalClipped);
  EXPECT_EQ(big.normal_code, 32767);
  EXPECT_DOUBLE_EQ(big.deflection, 32767 * kLsb * 50e-9);  // saturates at 499.98 nm
  const ForceSensorReading lateral = ReadForceSensorNoiseless(p, -1e-6, 1e-3);
  EXPECT_EQ(lateral.flags, sensor_flags::kNormalClipped | sensor_flags::kLateralClipped);
  EXPECT_EQ(lateral.normal_code, -32768);
  const ForceSensorReading bad = ReadForceSensorNoiseless(p, std::nan(""), 0.0);
  EXPECT_EQ(bad.flags, sensor_flags::kNonFiniteInput);
  EXPECT_EQ(bad.normal_force, 0.0);
}

// Detector noise σ = 1 mV (≈ 3.3 LSB): reported voltages have mean = true value and variance σ² + LSB²/12
// (additive quantisation noise, valid for σ ≳ LSB: error < 1e-6 relative for σ/LSB = 3.3). n = 2e5 readings; bounds
// are 5σ of the estimators: mean 5·σ_tot/√n, variance 5·√(2/n) relative, channel correlation 5/√n.
TEST(CantileverSensorTest, DetectorNoiseStatistics) {
  CantileverSensorParams p;
  p.optical_lever.normal_noise_rms = 1e-3;
  p.optical_lever.lateral_noise_rms = 1e-3;
  CantileverSensorState state = MakeCantileverSensorState(RandomGenerator(314));
  const double deflection = 12.3e-9;  // V = 0.246 V
  const double true_voltage = deflection / p.optical_lever.inverse_sensitivity;
  constexpr int n = 200000;
  double s1 = 0, s2 = 0, l1 = 0, l2 = 0, cross = 0;
  for (int i = 0; i < n; ++i) {
    const ForceSensorReading r = ReadForceSensor(p, deflection, 0.0, state);
    const double dv = r.normal_voltage - true_voltage;
    s1 += dv;
    s2 += dv * dv;
    l1 += r.lateral_voltage;
    l2 += r.lateral_voltage * r.lateral_voltage;
    cross += dv * r.lateral_voltage;
  }
  const double total_var = 1e-6 + kLsb * kLsb / 12.0;
  const double mean = s1 / n;
  EXPECT_NEAR(mean, 0.0, 5 * std::sqrt(total_var / n));
  EXPECT_NEAR((s2 / n - mean * mean) / total_var, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(l1 / n, 0.0, 5 * std::sqrt(total_var / n));
  EXPECT_NEAR(l2 / n / total_var, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(cross / n / total_var, 0.0, 5 / std::sqrt(static_cast<double>(n)));
}

// Same seed → identical readings; each call consumes one normal per channel whatever σ is, so the noise level does
// not shift the streams.
TEST(CantileverSensorTest, ReproducibleStreams) {
  CantileverSensorParams noisy;
  noisy.optical_lever.normal_noise_rms = 2e-3;
  CantileverSensorState a = MakeCantileverSensorState(RandomGenerator(9));
  CantileverSensorState b = MakeCantileverSensorState(RandomGenerator(9));
  CantileverSensorState quiet_state = MakeCantileverSensorState(RandomGenerator(9));
  const CantileverSensorParams quiet;
  for (int i = 0; i < 1000; ++i) {
    const ForceSensorReading ra = ReadForceSensor(noisy, 1e-9 * i, 1e-10 * i, a);
    const ForceSensorReading rb = ReadForceSensor(noisy, 1e-9 * i, 1e-10 * i, b);
    ASSERT_EQ(ra.normal_code, rb.normal_code);
    ASSERT_EQ(ra.lateral_code, rb.lateral_code);
    const ForceSensorReading rq = ReadForceSensor(quiet, 1e-9 * i, 1e-10 * i, quiet_state);
    const ForceSensorReading ideal = ReadForceSensorNoiseless(quiet, 1e-9 * i, 1e-10 * i);
    ASSERT_EQ(rq.normal_code, ideal.normal_code);
    ASSERT_EQ(rq.lateral_code, ideal.lateral_code);
  }
  EXPECT_EQ(a.normal_noise.NextU64(), quiet_state.normal_noise.NextU64());
  EXPECT_NE(a.normal_noise.key(), a.lateral_noise.key());
  static_assert(noexcept(ReadForceSensor(noisy, 0.0, 0.0, a)));
  static_assert(noexcept(QuantizeAdc(AdcParams{}, 0.0)));
}

TEST(CantileverSensorTest, ValidationMessages) {
  CantileverSensorParams p;
  p.optical_lever.inverse_sensitivity = -50e-9;
  EXPECT_EQ(ValidationMessage(p), "optical_lever.inverse_sensitivity (-50 nm/V) must be > 0");
  p = CantileverSensorParams{};
  p.adc.bits = 1;
  EXPECT_EQ(ValidationMessage(p), "adc.bits (1) must be in [2, 32]");
  p = CantileverSensorParams{};
  p.normal_spring_constant = 0.0;
  EXPECT_EQ(ValidationMessage(p), "cantilever_sensor.normal_spring_constant (0 N/m) must be > 0");
  p = CantileverSensorParams{};
  p.optical_lever.normal_noise_rms = -1e-3;
  EXPECT_EQ(ValidationMessage(p), "optical_lever.normal_noise_rms (-1 mV) must be >= 0");
  p = CantileverSensorParams{};
  p.adc.input_range = 0.0;
  EXPECT_EQ(ValidationMessage(p), "adc.input_range (0 V) must be > 0");
  p = CantileverSensorParams{};
  p.optical_lever.lateral_offset = std::numeric_limits<double>::infinity();
  EXPECT_NE(ValidationMessage(p), "");
  CantileverBeamParams beam;
  beam.length = -1.0;
  EXPECT_THROW(MakeCantileverSensorParams(beam), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::actuators
