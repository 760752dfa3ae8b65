#include "teleop/controller_analysis.h"

#include <cmath>
#include <string>

#include "common/physical_constants.h"
#include "common/validation.h"

namespace nanoteleop::teleop {

using common::kPi;

void ControllerAnalysisParams::ValidateOrThrow() const {
  const common::Validator v("controller_analysis");
  v.Positive("environment_stiffness", environment_stiffness, "N/m");
  v.Positive("band_min_hz", band_min_hz, "Hz");
  v.GreaterThan("band_max_hz", band_max_hz, "Hz", band_min_hz,
                "band_min_hz (" + common::FormatQuantity(band_min_hz, "Hz") + ")");
  v.Positive("bounds.loop_period_s", bounds.loop_period_s, "s");
  const double nyquist_hz = 0.5 / bounds.loop_period_s;
  v.Require(band_max_hz < nyquist_hz, "band_max_hz", band_max_hz, "Hz",
            "< the Nyquist frequency (" + common::FormatQuantity(nyquist_hz, "Hz") + ")");
  v.NonNegative("coulomb_friction_N", coulomb_friction_N, "N");
  v.NonNegative("encoder_resolution_m", encoder_resolution_m, "m");
  v.Require(response_points >= 2, "response_points", response_points, "", ">= 2");
}

ControllerAnalysis AnalyzeController(const ControllerAnalysisParams& params) {
  params.ValidateOrThrow();
  const double alpha_p = params.two_port.alpha_p;
  const double alpha_f = params.two_port.alpha_f;
  const double period = params.bounds.loop_period_s;
  const double nyquist_hz = 0.5 / period;
  const double k_e = params.environment_stiffness;
  const ImpedanceFunction z_e = [k_e](Complex s) { return Complex(k_e) / s; };
  const ControllerTwoPort two_port = MakeControllerTwoPort(params.two_port);

  ControllerAnalysis a;
  a.felt_stiffness = alpha_f * alpha_p * k_e;
  a.poles = two_port.poles;
  a.transparency = CalcTransparencyError(
      two_port.h, {z_e}, alpha_p, alpha_f, LogFrequencyGrid(2 * kPi * params.band_min_hz, 2 * kPi * params.band_max_hz, 200));
  a.llewellyn = CheckLlewellyn(two_port.h, LogFrequencyGrid(2 * kPi * 1e-2, 2 * kPi * nyquist_hz, 400), two_port.poles);

  const StabilityBounds bounds = CalcStabilityBounds(params.bounds, two_port);
  a.colgate_schenkel_max_stiffness = bounds.colgate_schenkel_max_stiffness;
  a.abbott_okamura_max_stiffness = CalcAbbottOkamuraMaxStiffness(
      params.bounds.master_damping, period, params.coulomb_friction_N, params.encoder_resolution_m);
  a.coupled = bounds.coupled;
  a.passive_at_felt_stiffness = a.felt_stiffness < a.colgate_schenkel_max_stiffness;
  a.coupled_stable_at_felt_stiffness = a.felt_stiffness > a.coupled.lower && a.felt_stiffness < a.coupled.upper;

  a.z_width_max_stiffness = CalcZWidthMaxStiffness(params.z_width);
  a.z_min_at_1hz = std::abs(CalcZMin(params.z_width, 2 * kPi));
  a.z_max_at_1hz = std::abs(CalcZMax(params.z_width, 2 * kPi));

  const std::vector<double> omegas =
      LogFrequencyGrid(2 * kPi * params.band_min_hz, 2 * kPi * nyquist_hz, params.response_points);
  a.frequency_response.reserve(omegas.size());
  for (const double omega : omegas) {
    const Complex s(0.0, omega);
    FrequencyResponsePoint point;
    point.frequency_hz = omega / (2 * kPi);
    point.h = two_port.h(s);
    point.transmitted_impedance = TransmittedImpedance(point.h, z_e(s));
    point.scaled_environment_impedance = alpha_f * alpha_p * z_e(s);
    a.frequency_response.push_back(point);
  }
  return a;
}

}  // namespace nanoteleop::teleop
