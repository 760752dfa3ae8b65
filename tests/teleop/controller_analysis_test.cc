#include "teleop/controller_analysis.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.h"
#include "common/physical_constants.h"

namespace nanoteleop::teleop {
namespace {

using common::kPi;

// A force-reflecting servo with no force-filter lag and an ideal position slave has
// H = [[Z_m + b_v, α_f], [−α_p, 0]] (docs/models.md §9.3(a)), so on Z_e = k_e/s
// Z_t = m·s + b + b_v + α_f·α_p·k_e/s: at s = jω, Re Z_t = b + b_v and Im Z_t = m·ω − α_f·α_p·k_e/ω.
// Non-default values: m = 0.23 kg, b = 1.7 N·s/m, b_v = 0.4 N·s/m, α_p = 2e-6, α_f = 3e7, k_e = 0.9 N/m, 2 kHz.
ControllerAnalysisParams LaglessForceReflection() {
  ControllerAnalysisParams p;
  p.two_port.kind = ControllerKind::kForceReflecting;
  p.two_port.alpha_p = 2e-6;
  p.two_port.alpha_f = 3e7;
  p.two_port.master_mass = 0.23;
  p.two_port.master_damping = 1.7;
  p.two_port.virtual_damping = 0.4;
  p.bounds.master_mass = 0.23;
  p.bounds.master_damping = 1.7;
  p.bounds.operator_mass = 0.1;
  p.bounds.operator_damping = 2.0;
  p.bounds.operator_stiffness = 300.0;
  p.bounds.loop_period_s = 5e-4;
  p.environment_stiffness = 0.9;
  p.band_min_hz = 0.3;
  p.band_max_hz = 40.0;
  p.response_points = 57;
  return p;
}

TEST(AnalyzeController, FrequencyResponseMatchesTheClosedFormOfALaglessServo) {
  const ControllerAnalysisParams p = LaglessForceReflection();
  const ControllerAnalysis a = AnalyzeController(p);
  ASSERT_EQ(a.frequency_response.size(), 57u);
  EXPECT_DOUBLE_EQ(a.frequency_response.front().frequency_hz, 0.3);
  EXPECT_NEAR(a.frequency_response.back().frequency_hz, 1000.0, 1e-9);  // Nyquist of 2 kHz
  const double impedance_scale = 3e7 * 2e-6;
  EXPECT_DOUBLE_EQ(a.felt_stiffness, impedance_scale * 0.9);
  for (const FrequencyResponsePoint& point : a.frequency_response) {
    const double omega = 2 * kPi * point.frequency_hz;
    const Complex expected(1.7 + 0.4, 0.23 * omega - impedance_scale * 0.9 / omega);
    // A few ulps of the rational evaluation, relative to the largest term.
    const double scale = 0.23 * omega + impedance_scale * 0.9 / omega + 2.1;
    EXPECT_NEAR(point.transmitted_impedance.real(), expected.real(), 1e-13 * scale) << point.frequency_hz;
    EXPECT_NEAR(point.transmitted_impedance.imag(), expected.imag(), 1e-13 * scale) << point.frequency_hz;
    EXPECT_NEAR(std::abs(point.scaled_environment_impedance), impedance_scale * 0.9 / omega,
                4e-16 * impedance_scale * 0.9 / omega);  // a few ulps
    EXPECT_NEAR(std::abs(point.h.h12), 3e7, 1e-6);
    EXPECT_NEAR(std::abs(point.h.h21), 2e-6, 1e-20);
    EXPECT_EQ(point.h.h22, Complex(0.0));
  }
}

TEST(AnalyzeController, BoundsFollowTheirClosedForms) {
  const ControllerAnalysis a = AnalyzeController(LaglessForceReflection());
  // Colgate–Schenkel 2(b − |B|)/T with B = b_v (docs/models.md §10.2); Abbott–Okamura without friction or
  // quantisation is 2b/T.
  EXPECT_NEAR(a.colgate_schenkel_max_stiffness, 2.0 * (1.7 - 0.4) / 5e-4, 1e-9);
  EXPECT_NEAR(a.abbott_okamura_max_stiffness, 2.0 * 1.7 / 5e-4, 1e-9);
  EXPECT_TRUE(a.passive_at_felt_stiffness);  // 54 N/m < 5200 N/m
}

TEST(AnalyzeController, RefusesABandAboveNyquist) {
  ControllerAnalysisParams p = LaglessForceReflection();
  p.band_max_hz = 1200.0;
  try {
    AnalyzeController(p);
    FAIL() << "no error";
  } catch (const common::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()),
              "controller_analysis.band_max_hz (1.2 kHz) must be < the Nyquist frequency (1 kHz)");
  }
}

TEST(MasterControlMode, NamesRoundTripAndUnknownNamesAreRefused) {
  for (const MasterControlMode mode : {MasterControlMode::kOpenLoopImpedance, MasterControlMode::kClosedLoopImpedance,
                                       MasterControlMode::kClosedLoopAdmittance}) {
    EXPECT_EQ(ParseMasterControlMode(MasterControlModeName(mode)), mode);
  }
  EXPECT_THAT([] { ParseMasterControlMode("admittance"); },
              ::testing::ThrowsMessage<common::ValidationError>(
                  ::testing::StrEq("master_control.mode (\"admittance\") must be one of open_loop_impedance, "
                                   "closed_loop_impedance, closed_loop_admittance")));
}

}  // namespace
}  // namespace nanoteleop::teleop
