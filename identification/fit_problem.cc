#include "identification/fit_problem.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/enum_names.h"
#include "common/validation.h"
#include "identification/covariance.h"

namespace nanoteleop::identification {

namespace {

constexpr common::NameTable<RobustLoss, 4> kRobustLossNames = {{
    {RobustLoss::kNone, "none"},
    {RobustLoss::kHuber, "huber"},
    {RobustLoss::kCauchy, "cauchy"},
    {RobustLoss::kSoftL1, "soft_l1"},
}};

}  // namespace

std::string_view ToString(RobustLoss loss) { return common::NameOf(kRobustLossNames, loss); }

RobustLoss ParseRobustLoss(std::string_view name) { return common::ParseName(kRobustLossNames, "fit.loss", name); }

void LossOptions::ValidateOrThrow() const {
  if (kind != RobustLoss::kNone) common::Validator("fit.loss").Positive("scale", scale, "");
}

namespace internal {

ScaledParameter MakeParameter(std::string name, std::string unit, const ParameterSetting& setting, double automatic,
                              double scale, double model_lower, double model_upper, bool centered,
                              std::string_view struct_name) {
  const common::Validator check(struct_name);
  ScaledParameter p;
  p.name = std::move(name);
  p.unit = std::move(unit);
  p.fixed = setting.fixed;
  p.lower = std::max(setting.lower, model_lower);
  p.upper = std::min(setting.upper, model_upper);
  const std::string field = p.name;
  if (std::isnan(setting.lower) || std::isnan(setting.upper) || !(p.lower <= p.upper)) {
    check.Require(false, field + ".lower", setting.lower, p.unit, "<= upper bound (" +
                  common::FormatQuantity(p.upper, p.unit) + ") and within the model's range");
  }
  double value = std::isnan(setting.value) ? automatic : setting.value;
  if (setting.fixed) {
    check.Finite(field, value, p.unit);
  } else {
    if (!std::isfinite(value)) value = automatic;
    check.Finite(field + " (initial guess)", value, p.unit);
    if (std::isnan(setting.value)) value = std::clamp(value, p.lower, p.upper);
    check.InClosedRange(field + " (initial guess)", value, p.unit, p.lower, p.upper);
  }
  p.scale = scale > 0.0 && std::isfinite(scale) ? scale : (value != 0.0 ? std::abs(value) : 1.0);
  p.center = centered ? value : 0.0;
  p.SetValue(value);
  return p;
}

ceres::LossFunction* MakeLoss(const LossOptions& options, double residual_unit) {
  options.ValidateOrThrow();
  const double c = options.scale / residual_unit;
  switch (options.kind) {
    case RobustLoss::kNone:
      return nullptr;
    case RobustLoss::kHuber:
      return new ceres::HuberLoss(c);
    case RobustLoss::kCauchy:
      return new ceres::CauchyLoss(c);
    case RobustLoss::kSoftL1:
      return new ceres::SoftLOneLoss(c);
  }
  return nullptr;
}

void ConfigureParameters(ceres::Problem* problem, std::vector<ScaledParameter>& parameters) {
  for (ScaledParameter& p : parameters) {
    if (!problem->HasParameterBlock(&p.theta)) continue;
    if (p.fixed) {
      problem->SetParameterBlockConstant(&p.theta);
      continue;
    }
    if (std::isfinite(p.lower) && p.solver_enforces_lower) problem->SetParameterLowerBound(&p.theta, 0, (p.lower - p.center) / p.scale);
    if (std::isfinite(p.upper)) problem->SetParameterUpperBound(&p.theta, 0, (p.upper - p.center) / p.scale);
  }
}

ceres::Solver::Options MakeSolverOptions(const SolverSettings& settings) {
  ceres::Solver::Options options;
  // JᵀJ is p × p with p <= 5 here: forming it costs one pass over J, while DENSE_QR copies and factors the whole
  // N × p Jacobian every iteration (for N = 10 000 that allocation alone page-faults on every step). The
  // parameters are scaled to O(1) (fit_problem.h), so squaring the condition number is harmless.
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.max_num_iterations = settings.max_iterations;
  options.function_tolerance = settings.function_tolerance;
  options.parameter_tolerance = settings.parameter_tolerance;
  options.gradient_tolerance = settings.gradient_tolerance;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

void FillParameters(const std::vector<ScaledParameter>& parameters, const Eigen::MatrixXd& theta_covariance,
                    double variance_scale, const std::vector<bool>& identifiable, FitResult* result) {
  result->parameters.clear();
  Eigen::Index free_index = 0;
  const Eigen::Index n_free = theta_covariance.rows();
  for (const ScaledParameter& p : parameters) {
    FittedParameter out;
    out.name = p.name;
    out.unit = p.unit;
    out.value = p.Value();
    out.fixed = p.fixed;
    out.lower = p.lower;
    out.upper = p.upper;
    if (!p.fixed) {
      const double tol = 1e-9 * p.scale;
      out.at_bound = (std::isfinite(p.lower) && out.value - p.lower <= tol) ||
                     (std::isfinite(p.upper) && p.upper - out.value <= tol);
      if (free_index < n_free) {
        const double var = theta_covariance(free_index, free_index) * variance_scale;
        out.stderr_ = var > 0.0 ? p.scale * std::sqrt(var) : 0.0;
        if (static_cast<size_t>(free_index) < identifiable.size()) {
          out.identifiable = identifiable[static_cast<size_t>(free_index)];
        }
      }
      ++free_index;
    }
    result->parameters.push_back(std::move(out));
  }
  result->correlation =
      n_free > 0 ? CorrelationFromCovariance(theta_covariance) : Eigen::MatrixXd::Identity(0, 0);
}

FitResult SolveAndSummarize(ceres::Problem* problem, std::vector<ScaledParameter>& parameters,
                            const SolverSettings& settings, double residual_unit, bool noise_known,
                            std::string model,
                            const std::function<std::vector<double>()>& point_residuals) {
  ConfigureParameters(problem, parameters);
  ceres::Solver::Summary summary;
  ceres::Solve(MakeSolverOptions(settings), problem, &summary);

  FitResult result;
  result.model = std::move(model);
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.termination = summary.BriefReport();
  result.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  result.cost = summary.final_cost;
  result.noise_known = noise_known;

  ceres::Problem::EvaluateOptions eval;
  eval.apply_loss_function = false;
  std::vector<double> raw;
  if (point_residuals) {
    raw = point_residuals();
  } else {
    problem->Evaluate(eval, nullptr, &raw, nullptr, nullptr);
  }
  double sum_sq = 0.0;
  for (double r : raw) sum_sq += r * r;
  std::vector<double*> free_blocks;
  for (ScaledParameter& p : parameters) {
    if (!p.fixed && problem->HasParameterBlock(&p.theta)) free_blocks.push_back(&p.theta);
  }
  result.num_points = static_cast<int>(raw.size());
  result.num_free = static_cast<int>(free_blocks.size());
  const int dof = result.num_points - result.num_free;
  result.reduced_chi_square = dof > 0 ? sum_sq / dof : 0.0;
  result.residuals.resize(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) result.residuals[i] = raw[i] * residual_unit;

  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(result.num_free, result.num_free);
  std::vector<bool> identifiable(free_blocks.size(), true);
  if (settings.compute_covariance) {
    CovarianceEstimate estimate = EstimateCovariance(problem, free_blocks);
    result.covariance_ok = estimate.ok;
    result.rank_deficient = estimate.rank_deficient;
    result.covariance_method = estimate.method;
    identifiable = estimate.identifiable;
    if (estimate.ok) covariance = estimate.covariance;
  } else {
    result.covariance_method = "skipped";
  }
  const double variance_scale = noise_known ? 1.0 : result.reduced_chi_square;
  FillParameters(parameters, covariance, variance_scale, identifiable, &result);
  return result;
}

}  // namespace internal
}  // namespace nanoteleop::identification
