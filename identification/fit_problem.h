#pragma once
/// Internal machinery shared by the Ceres fits (not a public API; includes Ceres, so only the fit TUs include
/// it): scaled parameters, loss construction, solve + covariance + FitResult assembly.
///
/// Scaling: every parameter is solved for as θ with value = center + scale·θ (SI), chosen by the fit so that
/// θ = O(1) and the Ceres tolerances (relative step, absolute gradient) mean the same thing for a modulus in Pa
/// and a contact point in m. Residuals are likewise divided by a `residual_unit` (the noise σ when known, else a
/// data scale), so the solver sees O(1) numbers; FitResult.residuals are multiplied back.

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "identification/fit_options.h"
#include "identification/fit_result.h"

namespace nanoteleop::identification::internal {

struct ScaledParameter {
  std::string name;
  std::string unit;
  double center = 0.0;   ///< SI.
  double scale = 1.0;    ///< SI per unit θ, > 0.
  double theta = 0.0;    ///< Internal value (Ceres parameter block of size 1).
  bool fixed = false;
  double lower = -std::numeric_limits<double>::infinity();  ///< SI.
  /// False: `lower` is reported (at_bound) but not given to Ceres, because the cost functions reject values below
  /// it themselves (return false) — a bound-free problem avoids Ceres' projected line search.
  bool solver_enforces_lower = true;
  double upper = std::numeric_limits<double>::infinity();   ///< SI.

  double Value() const { return center + scale * theta; }
  void SetValue(double v) { theta = (v - center) / scale; }
};

/// Builds a parameter from a user setting: value from the setting or `automatic`, bounds = intersection of
/// the user's and the model's. Throws common::ValidationError for a non-finite fixed value, empty bounds or
/// an initial value outside them (after clamping the automatic guess into the bounds).
ScaledParameter MakeParameter(std::string name, std::string unit, const ParameterSetting& setting, double automatic,
                              double scale, double model_lower, double model_upper, bool centered,
                              std::string_view struct_name);

/// The Ceres loss for `options`, its scale divided by `residual_unit`; nullptr for kNone. Ownership passes to
/// the problem (the default Problem options take ownership).
ceres::LossFunction* MakeLoss(const LossOptions& options, double residual_unit);

/// Marks fixed blocks constant and sets bounds (θ space). Call after all residual blocks were added.
void ConfigureParameters(ceres::Problem* problem, std::vector<ScaledParameter>& parameters);

/// Levenberg–Marquardt, DENSE_NORMAL_CHOLESKY (p × p normal equations), single-threaded, silent.
ceres::Solver::Options MakeSolverOptions(const SolverSettings& settings);

/// Solves, then fills a FitResult: parameters (value, stderr, flags), correlation, residuals (× residual_unit),
/// reduced χ², covariance (scaled by χ²_red unless noise_known). `residual_weights` (may be empty) are the
/// per-residual divisors already applied inside the cost functions, in residual_unit (so the stored residual
/// is r·residual_unit·weight). `point_residuals`, when given, replaces the problem's residual vector in the
/// result (residuals, N, χ²) by one residual per data point at the solution, in residual_unit: for problems whose
/// residual blocks lump several points into fewer residuals with the same cost, gradient and JᵀJ.
FitResult SolveAndSummarize(ceres::Problem* problem, std::vector<ScaledParameter>& parameters,
                            const SolverSettings& settings, double residual_unit, bool noise_known,
                            std::string model,
                            const std::function<std::vector<double>()>& point_residuals = {});

/// Fills `result` (parameters, correlation, stderr) from a θ-space covariance of the free parameters, scaled
/// by `variance_scale`.
void FillParameters(const std::vector<ScaledParameter>& parameters, const Eigen::MatrixXd& theta_covariance,
                    double variance_scale, const std::vector<bool>& identifiable, FitResult* result);

}  // namespace nanoteleop::identification::internal
