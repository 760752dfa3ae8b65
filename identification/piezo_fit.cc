// Ceres TU: piezo hysteresis (Bouc–Wen, numeric differentiation) and the linear piezo fits.
#include "identification/piezo_fit.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "actuators/piezo_least_squares.h"
#include "common/validation.h"
#include "identification/covariance.h"
#include "identification/fit_problem.h"

namespace nanoteleop::identification {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

void CheckSeries(std::span<const double> x, std::span<const double> y, int min_points, std::string_view struct_name,
                 std::string_view x_name, std::string_view x_unit, std::string_view y_name) {
  const common::Validator check(struct_name);
  check.Require(x.size() == y.size(), std::string(y_name) + ".size", static_cast<double>(y.size()), "",
                "equal to " + std::string(x_name) + ".size (" + std::to_string(x.size()) + ")");
  check.Require(static_cast<int>(x.size()) >= min_points, "points", static_cast<double>(x.size()), "",
                ">= " + std::to_string(min_points) + " (too few points)");
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) check.Finite(std::string(x_name) + "[" + std::to_string(i) + "]", x[i], x_unit);
    if (!std::isfinite(y[i])) check.Finite(std::string(y_name) + "[" + std::to_string(i) + "]", y[i], "m");
  }
}

/// Linear least squares y ≈ A·x with the solution given, columns `free` (others fixed at their value):
/// fills residuals, χ², stderr and correlation.
void SummarizeLinear(const Eigen::MatrixXd& a, const Eigen::VectorXd& y, const Eigen::VectorXd& x,
                     const std::vector<bool>& free, double noise_stddev, FitResult* result) {
  const Eigen::VectorXd r = a * x - y;
  result->residuals.assign(r.data(), r.data() + r.size());
  int p = 0;
  for (bool f : free) p += f ? 1 : 0;
  result->num_points = static_cast<int>(y.size());
  result->num_free = p;
  result->noise_known = noise_stddev > 0.0;
  const double unit = noise_stddev > 0.0 ? noise_stddev : 1.0;
  const int dof = result->num_points - p;
  result->reduced_chi_square = dof > 0 ? r.squaredNorm() / (unit * unit) / dof : 0.0;
  result->cost = 0.5 * r.squaredNorm() / (unit * unit);
  Eigen::MatrixXd af(a.rows(), p);
  for (Eigen::Index j = 0, k = 0; j < a.cols(); ++j) {
    if (free[static_cast<size_t>(j)]) af.col(k++) = a.col(j);
  }
  const std::vector<bool> identifiable = FindIdentifiableColumns(af);
  const Eigen::MatrixXd normal = af.transpose() * af;
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(normal);
  Eigen::MatrixXd covariance = cod.pseudoInverse() * (result->noise_known ? noise_stddev * noise_stddev
                                                                          : result->reduced_chi_square);
  result->covariance_ok = covariance.allFinite();
  result->rank_deficient = cod.rank() < p;
  result->covariance_method = result->rank_deficient ? "linear (pseudo-inverse, rank-deficient)" : "linear";
  result->correlation = CorrelationFromCovariance(covariance);
  for (Eigen::Index j = 0, k = 0; j < a.cols(); ++j) {
    FittedParameter& out = result->parameters[static_cast<size_t>(j)];
    if (!free[static_cast<size_t>(j)]) continue;
    out.stderr_ = std::sqrt(std::max(0.0, covariance(k, k)));
    out.identifiable = identifiable[static_cast<size_t>(k)];
    ++k;
  }
}

// ----- Bouc–Wen ------------------------------------------------------------------------------------------------

struct BoucWenCost {
  const double* voltage = nullptr;
  const double* displacement = nullptr;
  int count = 0;
  int first_fitted = 0;
  double scale[5] = {1, 1, 1, 1, 1};
  double center[5] = {0, 0, 0, 0, 0};
  double inv_unit = 1.0;

  bool operator()(const double* dp, const double* a, const double* b, const double* g, const double* x0,
                  double* residuals) const {
    actuators::BoucWenParams params;
    params.piezo_gain = center[0] + scale[0] * dp[0];
    params.a = center[1] + scale[1] * a[0];
    params.b = center[2] + scale[2] * b[0];
    params.gamma = center[3] + scale[3] * g[0];
    const double offset = center[4] + scale[4] * x0[0];
    if (!(params.piezo_gain > 0.0)) return false;
    actuators::BoucWenState state{0.0, voltage[0]};
    for (int i = 0; i < count; ++i) {
      double x = 0.0;
      actuators::UpdateBoucWen(params, voltage[i], &state, &x);
      if (i >= first_fitted) residuals[i - first_fitted] = (offset + x - displacement[i]) * inv_unit;
    }
    return true;
  }
};

}  // namespace

void BoucWenFitOptions::ValidateOrThrow() const {
  const common::Validator check("bouc_wen_fit");
  check.Require(first_fitted_sample >= 0, "first_fitted_sample", first_fitted_sample, "", ">= 0");
  check.NonNegative("noise_stddev", noise_stddev, "m");
  check.Require(min_points >= 6, "min_points", min_points, "", ">= 6");
  loss.ValidateOrThrow();
}

FitResult FitBoucWen(std::span<const double> voltage_V, std::span<const double> displacement_m,
                     const BoucWenFitOptions& options) {
  options.ValidateOrThrow();
  CheckSeries(voltage_V, displacement_m, options.min_points, "bouc_wen_fit", "voltage_V", "V", "displacement_m");
  const common::Validator check("bouc_wen_fit");
  const int n = static_cast<int>(voltage_V.size());
  check.Require(n - options.first_fitted_sample >= options.min_points, "fitted_points",
                n - options.first_fitted_sample, "", ">= min_points after first_fitted_sample");
  const auto [u_min, u_max] = std::minmax_element(voltage_V.begin(), voltage_V.end());
  const double range = *u_max - *u_min;
  check.Require(range > 0.0, "voltage_V.range", range, "V", "> 0 (constant input)");
  // Initial slope and offset from a straight line x = x0 + s·u.
  double mu = 0.0, mx = 0.0;
  for (int i = 0; i < n; ++i) {
    mu += voltage_V[static_cast<size_t>(i)];
    mx += displacement_m[static_cast<size_t>(i)];
  }
  mu /= n;
  mx /= n;
  double suu = 0.0, sux = 0.0, sxx = 0.0;
  for (int i = 0; i < n; ++i) {
    const double du = voltage_V[static_cast<size_t>(i)] - mu;
    const double dx = displacement_m[static_cast<size_t>(i)] - mx;
    suu += du * du;
    sux += du * dx;
    sxx += dx * dx;
  }
  const double slope = sux / suu;
  check.Require(slope > 0.0, "displacement_slope", slope, "m/V", "> 0 (displacement must grow with voltage)");
  const double stroke = std::sqrt(sxx / n) * 3.5 + 1e-30;
  const double a0 = 0.3;
  const double dp0 = slope;
  std::vector<internal::ScaledParameter> params;
  params.push_back(internal::MakeParameter("piezo_gain", "m/V", options.piezo_gain, dp0, dp0, 0.0, kInf, false,
                                           "bouc_wen_fit"));
  params.back().lower = std::max(params.back().lower, 1e-9 * dp0);
  params.push_back(internal::MakeParameter("a", "1", options.a, a0, 0.3, 0.0, kInf, false, "bouc_wen_fit"));
  params.push_back(internal::MakeParameter("b", "1/V", options.b, 2.0 / range, 2.0 / range, 0.0, kInf, false,
                                           "bouc_wen_fit"));
  params.push_back(internal::MakeParameter("gamma", "1/V", options.gamma, 1.0 / range, 1.0 / range, -kInf, kInf,
                                           false, "bouc_wen_fit"));
  params.push_back(internal::MakeParameter("offset", "m", options.offset, mx - slope * mu, 1e-3 * stroke, -kInf,
                                           kInf, true, "bouc_wen_fit"));
  const bool noise_known = options.noise_stddev > 0.0;
  const double unit = noise_known ? options.noise_stddev : stroke;
  auto* functor = new BoucWenCost;
  functor->voltage = voltage_V.data();
  functor->displacement = displacement_m.data();
  functor->count = n;
  functor->first_fitted = options.first_fitted_sample;
  for (int i = 0; i < 5; ++i) {
    functor->scale[i] = params[static_cast<size_t>(i)].scale;
    functor->center[i] = params[static_cast<size_t>(i)].center;
  }
  functor->inv_unit = 1.0 / unit;
  ceres::Problem problem;
  // The robust loss needs per-point blocks, impossible for a sequential simulation: reject it explicitly.
  check.Require(options.loss.kind == RobustLoss::kNone, "loss", 0.0, "",
                "none (the Bouc-Wen residual is one sequential block)");
  auto* cost = new ceres::NumericDiffCostFunction<BoucWenCost, ceres::CENTRAL, ceres::DYNAMIC, 1, 1, 1, 1, 1>(
      functor, ceres::TAKE_OWNERSHIP, n - options.first_fitted_sample);
  problem.AddResidualBlock(cost, nullptr, &params[0].theta, &params[1].theta, &params[2].theta, &params[3].theta,
                           &params[4].theta);
  FitResult result = internal::SolveAndSummarize(&problem, params, options.solver, unit, noise_known,
                                                 "piezo-bouc-wen");
  const double b = result.Value("b"), gamma = result.Value("gamma");
  result.derived.push_back(FittedParameter{"dissipative", std::abs(gamma) <= b ? 1.0 : 0.0, 0.0, "1", true, 0.0, 1.0});
  return result;
}

actuators::BoucWenParams ToBoucWenParams(const FitResult& result) {
  actuators::BoucWenParams p;
  p.piezo_gain = result.Value("piezo_gain");
  p.a = result.Value("a");
  p.b = result.Value("b");
  p.gamma = result.Value("gamma");
  return p;
}

// ----- Prandtl–Ishlinskii -------------------------------------------------------------------------------------

PrandtlIshlinskiiIdentification FitPrandtlIshlinskiiLog(std::span<const double> voltage_V,
                                                        std::span<const double> displacement_m,
                                                        const actuators::PrandtlIshlinskiiFitOptions& options,
                                                        double noise_stddev) {
  CheckSeries(voltage_V, displacement_m, 4, "prandtl_ishlinskii_fit", "voltage_V", "V", "displacement_m");
  common::Validator("prandtl_ishlinskii_fit").NonNegative("noise_stddev", noise_stddev, "m");
  PrandtlIshlinskiiIdentification out;
  const actuators::PrandtlIshlinskiiFit fit = actuators::FitPrandtlIshlinskii(voltage_V, displacement_m, options);
  out.params = fit.params;
  const int m = fit.params.operator_count;
  const int first = options.first_fitted_sample;
  const int rows = static_cast<int>(voltage_V.size()) - first;
  Eigen::MatrixXd a(rows, m + 1);
  Eigen::VectorXd y(rows);
  actuators::PrandtlIshlinskiiState state;
  for (int i = 0; i < static_cast<int>(voltage_V.size()); ++i) {
    const double u = voltage_V[static_cast<size_t>(i)];
    for (int j = 0; j < m; ++j) {
      state.play[static_cast<size_t>(j)] =
          actuators::UpdatePlayOperator(fit.params.thresholds[static_cast<size_t>(j)], u, state.play[static_cast<size_t>(j)]);
    }
    if (i < first) continue;
    a(i - first, 0) = u;
    for (int j = 0; j < m; ++j) a(i - first, j + 1) = state.play[static_cast<size_t>(j)];
    y(i - first) = displacement_m[static_cast<size_t>(i)];
  }
  Eigen::VectorXd x(m + 1);
  x(0) = fit.params.linear_weight;
  std::vector<bool> free(static_cast<size_t>(m + 1), true);
  FitResult& result = out.result;
  result.model = "piezo-prandtl-ishlinskii";
  result.converged = true;
  result.termination = "non-negative least squares (actuators::FitPrandtlIshlinskii)";
  result.parameters.push_back(FittedParameter{"linear_weight", x(0), 0.0, "m/V", false, -kInf, kInf});
  for (int j = 0; j < m; ++j) {
    x(j + 1) = fit.params.weights[static_cast<size_t>(j)];
    const bool at_zero = x(j + 1) <= 0.0;
    free[static_cast<size_t>(j + 1)] = !at_zero;
    FittedParameter w{"weight_" + std::to_string(j), x(j + 1), 0.0, "m/V", at_zero, 0.0, kInf};
    w.at_bound = at_zero;
    result.parameters.push_back(w);
  }
  SummarizeLinear(a, y, x, free, noise_stddev, &result);
  for (int j = 0; j < m; ++j) {
    const double r = fit.params.thresholds[static_cast<size_t>(j)];
    result.parameters.push_back(FittedParameter{"threshold_" + std::to_string(j), r, 0.0, "V", true, r, r});
  }
  return out;
}

// ----- creep ---------------------------------------------------------------------------------------------------

void LogCreepFitOptions::ValidateOrThrow() const {
  const common::Validator check("log_creep_fit");
  check.Positive("reference_time", reference_time, "s");
  check.Finite("step_time", step_time, "s");
  check.Finite("offset", offset, "m");
  check.NonNegative("noise_stddev", noise_stddev, "m");
  check.Require(min_points >= 3, "min_points", min_points, "", ">= 3");
}

FitResult FitLogCreep(std::span<const double> time_s, std::span<const double> displacement_m,
                      const LogCreepFitOptions& options) {
  options.ValidateOrThrow();
  CheckSeries(time_s, displacement_m, 2, "log_creep_fit", "time_s", "s", "displacement_m");
  std::vector<double> t, x;
  for (size_t i = 0; i < time_s.size(); ++i) {
    const double elapsed = time_s[i] - options.step_time;
    if (elapsed >= options.reference_time) {
      t.push_back(std::log10(elapsed / options.reference_time));
      x.push_back(displacement_m[i] - options.offset);
    }
  }
  const common::Validator check("log_creep_fit");
  check.Require(static_cast<int>(t.size()) >= options.min_points, "points_after_t0", static_cast<double>(t.size()),
                "", ">= " + std::to_string(options.min_points) + " (too few points after step_time + t0)");
  const auto rows = static_cast<Eigen::Index>(t.size());
  Eigen::MatrixXd a(rows, 2);
  Eigen::VectorXd y(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    a(i, 0) = 1.0;
    a(i, 1) = t[static_cast<size_t>(i)];
    y(i) = x[static_cast<size_t>(i)];
  }
  const Eigen::VectorXd coef = a.colPivHouseholderQr().solve(y);  // (α, β) = (ΔL0, ΔL0·γ)
  check.Require(coef(0) != 0.0, "step_amplitude", coef(0), "m", "!= 0 (no step)");
  FitResult linear;
  linear.parameters = {FittedParameter{"alpha", coef(0), 0.0, "m", false, -kInf, kInf},
                       FittedParameter{"beta", coef(1), 0.0, "m", false, -kInf, kInf}};
  SummarizeLinear(a, y, coef, {true, true}, options.noise_stddev, &linear);
  // Covariance of (α, β) back from the stderr and correlation, then γ = β/α by first-order propagation.
  const double sa = linear.parameters[0].stderr_, sb = linear.parameters[1].stderr_;
  const double cab = linear.correlation(0, 1) * sa * sb;
  const double alpha = coef(0), beta = coef(1);
  const double gamma = beta / alpha;
  const double dg_da = -beta / (alpha * alpha), dg_db = 1.0 / alpha;
  const double var_g = dg_da * dg_da * sa * sa + dg_db * dg_db * sb * sb + 2.0 * dg_da * dg_db * cab;
  FitResult result = linear;
  result.model = "piezo-creep-log";
  result.converged = true;
  result.termination = "linear least squares in (dL(t0), dL(t0)*gamma)";
  result.parameters = {
      FittedParameter{"step_amplitude", alpha, sa, "m", false, -kInf, kInf},
      FittedParameter{"creep_factor", gamma, std::sqrt(std::max(0.0, var_g)), "1", false, -kInf, kInf},
      FittedParameter{"reference_time", options.reference_time, 0.0, "s", true, options.reference_time,
                      options.reference_time},
      FittedParameter{"step_time", options.step_time, 0.0, "s", true, options.step_time, options.step_time},
      FittedParameter{"offset", options.offset, 0.0, "m", true, options.offset, options.offset}};
  const double corr = (dg_da * cab + dg_db * sb * sb) / (sa * std::sqrt(std::max(var_g, 1e-300)));
  result.correlation = Eigen::MatrixXd::Identity(2, 2);
  result.correlation(0, 1) = result.correlation(1, 0) = sa > 0.0 ? corr : 0.0;
  return result;
}

void KelvinVoigtStepFitOptions::ValidateOrThrow() const {
  const common::Validator check("kelvin_voigt_fit");
  check.Require(std::isfinite(step_amplitude) && step_amplitude != 0.0, "step_amplitude", step_amplitude, "",
                "finite and != 0");
  check.Finite("step_time", step_time, "s");
  check.Finite("offset", offset, "");
  check.Positive("min_time_constant", min_time_constant, "s");
  check.GreaterThan("max_time_constant", max_time_constant, "s", min_time_constant, "min_time_constant");
  check.Require(elements_per_decade >= 1, "elements_per_decade", elements_per_decade, "", ">= 1");
  const int count = ElementCount();
  check.Require(count <= actuators::kMaxCreepElements, "elements", count, "",
                "<= " + std::to_string(actuators::kMaxCreepElements));
}

int KelvinVoigtStepFitOptions::ElementCount() const {
  // 1e-9 keeps a τ_max that is an exact grid point (e.g. 0.1 s … 1000 s) on the grid despite rounding of log10.
  return static_cast<int>(std::floor(std::log10(max_time_constant / min_time_constant) * elements_per_decade + 1e-9)) +
         1;
}

KelvinVoigtIdentification FitKelvinVoigtStepResponse(std::span<const double> time_s,
                                                     std::span<const double> displacement,
                                                     const KelvinVoigtStepFitOptions& options) {
  options.ValidateOrThrow();
  CheckSeries(time_s, displacement, 3, "kelvin_voigt_fit", "time_s", "s", "displacement");
  const int count = options.ElementCount();
  std::vector<double> tau(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    tau[static_cast<size_t>(i)] =
        options.min_time_constant * std::pow(10.0, static_cast<double>(i) / options.elements_per_decade);
  }
  std::vector<size_t> rows_used;
  for (size_t i = 0; i < time_s.size(); ++i) {
    if (time_s[i] >= options.step_time) rows_used.push_back(i);
  }
  common::Validator("kelvin_voigt_fit")
      .Require(static_cast<int>(rows_used.size()) > count + 1, "points_after_step", static_cast<double>(rows_used.size()),
               "", "> elements + 1");
  const auto rows = static_cast<Eigen::Index>(rows_used.size());
  Eigen::MatrixXd a(rows, count + 1);
  Eigen::VectorXd y(rows);
  const double du = options.step_amplitude;
  for (Eigen::Index r = 0; r < rows; ++r) {
    const size_t i = rows_used[static_cast<size_t>(r)];
    const double t = time_s[i] - options.step_time;
    a(r, 0) = du;
    for (int j = 0; j < count; ++j) a(r, j + 1) = du * (1.0 - std::exp(-t / tau[static_cast<size_t>(j)]));
    y(r) = displacement[i] - options.offset;
  }
  const actuators::internal::LeastSquaresResult ls = actuators::internal::SolveNonNegativeLeastSquares(a, y);
  KelvinVoigtIdentification out;
  out.params.instantaneous_gain = ls.solution(0);
  FitResult& result = out.result;
  result.model = "piezo-creep-kelvin-voigt";
  result.converged = ls.converged;
  result.termination = "non-negative least squares (Lawson-Hanson)";
  std::vector<bool> free(static_cast<size_t>(count + 1), true);
  FittedParameter g0{"instantaneous_gain", ls.solution(0), 0.0, "1", false, 0.0, kInf};
  free[0] = ls.solution(0) > 0.0;
  g0.fixed = g0.at_bound = !free[0];
  result.parameters.push_back(g0);
  for (int j = 0; j < count; ++j) {
    const double c = ls.solution(j + 1);
    const bool positive = c > 0.0;
    free[static_cast<size_t>(j + 1)] = positive;
    FittedParameter p{"compliance_" + std::to_string(j), c, 0.0, "1", !positive, 0.0, kInf};
    p.at_bound = !positive;
    result.parameters.push_back(p);
    if (positive) {
      const int k = out.params.element_count++;
      out.params.stiffness[static_cast<size_t>(k)] = 1.0 / c;
      out.params.damping[static_cast<size_t>(k)] = tau[static_cast<size_t>(j)] / c;
    }
  }
  SummarizeLinear(a, y, ls.solution, free, 0.0, &result);
  for (int j = 0; j < count; ++j) {
    result.parameters.push_back(FittedParameter{"time_constant_" + std::to_string(j), tau[static_cast<size_t>(j)], 0.0,
                                                "s", true, tau[static_cast<size_t>(j)], tau[static_cast<size_t>(j)]});
  }
  result.parameters.push_back(FittedParameter{"input_step", du, 0.0, "", true, du, du});
  result.parameters.push_back(
      FittedParameter{"step_time", options.step_time, 0.0, "s", true, options.step_time, options.step_time});
  result.parameters.push_back(FittedParameter{"offset", options.offset, 0.0, "", true, options.offset, options.offset});
  return out;
}

}  // namespace nanoteleop::identification
