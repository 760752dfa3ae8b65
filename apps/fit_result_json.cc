// identification::FitResult as JSON and table columns (fit_result_json.h).
#include "apps/fit_result_json.h"

#include <cmath>
#include <vector>

#include "common/unit_suffix.h"

namespace nanoteleop::apps {

using identification::FitResult;
using identification::FittedParameter;

nlohmann::json JsonNumber(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string ParameterColumnName(const FittedParameter& parameter) {
  return parameter.name + common::UnitSuffix(parameter.unit);
}

void AddFitResult(const FitResult& fit, nlohmann::json* json) {
  nlohmann::json& j = *json;
  nlohmann::json parameters = nlohmann::json::object();
  for (const auto* list : {&fit.parameters, &fit.derived}) {
    for (const FittedParameter& p : *list) {
      const std::string column = ParameterColumnName(p);
      j[column] = JsonNumber(p.value);
      j[column + "_stderr"] = JsonNumber(p.stderr_);
      parameters[p.name] = {{"value", JsonNumber(p.value)}, {"stderr", JsonNumber(p.stderr_)},
                            {"unit", p.unit},               {"fixed", p.fixed},
                            {"lower", JsonNumber(p.lower)}, {"upper", JsonNumber(p.upper)},
                            {"at_bound", p.at_bound},       {"identifiable", p.identifiable}};
    }
  }
  j["parameters"] = parameters;
  nlohmann::json names = nlohmann::json::array();
  for (const FittedParameter& p : fit.parameters) {
    if (!p.fixed) names.push_back(p.name);
  }
  nlohmann::json matrix = nlohmann::json::array();
  for (Eigen::Index r = 0; r < fit.correlation.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < fit.correlation.cols(); ++c) row.push_back(JsonNumber(fit.correlation(r, c)));
    matrix.push_back(row);
  }
  j["correlation"] = {{"parameters", names}, {"matrix", matrix}};
  j["reduced_chi_square"] = JsonNumber(fit.reduced_chi_square);
  j["num_points"] = fit.num_points;
  j["num_free"] = fit.num_free;
  j["iterations"] = fit.iterations;
  j["converged"] = fit.converged;
  j["noise_known"] = fit.noise_known;
  j["covariance_ok"] = fit.covariance_ok;
  j["covariance_method"] = fit.covariance_method;
  j["termination"] = fit.termination;
}

}  // namespace nanoteleop::apps
