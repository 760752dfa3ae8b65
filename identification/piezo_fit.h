#pragma once
/// Identification of open-loop piezo models from lab logs (docs/models.md §6; actuators/piezo_hysteresis.h,
/// actuators/piezo_creep.h).
///
/// `piezo-bouc-wen`: d_p (m/V), A, B (1/V), Γ (1/V) and a displacement offset x0 (m) from a voltage–displacement
///   log, by simulating actuators::UpdateBoucWen along the logged input inside the residual:
///     x_i = x0 + d_p·u_i − h_i,   h from the exact monotone-segment update, virgin (h = 0) at the first sample.
///   The residual is a sequential simulation (not per-point), so it is one residual block differentiated by
///   ceres::NumericDiffCostFunction (central differences). Bounds: d_p > 0, A >= 0, B >= 0; the dissipativity
///   condition |Γ| <= B is reported (derived "dissipative" = 1/0), not enforced. Samples before
///   `first_fitted_sample` only drive the state (warm-up). Initial guess: d_p = slope of x against u, A = 0.3,
///   B = 2/ΔU, Γ = 1/ΔU (ΔU the input range; the V14 shape).
/// `piezo-prandtl-ishlinskii`: weights by non-negative least squares (actuators::FitPrandtlIshlinskii); the
///   standard errors come from the linear least-squares covariance s²(AᵀA)⁻¹ restricted to the weights that are
///   not at their zero bound (those are reported fixed, stderr 0).
/// `piezo-creep` (log law): x(t) = x0 + ΔL(t0)·[1 + γ·log10((t − t_s)/t0)] for t − t_s >= t0. With t_s and t0
///   given the model is linear in (ΔL(t0), ΔL(t0)·γ); solved exactly by linear least squares, stderr of γ by
///   first-order propagation. t0 is a convention, not a fit parameter: ΔL(t0) and γ absorb any change of it
///   (a + b·log10 t has two identifiable coefficients). Points with t − t_s < t0 are ignored.
/// `piezo-creep` (Kelvin–Voigt chain, actuators/piezo_creep.h): the response to an input step Δu at t_s,
///     y(t) = y0 + Δu·[g0 + Σ_i C_i·(1 − e^{−(t − t_s)/τ_i})]   for t >= t_s,   C_i = 1/k_i (compliance),
///   with τ_i = τ_min·10^{i/n} (n per decade, i = 0 … while τ_i <= τ_max) fixed and g0, C_i >= 0 fitted by
///   non-negative least squares (Lawson–Hanson) directly to the measured step response
///   (actuators::FitKelvinVoigtCreep fits the log law instead). Standard errors: the active-set covariance,
///   s²·(A_FᵀA_F)⁻¹ over the free (positive) columns F with s² = Σr²/(N − |F|) — exact for the free set when it
///   is the set of the truth; an element at its bound 0 is reported fixed with stderr 0 (none: its one-sided
///   uncertainty is not a Gaussian stderr). Units: g0 and C_i in unit of y per unit of Δu (1 when both are m,
///   the stage's form); y0 (`offset`) fixed, the level before the step. Validity: a single step from rest.
/// Units: input u in V (any unit works), output x in m. Refusals (common::ValidationError): non-finite samples,
///   size mismatch, too few samples, bad options.

#include <span>

#include "actuators/piezo_creep.h"
#include "actuators/piezo_hysteresis.h"
#include "identification/fit_options.h"
#include "identification/fit_result.h"

namespace nanoteleop::identification {

struct BoucWenFitOptions {
  ParameterSetting piezo_gain{};  ///< d_p, m/V.
  ParameterSetting a{};           ///< A.
  ParameterSetting b{};           ///< B, 1/V.
  ParameterSetting gamma{};       ///< Γ, 1/V.
  ParameterSetting offset{};      ///< x0, m (displacement at zero input and zero h).
  int first_fitted_sample = 0;
  LossOptions loss{};
  double noise_stddev = 0.0;  ///< m (0 = unknown).
  int min_points = 20;
  SolverSettings solver{};

  void ValidateOrThrow() const;
};

/// Parameters: piezo_gain (m/V), a (1), b (1/V), gamma (1/V), offset (m); derived: dissipative (1 or 0).
FitResult FitBoucWen(std::span<const double> voltage_V, std::span<const double> displacement_m,
                     const BoucWenFitOptions& options);
/// The fitted parameters as the actuators struct.
actuators::BoucWenParams ToBoucWenParams(const FitResult& result);

struct PrandtlIshlinskiiIdentification {
  actuators::PrandtlIshlinskiiParams params;
  FitResult result;  ///< linear_weight (m/V), weight_<i> (m/V), threshold_<i> (V, fixed).
};

/// NNLS fit with stderrs (file comment). `noise_stddev` (m) > 0 declares the noise.
PrandtlIshlinskiiIdentification FitPrandtlIshlinskiiLog(std::span<const double> voltage_V,
                                                        std::span<const double> displacement_m,
                                                        const actuators::PrandtlIshlinskiiFitOptions& options = {},
                                                        double noise_stddev = 0.0);

struct LogCreepFitOptions {
  double reference_time = 0.1;  ///< t0, s (> 0).
  double step_time = 0.0;       ///< t_s, s.
  double offset = 0.0;          ///< x0, m (level before the step; fixed).
  double noise_stddev = 0.0;    ///< m (0 = unknown).
  int min_points = 5;

  void ValidateOrThrow() const;
};

/// Parameters: step_amplitude ΔL(t0) (m), creep_factor γ (1); fixed: reference_time, step_time, offset.
FitResult FitLogCreep(std::span<const double> time_s, std::span<const double> displacement_m,
                      const LogCreepFitOptions& options = {});

struct KelvinVoigtStepFitOptions {
  double step_amplitude = 1.0;   ///< Δu of the input step (unit of u), != 0.
  double step_time = 0.0;        ///< s; samples before it are ignored.
  double offset = 0.0;           ///< output before the step (unit of y).
  double min_time_constant = 0.1;
  double max_time_constant = 1000.0;
  int elements_per_decade = 2;   ///< total <= actuators::kMaxCreepElements.

  void ValidateOrThrow() const;
  /// Number of chain elements of the τ grid: floor(n·log10(τ_max/τ_min)) + 1 (τ range not validated here).
  int ElementCount() const;
};

struct KelvinVoigtIdentification {
  actuators::KelvinVoigtCreepParams params;
  /// instantaneous_gain g0, compliance_<i> (1/k_i), then fixed: time_constant_<i> (s), input_step Δu,
  /// step_time (s), offset y0. Residuals model − data per sample at or after the step.
  FitResult result;
};

KelvinVoigtIdentification FitKelvinVoigtStepResponse(std::span<const double> time_s,
                                                     std::span<const double> displacement,
                                                     const KelvinVoigtStepFitOptions& options = {});

}  // namespace nanoteleop::identification
