#pragma once
/// Creep (drift after a step) of open-loop piezo actuators [docs/models.md §6 "Creep", V13].
///
/// Logarithmic law [PI (Physik Instrumente) piezo tutorial]:
///   ΔL(t) = ΔL(t0)·[1 + γ·log10(t/t0)],   t0 = 0.1 s,   γ ≈ 0.01–0.02 ("1–2 % per time decade")
///   t is the time since the step (s), ΔL(t0) the displacement 0.1 s after it (any length or voltage unit:
///   the law is a relative one). For a step history u(t) = Σ_k Δu_k·H(t − t_k) the response is approximated by
///   superposition, each step creeping from its own instant:
///     y(t) = Σ_{t_k <= t} Δu_k·[1 + γ·log10(max(t − t_k, t0)/t0)]
///   (the log law is not an LTI kernel, so superposition is an approximation; for t − t_k < t0 a step counts
///   with its t0 value, i.e. the sub-0.1 s transient is not modelled).
///
/// LTI alternative, a chain of Kelvin–Voigt elements [Croft, Shed & Devasia, J. Dyn. Sys. Meas. Control 123,
/// 35 (2001)]:
///   y = g0·u + Σ_i x_i,   c_i·ẋ_i + k_i·x_i = u   (x_c(s) = Σ_i u(s)/(k_i + c_i·s)),   τ_i = c_i/k_i
///   unit-step response r(t) = g0 + Σ_i (1/k_i)·(1 − e^{−t/τ_i}).
///   Units: u and y in the same unit (m in the stage, fed with the hysteresis output), so g0 and k_i are
///   dimensionless and c_i is in s; x_i in the unit of y. With u in V and y in m, k_i is in V/m and c_i in V·s/m.
///   `FitKelvinVoigtCreep` fits g0 and compliances 1/k_i >= 0 (non-negative least squares) for log-spaced τ_i to
///   the logarithmic law over [t0, t_end]; outside the window the chain saturates (t ≫ τ_max) or tends to g0
///   (t ≪ τ_min).
/// Sign convention: creep continues the motion of the step (γ > 0). Validity: small signal, after a step; the
/// hysteresis–creep coupling (Jung & Gweon 2000) is not modelled.

#include <array>
#include <span>

#include "actuators/piezo_status.h"

namespace nanoteleop::actuators {

/// Defaults: docs/models.md §12, γ = 0.015.
struct LogCreepParams {
  double creep_factor = 0.015;   ///< γ, dimensionless per decade, in [0, 0.1].
  double reference_time = 0.1;   ///< t0, s, > 0.

  /// Messages read "log_creep.creep_factor (0.5) must be in [0, 0.1]".
  void ValidateOrThrow() const;
};

/// One input step Δu at time t_k (s); Δu in the unit of the response.
struct CreepStep {
  double time = 0.0;
  double increment = 0.0;
};

/// 1 + γ·log10(max(elapsed, t0)/t0), dimensionless, for elapsed time since a step (s); 0 for elapsed < 0.
double CalcLogCreepFactor(const LogCreepParams& params, double elapsed) noexcept;

/// Σ_{t_k <= t} Δu_k·[1 + γ·log10(max(t − t_k, t0)/t0)]: the superposed step-history response at time t (s).
double CalcLogCreepResponse(const LogCreepParams& params, std::span<const CreepStep> steps, double time) noexcept;

inline constexpr int kMaxCreepElements = 24;

struct KelvinVoigtCreepParams {
  double instantaneous_gain = 1.0;                       ///< g0, dimensionless (unit of y per unit of u), >= 0.
  int element_count = 0;                                 ///< in [0, kMaxCreepElements].
  std::array<double, kMaxCreepElements> stiffness{};     ///< k_i, dimensionless (see header), > 0.
  std::array<double, kMaxCreepElements> damping{};       ///< c_i, s (see header), > 0.

  void ValidateOrThrow() const;
};

/// Element displacements x_i, unit of y; zero = relaxed.
struct KelvinVoigtCreepState {
  std::array<double, kMaxCreepElements> x{};
};

/// ẋ_i = (u − k_i·x_i)/c_i written to `derivative` (same layout as the state; unused entries set to 0).
void CalcKelvinVoigtCreepDerivative(const KelvinVoigtCreepParams& params, const KelvinVoigtCreepState& state,
                                    double input, KelvinVoigtCreepState* derivative) noexcept;

/// y = g0·u + Σ x_i.
double CalcKelvinVoigtCreepOutput(const KelvinVoigtCreepParams& params, const KelvinVoigtCreepState& state,
                                  double input) noexcept;

/// Unit-step response r(t) = g0 + Σ (1/k_i)(1 − e^{−t/τ_i}) for t >= 0 (s).
double CalcKelvinVoigtStepResponse(const KelvinVoigtCreepParams& params, double time) noexcept;

/// Exact zero-order-hold discretisation for a fixed step dt (s): x_i ← a_i·x_i + (1 − a_i)·u/k_i, a_i = e^{−dt/τ_i}.
/// Built once (validates, may throw); `Step` is noexcept and allocation-free. Several states can share it.
class KelvinVoigtCreepStepper {
 public:
  KelvinVoigtCreepStepper(const KelvinVoigtCreepParams& params, double time_step);

  /// Holds u over [t, t + dt], advances the state, writes y(t + dt) = g0·u + Σ x_i(t + dt) (may be null).
  PiezoStatus Step(double input, KelvinVoigtCreepState* state, double* output) const noexcept;

  const KelvinVoigtCreepParams& params() const { return params_; }
  double time_step() const { return time_step_; }

 private:
  KelvinVoigtCreepParams params_;
  double time_step_;
  std::array<double, kMaxCreepElements> decay_{};  // a_i
  std::array<double, kMaxCreepElements> gain_{};   // (1 − a_i)/k_i
};

struct KelvinVoigtFitOptions {
  double min_time_constant = 0.1;     ///< τ_1, s, > 0.
  double max_time_constant = 1000.0;  ///< τ_n, s, > τ_1.
  int elements_per_decade = 2;        ///< log-spaced τ; total count must be <= kMaxCreepElements.
  double fit_end = 1000.0;            ///< window [t0, fit_end], s, > t0.
  int samples_per_decade = 50;        ///< log-spaced fit samples, >= 2.
};

/// Fits g0 and the compliances 1/k_i (>= 0; elements with zero compliance are dropped) so that the unit-step
/// response follows 1 + γ·log10(t/t0) over the window in the least-squares sense. Setup-time: allocates, throws
/// common::ValidationError on bad options. γ = 0 returns g0 = 1 and no elements.
KelvinVoigtCreepParams FitKelvinVoigtCreep(const LogCreepParams& law, const KelvinVoigtFitOptions& options = {});

}  // namespace nanoteleop::actuators
