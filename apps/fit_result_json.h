#pragma once
/// identification::FitResult as JSON and as table columns, one form for every model of `nanoteleop identify`
/// (docs/identify.md, "Outputs").

#include <string>

#include <nlohmann/json.hpp>

#include "identification/fit_result.h"

namespace nanoteleop::apps {

/// A finite number, or null (JSON has no NaN or infinity).
nlohmann::json JsonNumber(double value);

/// "<name>_<unit>" with the unit written for a column name: "/" as "_per_", "1/V" as "per_V", "²"/"³" as 2/3,
/// "^", "*" and spaces dropped, no suffix for a dimensionless "1" or "" ("work_of_adhesion_J_per_m2").
std::string ParameterColumnName(const identification::FittedParameter& parameter);

/// Adds the fit to `json`: every parameter and derived quantity as "<column name>" and "<column name>_stderr";
/// `parameters`, by name, with value, stderr, unit, fixed, lower, upper, at_bound and identifiable; `correlation`
/// (the free parameters' names and matrix); and reduced_chi_square, num_points, num_free, iterations, converged,
/// noise_known, covariance_ok, covariance_method, termination.
void AddFitResult(const identification::FitResult& fit, nlohmann::json* json);

}  // namespace nanoteleop::apps
