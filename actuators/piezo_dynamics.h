#pragma once
/// Second-order actuator dynamics per axis [docs/models.md §6 "Dynamics", §12]:
///   G(s) = X(s)/U(s) = ω_n²/(s² + 2ζω_n·s + ω_n²),   ẍ = ω_n²·(u − x) − 2ζω_n·ẋ
///   u: commanded/quasi-static position (m), x: position (m), v = ẋ (m/s), ω_n = 2π·f_n; unit DC gain.
/// Exact zero-order-hold discretisation for a fixed step dt: with e = x − u (u held over the step),
///   [e; v](t + dt) = Φ·[e; v](t),   Φ = e^{A·dt},   A = [[0, 1], [−ω_n², −2ζω_n]],
///   Φ = e^{−σ·dt}·[C·I + S·(A + σI)],  σ = ζω_n,  μ² = σ² − ω_n²  ((A + σI)² = μ²·I):
///   under-damped (μ = iω_d): C = cos ω_d·dt, S = sin(ω_d·dt)/ω_d; critical: C = 1, S = dt;
///   over-damped: C = cosh μ·dt, S = sinh(μ·dt)/μ, evaluated as decaying exponentials (no overflow).
/// Sign: x and u in the axis' positive direction. Validity: linear, one dominant mode; ζ >= 0 (ζ = 0 is
/// undamped, allowed). Defaults: the §12 XY closed-loop stage, 500 Hz, ζ = 0.7 (Z: 2 kHz).

#include <Eigen/Dense>

#include "actuators/piezo_status.h"

namespace nanoteleop::actuators {

struct SecondOrderParams {
  double natural_frequency = 500.0;  ///< f_n, Hz, > 0.
  double damping_ratio = 0.7;        ///< ζ, dimensionless, >= 0.

  /// Messages read "piezo_dynamics.natural_frequency (0 Hz) must be > 0".
  void ValidateOrThrow() const;
};

struct SecondOrderState {
  double position = 0.0;  ///< x, m.
  double velocity = 0.0;  ///< v, m/s.
};

/// (ẋ, v̇) = (v, ω_n²(u − x) − 2ζω_n·v), for input u (m); units m/s and m/s².
SecondOrderState CalcSecondOrderDerivative(const SecondOrderParams& params, const SecondOrderState& state,
                                           double input) noexcept;

/// Φ = e^{A·t} for t >= 0 (s), closed form (header comment).
Eigen::Matrix2d CalcSecondOrderTransition(const SecondOrderParams& params, double time) noexcept;

/// Cached exact ZOH discretisation for a fixed dt: per tick one 2×2 multiply. Built once (validates, may throw);
/// `Step` is noexcept and allocation-free.
class SecondOrderStepper {
 public:
  SecondOrderStepper(const SecondOrderParams& params, double time_step);

  /// Holds u (m) over [t, t + dt] and advances the state. Non-finite u: kNonFiniteInput, state untouched.
  PiezoStatus Step(double input, SecondOrderState* state) const noexcept;

  const SecondOrderParams& params() const { return params_; }
  double time_step() const { return time_step_; }
  const Eigen::Matrix2d& transition() const { return transition_; }

 private:
  SecondOrderParams params_;
  double time_step_;
  Eigen::Matrix2d transition_;
};

}  // namespace nanoteleop::actuators
