// `nanoteleop identify scenario`: scenario keys fitted to logged data by simulation (docs/identify.md).
#include "apps/identify_scenario.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/commands.h"
#include "apps/fit_result_json.h"
#include "apps/plotting.h"
#include "identification/option_message.h"
#include "apps/scenario_fit_arguments.h"
#include "calibration/scenario_fit.h"
#include "common/quantity.h"
#include "common/validation.h"
#include "runner/runner.h"

namespace nanoteleop::apps {
namespace {

// The scenario fit's options (calibration/scenario_fit.cc names them by field) as this command's flags.
std::string ScenarioFitFlag(const std::string& field) {
  static const std::map<std::string, std::string> flags = {
      {"ScenarioFitOptions.free", "--free"},
      {"ScenarioFitOptions.matches", "--match"},
      {"ScenarioFitOptions.abscissa", "--match-by"},
      {"ScenarioFitOptions.segment", "--segment"},
      {"ScenarioFitOptions.range_low/range_high", "--match-range"},
      {"ScenarioFitOptions.loss_scale_sigmas", "--loss"},
  };
  const auto it = flags.find(field);
  return it == flags.end() ? field : it->second;
}

std::string Format(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

// "LOW:HIGH" in the abscissa's dimension (from its column's unit suffix).
void ParseRange(const std::string& text, const std::string& abscissa_column, calibration::ScenarioFitOptions* fit) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    throw config::ScenarioError("--match-range " + text + ": must read LOW:HIGH, e.g. \"5 nm:60 nm\"");
  }
  common::Dimension dimension = common::dimensions::kDimensionless;
  if (abscissa_column.ends_with("_m")) dimension = common::dimensions::kLength;
  if (abscissa_column.ends_with("_s")) dimension = common::dimensions::kTime;
  if (abscissa_column.ends_with("_N")) dimension = common::dimensions::kForce;
  try {
    const std::string low = text.substr(0, colon), high = text.substr(colon + 1);
    if (!low.empty()) fit->range_low = common::ParseQuantityAs(low, dimension, "--match-range");
    if (!high.empty()) fit->range_high = common::ParseQuantityAs(high, dimension, "--match-range");
  } catch (const common::QuantityError& error) {
    throw config::ScenarioError(error.what());
  }
}

nlohmann::json ToJson(const calibration::ScenarioFitResult& result, const calibration::ScenarioFitOptions& fit,
                      const IdentifyScenarioOptions& options) {
  const identification::FitResult& f = result.fit;
  nlohmann::json j;
  j["file"] = options.data.front();
  j["model"] = "scenario";
  AddFitResult(f, &j);
  nlohmann::json matches = nlohmann::json::array();
  for (std::size_t m = 0; m < fit.matches.size(); ++m) {
    matches.push_back({{"simulated", fit.matches[m].simulated_column},
                       {"column", fit.matches[m].data_column},
                       {"sigma", JsonNumber(result.sigma[m])},
                       {"sigma_given", fit.matches[m].sigma.has_value()},
                       {"rms_residual", JsonNumber(result.rms_residual[m])}});
  }
  j["matches"] = matches;
  nlohmann::json jumps = nlohmann::json::array();
  for (const auto& jump : result.jumps) {
    jumps.push_back({{"match", fit.matches[static_cast<std::size_t>(jump.match)].simulated_column},
                     {"segment", jump.segment},
                     {"data_position", JsonNumber(jump.data_position)},
                     {"simulated_position", JsonNumber(jump.simulated_position)},
                     {"data_step", JsonNumber(jump.data_step)},
                     {"normalized_residual", JsonNumber(jump.normalized_residual)}});
  }
  j["jumps"] = jumps;
  j["warnings"] = result.warnings;
  j["match_by"] = fit.abscissa.simulated_column;
  j["masked_points"] = result.masked_points;
  j["evaluations"] = result.evaluations;
  j["wall_time_s"] = result.wall_time_s;
  j["fitted_scenario"] = options.out.empty() ? nlohmann::json(nullptr) : nlohmann::json(options.out);
  return j;
}

void WritePlot(const calibration::ScenarioFitResult& result, const calibration::ScenarioFitOptions& fit,
               const std::string& plot_path, const std::string& data_name, std::ostream& err) {
  const std::string table = plot_path + ".csv";
  {
    std::ofstream out(table);
    if (!out) {
      err << "nanoteleop: warning: " << table << ": cannot write the plot data\n";
      return;
    }
    out << "match,segment,abscissa,data,simulated,residual,used\n";
    for (const auto& p : result.series) {
      out << fit.matches[static_cast<std::size_t>(p.match)].simulated_column << "," << p.segment << ","
          << Format(p.abscissa) << "," << Format(p.data) << "," << Format(p.simulated) << "," << Format(p.residual)
          << "," << (p.used ? 1 : 0) << "\n";
    }
  }
  std::string title = "scenario fit of " + data_name + ":";
  for (const auto& p : result.fit.parameters) title += " " + p.name + " = " + common::FormatQuantity(p.value, p.unit);
  const PlotResult plot =
      RunPlotScript("plot_fit_scenario.py", {table, plot_path, "--title", title, "--xlabel", fit.abscissa.simulated_column});
  std::remove(table.c_str());
  if (!plot.written) err << "nanoteleop: warning: " << plot.warning << "\n";
}

}  // namespace

int RunIdentifyScenario(const IdentifyScenarioOptions& options, std::ostream& out, std::ostream& err) {
  if (options.data.size() != 1) {
    throw config::ScenarioError("identify scenario: give exactly one data file (got " +
                                std::to_string(options.data.size()) + ")");
  }
  const config::Scenario scenario = LoadScenarioWithSets(options.scenario_path, options.sets);
  calibration::ScenarioFitOptions fit;
  fit.data_path = options.data.front();
  for (const auto& text : options.frees) fit.free.push_back(ParseFreeKey(scenario, text));
  for (const auto& text : options.matches) fit.matches.push_back(ParseMatch(text));
  if (!options.match_by.empty()) fit.abscissa = ParseMatchBy(options.match_by);
  fit.segment = options.segment;
  fit.segment_column = options.segment_column;
  if (!options.match_range.empty()) ParseRange(options.match_range, fit.abscissa.simulated_column, &fit);
  fit.mask_jumps = !options.no_jump_mask;
  if (!options.loss.empty()) fit.loss = identification::ParseRobustLoss(options.loss);

  const calibration::ScenarioFitResult result = [&] {
    try {
      return calibration::FitScenario(scenario, fit);
    } catch (const identification::OptionError& error) {
      throw common::ValidationError(error.message().Render(ScenarioFitFlag));
    }
  }();
  if (!options.out.empty()) runner::WriteFileAtomically(options.out, result.fitted_yaml);

  const std::string data_name = std::filesystem::path(fit.data_path).filename().string();
  if (options.json) {
    out << ToJson(result, fit, options).dump(2) << "\n";
  } else {
    out << data_name << ": scenario\n" << result.fit.Format();
    if (result.fit.correlation.rows() > 1) {
      out << "correlation:\n";
      for (Eigen::Index r = 0; r < result.fit.correlation.rows(); ++r) {
        out << "  " << result.fit.parameters[static_cast<std::size_t>(r)].name << ":";
        for (Eigen::Index c = 0; c < result.fit.correlation.cols(); ++c) out << " " << Format(result.fit.correlation(r, c));
        out << "\n";
      }
    }
    for (std::size_t m = 0; m < fit.matches.size(); ++m) {
      out << "rms residual " << fit.matches[m].simulated_column << ": " << Format(result.rms_residual[m])
          << " (sigma " << Format(result.sigma[m]) << (fit.matches[m].sigma ? ", given" : ", estimated") << ")\n";
    }
    out << "points: " << result.fit.num_points << " used, " << result.masked_points << " masked at jumps; "
        << "simulations: " << result.evaluations << "; " << Format(result.wall_time_s) << " s\n";
    if (!options.out.empty()) out << "fitted scenario: " << options.out << "\n";
  }
  if (!options.plot_path.empty()) WritePlot(result, fit, options.plot_path, data_name, err);
  if (!options.quiet) {
    for (const auto& warning : result.warnings) err << "nanoteleop: warning: " << warning << "\n";
  }
  if (!result.fit.converged) {
    if (!options.quiet) err << "nanoteleop: warning: the fit did not converge: " << result.fit.termination << "\n";
    return 1;
  }
  return 0;
}

}  // namespace nanoteleop::apps
