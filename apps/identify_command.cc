// `nanoteleop identify`: model parameters with standard errors from logged AFM data (docs/identify.md).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/commands.h"
#include "apps/fit_result_json.h"
#include "apps/identify_scenario.h"
#include "apps/plotting.h"
#include "apps/progress_bar.h"
#include "common/error.h"
#include "common/quantity.h"
#include "common/validation.h"
#include "identification/pipeline.h"
#include "identification/thermal_fit.h"

namespace nanoteleop::apps {
namespace {

using identification::FileOutcome;
using identification::FitResult;
using identification::FittedParameter;
using identification::IdentifyOptions;
using identification::IdentifyOutcome;
using identification::SeriesIdentifyOptions;

constexpr const char* kThermal = "cantilever-thermal";

// The flag of each option field the pipeline names in its messages (identification::OptionMessage); a field
// without a flag keeps its member name.
std::string FlagOf(const std::string& field) {
  static const std::map<std::string, std::string> flags = {
      {"IdentifyOptions.tip_radius_m", "--tip-radius"},
      {"IdentifyOptions.half_angle_rad", "--half-angle"},
      {"IdentifyOptions.face_angle_rad", "--face-angle"},
      {"IdentifyOptions.poisson_ratio", "--poisson-ratio"},
      {"IdentifyOptions.fit_range", "--fit-range"},
      {"IdentifyOptions.force_range", "--fit-range-force"},
      {"IdentifyOptions.segment", "--segment"},
      {"SeriesIdentifyOptions.columns", "--column"},
      {"SeriesIdentifyOptions.warmup_samples", "--warmup-samples"},
      {"SeriesIdentifyOptions.play_operators", "--play-operators"},
      {"SeriesIdentifyOptions.max_threshold_V", "--max-threshold"},
      {"SeriesIdentifyOptions.step_time_s", "--step-time"},
      {"SeriesIdentifyOptions.reference_time_s", "--reference-time"},
      {"SeriesIdentifyOptions.kelvin_voigt", "--creep-law kelvin-voigt"},
      {"SeriesIdentifyOptions.tau_min_s", "--tau-min"},
      {"SeriesIdentifyOptions.tau_max_s", "--tau-max"},
      {"SeriesIdentifyOptions.elements_per_decade", "--elements-per-decade"},
      {"SeriesIdentifyOptions.input_step", "--step-amplitude"},
      {"SeriesIdentifyOptions.sample_rate_Hz", "--sample-rate"},
      {"SeriesIdentifyOptions.temperature_K", "--temperature"},
      {"SeriesIdentifyOptions.sensitivity_m_per_V", "--sensitivity"},
      {"SeriesIdentifyOptions.segment_length", "--segment-length"},
      {"SeriesIdentifyOptions.sader.width", "--sader-width"},
      {"SeriesIdentifyOptions.sader.length", "--sader-length"},
      {"SeriesIdentifyOptions.sader.fluid_density", "--fluid-density"},
      {"SeriesIdentifyOptions.sader.fluid_viscosity", "--fluid-viscosity"},
      {std::string(identification::kSpringConstantOption), "--spring-constant"},
      {std::string(identification::kSensitivityOption), "--sensitivity"},
      {std::string(identification::kCsvColumnsOption), "--column"},
  };
  const auto flag = flags.find(field);
  return flag != flags.end() ? flag->second : field;
}

std::string InFlagTerms(const identification::OptionMessage& message) { return message.Render(FlagOf); }

// Runs one pipeline step; a refusal naming option fields (an option's rule, or AFM data that needs an option)
// becomes the same refusal naming the flags.
template <typename Step>
auto WithFlagErrors(const Step& step) -> decltype(step()) {
  try {
    return step();
  } catch (const identification::OptionError& error) {
    throw common::ValidationError(InFlagTerms(error.message()));
  } catch (const identification::AfmDataError& error) {
    throw identification::AfmDataError(InFlagTerms(error.message()));
  }
}

std::vector<std::string> WarningsInFlagTerms(const IdentifyOutcome& o) {
  std::vector<std::string> out;
  for (const identification::OptionMessage& warning : o.warnings) out.push_back(InFlagTerms(warning));
  return out;
}


// Messages from the solver can span lines: the CLI reports one line.
// One file's outcome in the batch.
std::vector<const FittedParameter*> ReportedParameters(const FitResult& fit) {
  std::vector<const FittedParameter*> out;
  for (const auto& p : fit.parameters) out.push_back(&p);
  for (const auto& p : fit.derived) out.push_back(&p);
  return out;
}

nlohmann::json ToJson(const FileOutcome& f, const std::string& model) {
  nlohmann::json j;
  j["file"] = f.file;
  j["model"] = model;
  if (!f.outcome) {
    j["error"] = f.error;
    j["converged"] = false;
    return j;
  }
  const IdentifyOutcome& o = *f.outcome;
  const FitResult& fit = o.fit;
  if (!o.segment.empty()) j["segment"] = o.segment;
  if (fit.Has("youngs_modulus")) {
    j["youngs_modulus_Pa"] = JsonNumber(fit.Value("youngs_modulus"));
    j["youngs_modulus_Pa_stderr"] = JsonNumber(fit.StdErr("youngs_modulus"));
  } else {
    j["youngs_modulus_Pa"] = nullptr;
    j["youngs_modulus_Pa_stderr"] = nullptr;
  }
  if (identification::IsForceCurveModel(model)) {
    j["contact_point_m"] = JsonNumber(o.contact_point_m);
    j["contact_point_m_stderr"] = JsonNumber(o.contact_point_stderr_m);
    j["contact_point_estimate_m"] = JsonNumber(o.contact_tip_position_m);
  }
  AddFitResult(fit, &j);
  // The fitted offset c is "contact_point_offset_m" in the JSON's parameters since its first release.
  nlohmann::json& parameters = j["parameters"];
  if (parameters.contains("contact_point_offset")) {
    parameters["contact_point_offset_m"] = parameters["contact_point_offset"];
    parameters.erase("contact_point_offset");
  }
  j["warnings"] = WarningsInFlagTerms(o);
  if (!o.scenario_keys.empty()) {
    nlohmann::json keys = nlohmann::json::object();
    for (const auto& [key, value] : o.scenario_keys) keys[key] = value;
    j["scenario_keys"] = keys;
    if (!o.scenario_keys_refusal.empty()) j["scenario_keys_refused"] = o.scenario_keys_refusal;
  }
  return j;
}

// The scenario keys as a YAML snippet to paste into a scenario ("piezo.z.bouc_wen_a" → piezo: z: bouc_wen_a:),
// under the line "scenario keys:"; a stage refusal becomes a comment line. "" when there are none.
std::string FormatScenarioKeys(const IdentifyOutcome& o) {
  if (o.scenario_keys.empty()) return "";
  std::ostringstream out;
  out << "scenario keys:\n";
  if (!o.scenario_keys_refusal.empty()) out << "# refused by the piezo_tracking stage: " << o.scenario_keys_refusal << "\n";
  std::vector<std::string> open;  // the parent path components already written
  for (const auto& [key, value] : o.scenario_keys) {
    std::vector<std::string> parts;
    std::stringstream stream(key);
    for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
    std::size_t depth = 0;
    while (depth < open.size() && depth + 1 < parts.size() && open[depth] == parts[depth]) ++depth;
    open.resize(depth);
    for (; depth + 1 < parts.size(); ++depth) {
      out << std::string(2 * depth, ' ') << parts[depth] << ":\n";
      open.push_back(parts[depth]);
    }
    out << std::string(2 * depth, ' ') << parts.back() << ": " << value << "\n";
  }
  return out.str();
}

// The lines of the readable report under the parameter table of a force-curve fit: the contact point (the same
// quantity as the JSON's contact_point_m), the reduced χ² against the baseline noise with what it means, and the
// validity warnings.
std::string FormatForceCurveSummary(const IdentifyOutcome& o) {
  std::ostringstream out;
  char line[160];
  std::snprintf(line, sizeof line, "contact_point_m (contact tip position): %.10g +- %.3g m\n", o.contact_point_m,
                o.contact_point_stderr_m);
  out << line;
  if (o.fit.Has("reduced_chi2_baseline_noise")) {
    const double chi2 = o.fit.Value("reduced_chi2_baseline_noise");
    const double noise = o.fit.Value("baseline_noise");
    if (std::isfinite(chi2)) {
      std::snprintf(line, sizeof line, "reduced_chi2_baseline_noise: %.4g (against the baseline noise %.3g N)\n",
                    chi2, noise);
      out << line
          << "  = chi-square per degree of freedom with the far baseline's noise as every point's noise (in contact\n"
             "  scaled by 1 + S/k_c for the deflection noise the contact stiffness S amplifies): about 1 when the\n"
             "  model describes the curve to within that noise; much larger means the model misses the curve.\n";
    } else {
      out << "reduced_chi2_baseline_noise: not available (the baseline noise is 0: a noiseless curve)\n";
    }
  }
  for (const std::string& warning : WarningsInFlagTerms(o)) out << "warning: " << warning << "\n";
  return out.str();
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    if (c != '\n') out += c;
  }
  return out + "\"";
}

std::string Format(double v) {
  if (!std::isfinite(v)) return "";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

// CSV table: file, model, youngs_modulus_Pa(+stderr), contact_point_m(+stderr), other parameters, χ², converged,
// error. Columns are the union over the files, in first-seen order.
std::string MakeTable(const std::vector<FileOutcome>& files, const std::string& model) {
  std::vector<std::string> extra;
  for (const auto& f : files) {
    if (!f.outcome) continue;
    for (const FittedParameter* p : ReportedParameters(f.outcome->fit)) {
      const std::string key = ParameterColumnName(*p);
      if (key == "youngs_modulus_Pa" || key == "contact_point_m") continue;
      if (std::find(extra.begin(), extra.end(), key) == extra.end()) extra.push_back(key);
    }
  }
  std::ostringstream out;
  out << "file,model,youngs_modulus_Pa,youngs_modulus_Pa_stderr,contact_point_m,contact_point_m_stderr";
  for (const auto& key : extra) out << "," << key << "," << key << "_stderr";
  out << ",reduced_chi_square,converged,error\n";
  for (const auto& f : files) {
    out << CsvField(f.file) << "," << model;
    if (!f.outcome) {
      out << ",,,,";
      for (std::size_t i = 0; i < extra.size(); ++i) out << ",,";
      out << ",,false," << CsvField(f.error) << "\n";
      continue;
    }
    const FitResult& fit = f.outcome->fit;
    const bool has_e = fit.Has("youngs_modulus");
    out << "," << (has_e ? Format(fit.Value("youngs_modulus")) : "") << ","
        << (has_e ? Format(fit.StdErr("youngs_modulus")) : "");
    if (!identification::IsForceCurveModel(model)) {
      out << ",,";
    } else {
      out << "," << Format(f.outcome->contact_point_m) << "," << Format(f.outcome->contact_point_stderr_m);
    }
    for (const auto& key : extra) {
      const FittedParameter* found = nullptr;
      for (const FittedParameter* p : ReportedParameters(fit)) {
        if (ParameterColumnName(*p) == key) found = p;
      }
      out << "," << (found ? Format(found->value) : "") << "," << (found ? Format(found->stderr_) : "");
    }
    out << "," << Format(fit.reduced_chi_square) << "," << (fit.converged ? "true" : "false") << ",\n";
  }
  return out.str();
}

// --column quantity=COLUMN[:UNIT]
identification::CsvColumn ParseColumn(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw common::ValidationError("--column \"" + text + "\" must read quantity=COLUMN[:UNIT], e.g. force=F:nN");
  }
  std::string column = text.substr(eq + 1);
  std::string unit;
  const auto colon = column.rfind(':');
  if (colon != std::string::npos) {
    unit = column.substr(colon + 1);
    column = column.substr(0, colon);
  }
  return identification::MakeCsvColumn(text.substr(0, eq), column, unit);
}

// The correlation matrix of the free parameters, one row per parameter ("" when fewer than two are free).
std::string FormatCorrelation(const FitResult& fit) {
  std::vector<std::string> names;
  for (const auto& p : fit.parameters) {
    if (!p.fixed) names.push_back(p.name);
  }
  if (names.size() < 2 || fit.correlation.rows() != static_cast<Eigen::Index>(names.size())) return "";
  std::size_t width = 0;
  for (const auto& n : names) width = std::max(width, n.size());
  std::ostringstream out;
  if (names.size() > 6) {  // a wide matrix is unreadable: list the strongly correlated pairs instead
    out << "correlation: " << names.size() << " free parameters (full matrix with --json); |rho| > 0.95:";
    int listed = 0;
    for (std::size_t r = 0; r < names.size(); ++r) {
      for (std::size_t c = r + 1; c < names.size(); ++c) {
        const double rho = fit.correlation(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
        if (std::abs(rho) > 0.95 && listed++ < 8) out << " " << names[r] << "/" << names[c] << " " << Format(rho);
      }
    }
    out << (listed == 0 ? " none\n" : "\n");
    return out.str();
  }
  out << "correlation:\n";
  for (std::size_t r = 0; r < names.size(); ++r) {
    out << "  " << names[r] << std::string(width - names[r].size(), ' ');
    for (std::size_t c = 0; c < names.size(); ++c) {
      char cell[16];
      std::snprintf(cell, sizeof cell, " %+6.3f", fit.correlation(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)));
      out << cell;
    }
    out << "\n";
  }
  return out.str();
}

// Model families of `identify`; a new family (e.g. "scenario") adds a kind here and a case in RunIdentifyCommand's identify_one.
enum class ModelKind { kForceCurve, kPiezo, kThermal };

std::optional<ModelKind> ClassifyModel(const std::string& model) {
  if (model == kThermal) return ModelKind::kThermal;
  if (identification::IsPiezoModel(model)) return ModelKind::kPiezo;
  if (identification::IsForceCurveModel(model)) return ModelKind::kForceCurve;
  return std::nullopt;
}

// Three significant digits, for plot titles.
std::string Short(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

// Writes the series (x, data, model) as CSV for a plot script; false (with a warning) when it cannot.
bool WriteSeriesTable(const IdentifyOutcome& o, const std::string& table) {
  std::ofstream out(table);
  if (!out) {
    std::cerr << "nanoteleop: warning: " << table << ": cannot write the plot data\n";
    return false;
  }
  out << "x,data,model\n";
  const std::size_t n = std::min({o.series_x.size(), o.series_data.size(), o.series_model.size()});
  for (std::size_t i = 0; i < n; ++i) {
    out << Format(o.series_x[i]) << "," << Format(o.series_data[i]) << "," << Format(o.series_model[i]) << "\n";
  }
  return true;
}

void WriteSeriesPlot(const IdentifyOutcome& o, const std::string& plot_path, const std::string& model) {
  const std::string table = plot_path + ".csv";
  if (!WriteSeriesTable(o, table)) return;
  const FitResult& fit = o.fit;
  std::string title = model + " fit of " + identification::FileNameOf(o.file);
  std::vector<std::string> arguments;
  std::string script;
  if (model == kThermal) {
    script = "plot_fit_thermal.py";
    title += ": f0 = " + common::FormatQuantity(fit.Value("resonance_frequency"), "Hz") +
             ", Q = " + Short(fit.Value("quality_factor")) +
             ", k = " + common::FormatQuantity(fit.Value("spring_constant"), "N/m");
    arguments = {table, plot_path, "--title", title};
  } else {
    script = "plot_fit_piezo.py";
    const bool creep = model == "piezo-creep";
    if (creep && fit.Has("settled_gain")) {
      const FittedParameter& g0 = fit.Get("instantaneous_gain");
      title += ": KV chain, " + Short(fit.Value("active_elements")) + " elements, g0 = " + Short(g0.value) +
               (g0.unit == "1" ? "" : " " + g0.unit);
    } else if (creep) {
      title += ": creep " + Short(100.0 * fit.Value("creep_coefficient")) + " % per decade";
    } else if (fit.Has("piezo_coefficient")) {
      title += ": d_p = " + common::FormatQuantity(fit.Value("piezo_coefficient"), "m/V");
    }
    arguments = {table, plot_path, "--title", title, "--kind", creep ? "creep" : "loop"};
  }
  const PlotResult plot = RunPlotScript(script, arguments);
  std::remove(table.c_str());
  if (!plot.written) std::cerr << "nanoteleop: warning: " << plot.warning << "\n";
}

void WritePlot(const IdentifyOutcome& o, const std::string& plot_path, const std::string& model) {
  const std::string table = plot_path + ".csv";
  {
    std::ofstream out(table);
    if (!out) {
      std::cerr << "nanoteleop: warning: " << table << ": cannot write the plot data\n";
      return;
    }
    out << "x_m,force_N,model_N,residual_N\n";
    const std::size_t n = std::min(o.x_m.size(), o.force_N.size());
    const bool have_residuals = o.fit.residuals.size() == n;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = have_residuals ? o.fit.residuals[i] : NAN;
      out << Format(o.x_m[i]) << "," << Format(o.force_N[i]) << "," << Format(o.force_N[i] + r) << ","
          << Format(r) << "\n";
    }
  }
  std::string title = model + " fit of " + identification::FileNameOf(o.file);
  if (o.fit.Has("youngs_modulus")) title += ": E = " + common::FormatQuantity(o.fit.Value("youngs_modulus"), "Pa");
  const std::string xlabel = model == "vdw-approach" ? "tip position (nm)" : "indentation (nm)";
  const PlotResult plot = RunPlotScript("plot_fit.py", {table, plot_path, "--title", title, "--xlabel", xlabel});
  std::remove(table.c_str());
  if (!plot.written) std::cerr << "nanoteleop: warning: " << plot.warning << "\n";
}

}  // namespace

CLI::App* AddIdentifyCommand(CLI::App& app, IdentifyCommandOptions& options) {
  CLI::App* command = app.add_subcommand(
      "identify",
      "Fit model parameters, with standard errors and correlations, to logged data: force–indentation models "
      "(hertz-paraboloid, hertz-cone, hertz-pyramid, hertz-pyramid4, sneddon-sphere, dmt, jkr, maugis-dugdale, "
      "vdw-approach) on AFM force curves (.jpk-force, .ibw, .tab, AFM Workshop CSV, generic CSV), "
      "cantilever-thermal on a deflection series, piezo-bouc-wen, piezo-prandtl-ishlinskii, piezo-creep on "
      "voltage–displacement or time–displacement logs, and scenario: numeric scenario keys (--free) fitted so that "
      "a simulated log column matches a logged one (--match). See docs/identify.md.");
  command->add_option("model", options.model, "Model name.")->required();
  command->add_option("data", options.data, "Data files (several = batch, one table).")->required();
  command->add_option("--tip-radius", options.tip_radius, "Tip radius R, e.g. \"20 nm\".");
  command->add_option("--half-angle", options.half_angle, "Cone / four-sided pyramid half-angle, e.g. \"20 deg\".");
  command->add_option("--face-angle", options.face_angle, "Three-sided pyramid face angle, e.g. \"35 deg\".");
  command->add_option("--poisson-ratio", options.poisson_ratio, "Sample Poisson ratio ν (default 0.5).");
  command->add_option("--baseline", options.baseline,
                      "Contact models: fixed (after baseline removal, default) or free; vdw-approach always fits its "
                      "offset and tilt.")
      ->check(CLI::IsMember({"fixed", "free"}));
  command->add_option("--contact-point", options.contact_point,
                      "Contact-point estimator: baseline-deviation (default), threshold, piecewise-fit, gradient.");
  command->add_option("--contact-threshold", options.contact_threshold,
                      "Force level of --contact-point threshold, e.g. \"0.5 nN\".");
  CLI::Option* relative_range = command->add_option(
      "--fit-range", options.fit_range, "Tip-position range relative to the contact point, e.g. \"-2 um:1 um\".");
  command->add_option("--fit-range-absolute", options.fit_range_absolute,
                      "Absolute tip-position range (height + deflection, the file's height origin), e.g. "
                      "\"-2 um:1 um\".")
      ->excludes(relative_range);
  command->add_option("--fit-range-force", options.fit_range_force,
                      "Force range (after baseline removal), e.g. \"0.1 nN:5 nN\"; combines with a position range.");
  command->add_option("--segment", options.segment, "approach or retract (default: approach; retract for dmt, "
                                                    "jkr, maugis-dugdale).")
      ->check(CLI::IsMember({"approach", "retract"}));
  command->add_option("--spring-constant", options.spring_constant, "Cantilever spring constant, e.g. \"0.2 N/m\".");
  command->add_option("--sensitivity", options.sensitivity, "Deflection sensitivity (InvOLS), e.g. \"50 nm/V\".");
  command->add_option("--column", options.columns,
                      "CSV column: quantity=COLUMN:UNIT (repeatable), e.g. force=F:nN, height=Z:um, voltage=U:V, "
                      "displacement=z:um, time=t:s.");
  command->add_option("--loss", options.loss, "Robust loss: none, huber, cauchy, soft_l1 (scale 2.5 σ).")
      ->check(CLI::IsMember({"none", "huber", "cauchy", "soft_l1"}));
  command->add_option("--jobs,-j", options.jobs, "Files fitted in parallel (default: hardware threads).");
  command->add_option("--sample-rate", options.sample_rate, "cantilever-thermal: sampling rate, e.g. \"100 kHz\".");
  command->add_option("--temperature", options.temperature, "cantilever-thermal: temperature (default 298.15 K).");
  command->add_option("--segment-length", options.segment_length, "cantilever-thermal: Welch segment (power of 2).");
  command->add_option("--sader-width", options.sader_width,
                      "cantilever-thermal: beam width b for the Sader spring constant, e.g. \"30 um\".");
  command->add_option("--sader-length", options.sader_length,
                      "cantilever-thermal: beam length L for the Sader spring constant, e.g. \"125 um\".");
  command->add_option("--fluid-density", options.fluid_density,
                      "cantilever-thermal, Sader: fluid density (default air, \"1.18 kg/m^3\").");
  command->add_option("--fluid-viscosity", options.fluid_viscosity,
                      "cantilever-thermal, Sader: fluid viscosity (default air, \"1.86e-5 Pa*s\").");
  command->add_option("--warmup-samples", options.warmup_samples,
                      "piezo hysteresis: leading samples that only drive the state (not fitted).");
  command->add_option("--play-operators", options.play_operators,
                      "piezo-prandtl-ishlinskii: number of play operators (default 16, at most 32).");
  command->add_option("--max-threshold", options.max_threshold,
                      "piezo-prandtl-ishlinskii: largest play threshold (default max |voltage|), e.g. \"100 V\".");
  command->add_option("--step-time", options.step_time, "piezo-creep: time of the voltage step (default \"0 s\").");
  command->add_option("--reference-time", options.reference_time,
                      "piezo-creep: t0 of the log law (default \"0.1 s\").");
  command->add_option("--creep-law", options.creep_law,
                      "piezo-creep: log (default) or kelvin-voigt (a chain of Kelvin-Voigt elements, NNLS).")
      ->check(CLI::IsMember({"log", "kelvin-voigt"}));
  command->add_option("--tau-min", options.tau_min,
                      "piezo-creep kelvin-voigt: shortest time constant (default: first sample after the step), "
                      "e.g. \"10 ms\".");
  command->add_option("--tau-max", options.tau_max,
                      "piezo-creep kelvin-voigt: longest time constant (default: the log's time since the step), "
                      "e.g. \"100 s\".");
  command->add_option("--elements-per-decade", options.elements_per_decade,
                      "piezo-creep kelvin-voigt: log-spaced time constants per decade (default 2).");
  command->add_option("--step-amplitude", options.step_amplitude,
                      "piezo-creep kelvin-voigt: the input step, a voltage (gains in m/V) or a length "
                      "(dimensionless gains, the stage's form), e.g. \"10 V\"; default: gains in m.");
  command->add_option("--out", options.out_path, "Write the CSV table (one row per file) here.");
  command->add_flag("--json", options.json, "Print JSON on stdout (an object, or an array for several files).");
  command->add_option("--plot", options.plot_path, "Draw the data, the fit and the residuals as a PNG.");
  command->add_flag("--quiet,-q", options.quiet, "No progress bar and no summary on stderr.");
  // model `scenario`
  command->add_option("--scenario", options.scenario_path,
                      "scenario: the scenario file to simulate (default: the embedded default).");
  command->add_option("--set", options.sets, "scenario: override one scenario key (repeatable).")
      ->allow_extra_args(false);
  command->add_option("--free", options.frees,
                      "scenario: a key to fit, KEY=INITIAL[:LOWER:UPPER] with units, e.g. "
                      "tip.radius=\"15 nm:5 nm:50 nm\" (repeatable).")
      ->allow_extra_args(false);
  command->add_option("--match", options.matches,
                      "scenario: SIM=COLUMN[:UNIT[:SIGMA]]: a simulated log column against a data column "
                      "(repeatable), e.g. force_N=F:nN.")
      ->allow_extra_args(false);
  command->add_option("--match-by", options.match_by,
                      "scenario: the common abscissa SIM[=COLUMN[:UNIT]] (default time_s), e.g. "
                      "piezo_position_m=z:nm.");
  command->add_option("--match-range", options.match_range, "scenario: fit only abscissae in \"LOW:HIGH\" (units).");
  command->add_option("--segment-column", options.segment_column,
                      "scenario: the data column naming approach/retract (default segment).");
  command->add_flag("--no-jump-mask", options.no_jump_mask,
                    "scenario: compare points on different jump branches too (docs/identify.md).");
  command->add_option("--fitted-scenario", options.fitted_scenario, "scenario: write the fitted scenario YAML here.");
  SetExamples(command,
              {"nanoteleop identify hertz-paraboloid tests/data/afm/fmt-igor-fd_U3_3_p10004.ibw --tip-radius \"20 nm\"",
               "nanoteleop identify hertz-paraboloid tests/data/afm/fmt-igor-fd_U3_3_p10004.ibw --tip-radius \"20 nm\" "
               "--json --plot fit.png",
               "nanoteleop identify piezo-creep examples/data/piezo_creep_step.csv --column time=t_s:s "
               "--column displacement=z_um:um --step-time \"1 s\""});
  return command;
}

namespace {

double ParseOr(const std::string& text, const common::Dimension& dimension, const char* option, double fallback) {
  return text.empty() ? fallback : common::ParseQuantityAs(text, dimension, option);
}

std::optional<double> ParseOptional(const std::string& text, const common::Dimension& dimension, const char* option) {
  if (text.empty()) return std::nullopt;
  return common::ParseQuantityAs(text, dimension, option);
}

SeriesIdentifyOptions MakeSeriesOptions(const IdentifyCommandOptions& options, const IdentifyOptions& identify) {
  SeriesIdentifyOptions series;
  series.model = options.model;
  series.columns = identify.reader.csv_columns;
  series.sensitivity_m_per_V = identify.reader.sensitivity_m_per_V;
  series.warmup_samples = options.warmup_samples;
  series.play_operators = options.play_operators;
  series.max_threshold_V = ParseOptional(options.max_threshold, common::dimensions::kVoltage, "--max-threshold");
  series.step_time_s = ParseOr(options.step_time, common::dimensions::kTime, "--step-time", 0.0);
  series.reference_time_s = ParseOr(options.reference_time, common::dimensions::kTime, "--reference-time", 0.1);
  series.kelvin_voigt = options.creep_law == "kelvin-voigt";
  series.tau_min_s = ParseOptional(options.tau_min, common::dimensions::kTime, "--tau-min");
  series.tau_max_s = ParseOptional(options.tau_max, common::dimensions::kTime, "--tau-max");
  if (options.elements_per_decade != 0) series.elements_per_decade = options.elements_per_decade;
  if (!options.step_amplitude.empty()) {
    const common::Quantity step = common::ParseQuantity(options.step_amplitude);
    series.input_step_is_voltage = step.dimension == common::dimensions::kVoltage;
    if (!series.input_step_is_voltage && step.dimension != common::dimensions::kLength) {
      throw common::ValidationError("--step-amplitude: \"" + options.step_amplitude +
                                    "\" must be a voltage (e.g. \"10 V\") or a length (e.g. \"1 um\")");
    }
    series.input_step = step.value;
  }
  series.sample_rate_Hz = ParseOptional(options.sample_rate, common::dimensions::kFrequency, "--sample-rate");
  series.temperature_K = ParseOptional(options.temperature, common::dimensions::kTemperature, "--temperature");
  series.segment_length = options.segment_length;
  const bool width = !options.sader_width.empty(), length = !options.sader_length.empty();
  if (width != length) {
    throw common::ValidationError("the Sader spring constant needs both --sader-width and --sader-length");
  }
  if (!width && (!options.fluid_density.empty() || !options.fluid_viscosity.empty())) {
    throw common::ValidationError("--fluid-density/--fluid-viscosity need --sader-width and --sader-length");
  }
  series.sader.enabled = width && length;
  series.sader.width = ParseOr(options.sader_width, common::dimensions::kLength, "--sader-width", series.sader.width);
  series.sader.length =
      ParseOr(options.sader_length, common::dimensions::kLength, "--sader-length", series.sader.length);
  series.sader.fluid_density =
      ParseOr(options.fluid_density, common::dimensions::kDensity, "--fluid-density", series.sader.fluid_density);
  series.sader.fluid_viscosity = ParseOr(options.fluid_viscosity, common::dimensions::kViscosity, "--fluid-viscosity",
                                         series.sader.fluid_viscosity);
  WithFlagErrors([&] { identification::ValidateSeriesOptions(series); });
  return series;
}

// Options that belong to one model family only: refused elsewhere so that a typo'd model is not silently
// fitted without the option the user meant.
void RefuseForeignOptions(const IdentifyCommandOptions& options, ModelKind kind) {
  const auto refuse_unless = [&](bool allowed, bool given, const char* option, const char* models) {
    if (given && !allowed) {
      throw common::ValidationError(std::string(option) + " applies to " + models + ", not to " + options.model);
    }
  };
  const bool piezo = kind == ModelKind::kPiezo, thermal = kind == ModelKind::kThermal;
  const bool hysteresis = piezo && options.model != "piezo-creep";
  refuse_unless(hysteresis, options.warmup_samples != 0, "--warmup-samples",
                "piezo-bouc-wen and piezo-prandtl-ishlinskii");
  refuse_unless(options.model == "piezo-prandtl-ishlinskii", options.play_operators != 16 || !options.max_threshold.empty(),
                "--play-operators/--max-threshold", "piezo-prandtl-ishlinskii");
  refuse_unless(options.model == "piezo-creep", !options.step_time.empty() || !options.reference_time.empty(),
                "--step-time/--reference-time", "piezo-creep");
  refuse_unless(options.model == "piezo-creep", !options.creep_law.empty(), "--creep-law", "piezo-creep");
  const bool kelvin_voigt_options = !options.tau_min.empty() || !options.tau_max.empty() ||
                                    options.elements_per_decade != 0 || !options.step_amplitude.empty();
  refuse_unless(options.model == "piezo-creep", kelvin_voigt_options,
                "--tau-min/--tau-max/--elements-per-decade/--step-amplitude", "piezo-creep --creep-law kelvin-voigt");
  if (options.model == "piezo-creep" && options.creep_law != "kelvin-voigt" && kelvin_voigt_options) {
    throw common::ValidationError(
        "--tau-min/--tau-max/--elements-per-decade/--step-amplitude apply to piezo-creep --creep-law kelvin-voigt, "
        "not to the log law (--creep-law log, the default)");
  }
  if (options.creep_law == "kelvin-voigt" && !options.reference_time.empty()) {
    throw common::ValidationError("--reference-time applies to the log law of piezo-creep, not to --creep-law "
                                  "kelvin-voigt");
  }
  refuse_unless(thermal,
                !options.sader_width.empty() || !options.sader_length.empty() || !options.fluid_density.empty() ||
                    !options.fluid_viscosity.empty() || !options.sample_rate.empty() || !options.temperature.empty() ||
                    options.segment_length != 0,
                "--sample-rate/--temperature/--segment-length/--sader-*/--fluid-*", "cantilever-thermal");
  refuse_unless(kind == ModelKind::kForceCurve,
                !options.fit_range.empty() || !options.fit_range_absolute.empty() || !options.fit_range_force.empty(),
                "--fit-range/--fit-range-absolute/--fit-range-force", "force-curve models");
  refuse_unless(kind == ModelKind::kForceCurve,
                !options.tip_radius.empty() || !options.half_angle.empty() || !options.face_angle.empty() ||
                    !options.poisson_ratio.empty() || options.baseline != "fixed" || !options.contact_point.empty() ||
                    !options.contact_threshold.empty() || !options.segment.empty() || !options.loss.empty() ||
                    !options.spring_constant.empty(),
                "--tip-radius/--half-angle/--face-angle/--poisson-ratio/--baseline/--contact-point/"
                "--contact-threshold/--segment/--loss/--spring-constant",
                "force-curve models");
}

int RunIdentifyScenarioModel(const IdentifyCommandOptions& options) {
  const bool foreign = !options.tip_radius.empty() || !options.half_angle.empty() || !options.face_angle.empty() ||
                       !options.poisson_ratio.empty() || options.baseline != "fixed" ||
                       !options.contact_point.empty() || !options.contact_threshold.empty() ||
                       !options.fit_range.empty() || !options.fit_range_absolute.empty() ||
                       !options.fit_range_force.empty() || !options.spring_constant.empty() ||
                       !options.sensitivity.empty() || !options.columns.empty() || !options.sample_rate.empty() ||
                       !options.temperature.empty() || options.segment_length != 0 || !options.sader_width.empty() ||
                       !options.sader_length.empty() || !options.fluid_density.empty() ||
                       !options.fluid_viscosity.empty() || options.warmup_samples != 0 ||
                       options.play_operators != 16 || !options.max_threshold.empty() || !options.step_time.empty() ||
                       !options.reference_time.empty() || !options.creep_law.empty() || !options.tau_min.empty() ||
                       !options.tau_max.empty() || options.elements_per_decade != 0 ||
                       !options.step_amplitude.empty() || !options.out_path.empty();
  if (foreign) {
    throw common::ValidationError(
        "scenario takes --scenario, --set, --free, --match, --match-by, --match-range, --segment, "
        "--segment-column, --loss, --no-jump-mask, --fitted-scenario, --json, --plot and --quiet; the other options "
        "belong to the force-curve, thermal and piezo models");
  }
  IdentifyScenarioOptions scenario;
  scenario.scenario_path = options.scenario_path;
  scenario.sets = options.sets;
  scenario.frees = options.frees;
  scenario.matches = options.matches;
  scenario.match_by = options.match_by;
  scenario.data = options.data;
  scenario.segment = options.segment;
  scenario.match_range = options.match_range;
  scenario.segment_column = options.segment_column;
  scenario.loss = options.loss;
  scenario.no_jump_mask = options.no_jump_mask;
  scenario.json = options.json;
  scenario.plot_path = options.plot_path;
  scenario.out = options.fitted_scenario;
  scenario.quiet = options.quiet;
  return RunIdentifyScenario(scenario, std::cout, std::cerr);
}

}  // namespace

int RunIdentifyCommand(const IdentifyCommandOptions& options) {
  if (options.model == "scenario") return RunIdentifyScenarioModel(options);
  if (!options.scenario_path.empty() || !options.sets.empty() || !options.frees.empty() || !options.matches.empty() ||
      !options.match_by.empty() || !options.match_range.empty() || options.segment_column != "segment" ||
      options.no_jump_mask || !options.fitted_scenario.empty()) {
    throw common::ValidationError(
        "--scenario/--set/--free/--match/--match-by/--match-range/--segment-column/--no-jump-mask/--fitted-scenario "
        "apply to the scenario model, not to " + options.model);
  }
  const std::optional<ModelKind> kind = ClassifyModel(options.model);
  if (!kind) {
    throw common::ValidationError("unknown model '" + options.model +
                                  "'; use hertz-paraboloid, hertz-cone, hertz-pyramid, hertz-pyramid4, "
                                  "sneddon-sphere, dmt, jkr, maugis-dugdale, vdw-approach, cantilever-thermal, "
                                  "piezo-bouc-wen, piezo-prandtl-ishlinskii, piezo-creep or scenario");
  }
  RefuseForeignOptions(options, *kind);
  const bool force_curve = *kind == ModelKind::kForceCurve;
  IdentifyOptions identify;
  identify.model = options.model;
  if (!options.tip_radius.empty()) {
    identify.tip_radius_m = common::ParseQuantityAs(options.tip_radius, common::dimensions::kLength, "--tip-radius");
  }
  if (!options.half_angle.empty()) {
    identify.half_angle_rad = common::ParseQuantityAs(options.half_angle, common::dimensions::kAngle, "--half-angle");
  }
  if (!options.face_angle.empty()) {
    identify.face_angle_rad = common::ParseQuantityAs(options.face_angle, common::dimensions::kAngle, "--face-angle");
  }
  if (!options.poisson_ratio.empty()) {
    identify.poisson_ratio = common::ParseQuantityAs(options.poisson_ratio, common::dimensions::kDimensionless, "--poisson-ratio");
  }
  identify.baseline_free = options.baseline == "free";
  if (!options.contact_point.empty()) {
    identify.contact_method = identification::ParseContactMethod(options.contact_point);
  }
  if (!options.contact_threshold.empty()) {
    identify.contact_threshold_N =
        common::ParseQuantityAs(options.contact_threshold, common::dimensions::kForce, "--contact-threshold");
  }
  if (!options.fit_range.empty()) identify.fit_range = identification::ParseFitRange(options.fit_range, true, "--fit-range");
  if (!options.fit_range_absolute.empty()) {
    identify.fit_range = identification::ParseFitRange(options.fit_range_absolute, false, "--fit-range-absolute");
  }
  if (!options.fit_range_force.empty()) {
    identify.force_range = identification::ParseForceRange(options.fit_range_force, "--fit-range-force");
  }
  identify.segment = options.segment;
  if (!options.loss.empty()) identify.loss = identification::ParseRobustLoss(options.loss);
  if (!options.spring_constant.empty()) {
    identify.reader.spring_constant_N_per_m =
        common::ParseQuantityAs(options.spring_constant, common::dimensions::kStiffness, "--spring-constant");
  }
  if (!options.sensitivity.empty()) {
    identify.reader.sensitivity_m_per_V =
        common::ParseQuantityAs(options.sensitivity, common::dimensions::kLength / common::dimensions::kVoltage, "--sensitivity");
  }
  for (const auto& column : options.columns) identify.reader.csv_columns.push_back(ParseColumn(column));
  std::optional<SeriesIdentifyOptions> series;
  if (force_curve) {
    WithFlagErrors([&] { identification::ValidateIdentifyOptions(identify); });
  } else {
    series = MakeSeriesOptions(options, identify);
  }
  if (options.jobs < 0) throw common::ValidationError("--jobs (" + std::to_string(options.jobs) + ") must be >= 0");

  const auto identify_one = [&](const std::string& path) -> IdentifyOutcome {
    return WithFlagErrors([&]() -> IdentifyOutcome {
      switch (*kind) {
        case ModelKind::kForceCurve:
          return identification::IdentifyForceCurve(path, identify);
        case ModelKind::kPiezo:
          return identification::IdentifyPiezo(path, *series);
        case ModelKind::kThermal:
          return identification::IdentifyThermal(path, *series);
      }
      throw std::logic_error("unhandled model kind");
    });
  };

  const bool batch = options.data.size() > 1;
  ProgressBar progress("identify", batch && !options.quiet && ::isatty(STDERR_FILENO));
  const unsigned jobs =
      options.jobs > 0 ? static_cast<unsigned>(options.jobs) : std::max(1u, std::thread::hardware_concurrency());
  const std::vector<FileOutcome> files =
      identification::IdentifyFiles(options.data, jobs, identify_one, [&](std::size_t finished, std::size_t total) {
        progress.Update(static_cast<double>(finished) / static_cast<double>(total));
      });
  progress.Finish();

  // A single file: its error is the command's one-line error.
  if (!batch && !files[0].outcome) throw common::Error(files[0].error);

  if (!options.out_path.empty()) {
    std::ofstream out(options.out_path);
    if (!out) throw common::IoError(options.out_path + ": cannot open for writing");
    out << MakeTable(files, options.model);
    out.close();
    if (!out) throw common::IoError(options.out_path + ": write failed");
  }
  if (options.json) {
    if (batch) {
      nlohmann::json array = nlohmann::json::array();
      for (const auto& f : files) array.push_back(ToJson(f, options.model));
      std::cout << array.dump(2) << "\n";
    } else {
      std::cout << ToJson(files[0], options.model).dump(2) << "\n";
    }
  } else if (options.out_path.empty()) {
    if (batch) {
      std::cout << MakeTable(files, options.model);
    } else {
      const IdentifyOutcome& o = *files[0].outcome;
      const std::string table = o.fit.Format();
      std::cout << identification::FileNameOf(o.file) << ": " << options.model << "\n" << table;
      if (!table.empty() && table.back() != '\n') std::cout << "\n";
      if (force_curve) std::cout << FormatForceCurveSummary(o);
      std::cout << FormatCorrelation(o.fit) << FormatScenarioKeys(o);
    }
  }
  const bool table_only = !options.json && (batch || !options.out_path.empty());
  std::size_t failed = 0;
  for (const auto& f : files) {
    if (f.outcome && table_only && !options.quiet) {
      for (const std::string& warning : WarningsInFlagTerms(*f.outcome)) {
        std::cerr << "nanoteleop: warning: " << identification::FileNameOf(f.file) << ": " << warning << "\n";
      }
    }
    if (!f.outcome) {
      ++failed;
      if (!options.quiet) std::cerr << "nanoteleop: error: " << f.error << "\n";
    }
  }
  if (!options.plot_path.empty()) {
    const auto first = std::find_if(files.begin(), files.end(), [](const FileOutcome& f) { return f.outcome; });
    if (first != files.end()) {
      if (force_curve) {
        WritePlot(*first->outcome, options.plot_path, options.model);
      } else {
        WriteSeriesPlot(*first->outcome, options.plot_path, options.model);
      }
    }
  }
  if (failed > 0) {
    if (!options.quiet) std::cerr << "nanoteleop: identify: " << failed << " of " << files.size() << " files failed\n";
    return 1;
  }
  return 0;
}

}  // namespace nanoteleop::apps
