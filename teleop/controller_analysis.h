#pragma once
/// Everything `nanoteleop analyze` reports about one controller on one environment, from plain values
/// (docs/analyze.md): the felt stiffness, Llewellyn's absolute stability (docs/models.md §10.3), the
/// Colgate–Schenkel and Abbott–Okamura passivity bounds and the coupled-stability interval (§9.4, §10.2), the
/// transparency error over the band, the device's Z-width (§10.1), and the frequency response a control engineer
/// compares: Z_t, the scaled ideal α_f·α_p·Z_e and the four hybrid parameters, from the band's lower edge to the
/// Nyquist frequency.
///
/// Environment: a spring of stiffness k_e at the tip scale, Z_e(s) = k_e/s (N·s/m); the hand would feel
/// α_f·α_p·k_e with an ideal teleoperator (§9.1). Units: frequencies in Hz in and out (the two-port functions take
/// rad/s internally), impedances N·s/m, h12 and h21 dimensionless, h22 m/(N·s).

#include <vector>

#include "teleop/analysis.h"
#include "teleop/controller_two_port.h"
#include "teleop/two_port.h"

namespace nanoteleop::teleop {

struct ControllerAnalysisParams {
  ControllerTwoPortParams two_port{};  ///< the controller law, with α_p and α_f
  StabilityBoundsParams bounds{};      ///< device, hand and loop period
  ZWidthParams z_width{};              ///< the device's control mode for the Z-width
  double environment_stiffness = 0.0;  ///< k_e, N/m (> 0)
  double band_min_hz = 0.1;            ///< transparency band, Hz (> 0)
  double band_max_hz = 10.0;           ///< Hz, band_min_hz < band_max_hz < the Nyquist frequency 1/(2T)
  double coulomb_friction_N = 0.0;     ///< device Coulomb friction (Abbott–Okamura), N (>= 0)
  double encoder_resolution_m = 0.0;   ///< device position quantum (Abbott–Okamura), m (>= 0)
  int response_points = 300;           ///< frequency-response points, log-spaced (>= 2)

  /// Throws common::ValidationError ("controller_analysis.band_max_hz (600 Hz) must be < the Nyquist frequency
  /// (500 Hz)").
  void ValidateOrThrow() const;
};

/// One frequency of the response. The hybrid parameters are those of the two-port at s = j·2π·frequency_hz.
struct FrequencyResponsePoint {
  double frequency_hz = 0.0;                  ///< Hz
  Complex transmitted_impedance{};            ///< Z_t felt at the hand, N·s/m
  Complex scaled_environment_impedance{};     ///< α_f·α_p·Z_e (the ideal), N·s/m
  HybridParameters h{};                       ///< h11 N·s/m, h12 and h21 1, h22 m/(N·s)
};

struct ControllerAnalysis {
  double felt_stiffness = 0.0;                  ///< α_f·α_p·k_e, N/m
  LlewellynResult llewellyn{};                  ///< over 0.01 Hz … Nyquist, 400 log-spaced points
  PoleCondition poles = PoleCondition::kAssumed;
  double colgate_schenkel_max_stiffness = 0.0;  ///< N/m
  double abbott_okamura_max_stiffness = 0.0;    ///< N/m
  bool passive_at_felt_stiffness = false;       ///< felt < Colgate–Schenkel
  StiffnessInterval coupled{};                  ///< felt stiffness interval of coupled stability, N/m
  bool coupled_stable_at_felt_stiffness = false;
  TransparencyResult transparency{};            ///< over the band, 200 log-spaced points (omega_at_max in rad/s)
  double z_width_max_stiffness = 0.0;           ///< N/m
  double z_min_at_1hz = 0.0;                    ///< |Z_min(j·2π)|, N·s/m
  double z_max_at_1hz = 0.0;                    ///< |Z_max(j·2π)|, N·s/m
  std::vector<FrequencyResponsePoint> frequency_response;  ///< band_min_hz … Nyquist, response_points
};

/// Throws common::ValidationError for invalid params.
ControllerAnalysis AnalyzeController(const ControllerAnalysisParams& params);

}  // namespace nanoteleop::teleop
