// `nanoteleop analyze`: stability and transparency of the scaled bilateral controller (docs/analyze.md).
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/plotting.h"
#include "assembly/controller_analysis_setup.h"
#include "common/error.h"
#include "common/physical_constants.h"
#include "common/validation.h"
#include "config/scenario_schema.h"
#include "teleop/controller_analysis.h"

namespace nanoteleop::apps {
namespace {

using common::FormatQuantity;
using common::kPi;

const char* VerdictName(teleop::LlewellynVerdict verdict) {
  switch (verdict) {
    case teleop::LlewellynVerdict::kAbsolutelyStable: return "absolutely_stable";
    case teleop::LlewellynVerdict::kMarginal: return "marginal";
    case teleop::LlewellynVerdict::kNotAbsolutelyStable: return "not_absolutely_stable";
  }
  return "";
}

const char* PoleConditionName(teleop::PoleCondition poles) {
  switch (poles) {
    case teleop::PoleCondition::kVerifiedByStructure: return "verified";
    case teleop::PoleCondition::kViolated: return "violated";
    case teleop::PoleCondition::kAssumed: return "assumed";
  }
  return "";
}

// The frequency-response table of docs/analyze.md: magnitude and phase of each complex quantity, units in the names.
std::string FrequencyResponseTable(const std::vector<teleop::FrequencyResponsePoint>& response) {
  std::string table =
      "frequency_Hz,transmitted_impedance_magnitude_N_s_per_m,transmitted_impedance_phase_deg,"
      "scaled_environment_impedance_magnitude_N_s_per_m,scaled_environment_impedance_phase_deg,"
      "h11_magnitude_N_s_per_m,h11_phase_deg,h12_magnitude,h12_phase_deg,h21_magnitude,h21_phase_deg,"
      "h22_magnitude_m_per_N_s,h22_phase_deg\n";
  const auto append = [&table](teleop::Complex value) {
    char field[64];
    std::snprintf(field, sizeof field, ",%.10g,%.10g", std::abs(value), std::arg(value) * 180.0 / kPi);
    table += field;
  };
  for (const teleop::FrequencyResponsePoint& point : response) {
    char field[32];
    std::snprintf(field, sizeof field, "%.10g", point.frequency_hz);
    table += field;
    append(point.transmitted_impedance);
    append(point.scaled_environment_impedance);
    append(point.h.h11);
    append(point.h.h12);
    append(point.h.h21);
    append(point.h.h22);
    table += '\n';
  }
  return table;
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw common::IoError(path + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) throw common::IoError(path + ": write failed");
}

}  // namespace

CLI::App* AddAnalyzeCommand(CLI::App& app, AnalyzeOptions& options) {
  CLI::App* command = app.add_subcommand(
      "analyze",
      "Stability and transparency of the scaled bilateral controller: h-parameters, transmitted impedance, "
      "Llewellyn's absolute stability, the Colgate–Schenkel bound, the coupled-stability bound and the device's "
      "Z-width, for the scenario's tip–sample contact. See docs/analyze.md.");
  command->add_option("scenario", options.scenario_path, "Scenario YAML file; omitted = the embedded default.")
      ->check(CLI::ExistingFile);
  command->add_option("--set", options.sets, "Override one scenario key (repeatable), e.g. --set scaling.force=1e7.")
      ->allow_extra_args(false);
  command->add_flag("--json", options.json, "Print one JSON object instead of the readable report.");
  command->add_option("--plot", options.plot_path,
                      "Draw the Bode plot of Z_t against α_f·α_p·Z_e (magnitude and phase, transparency band "
                      "shaded) as a PNG.");
  command->add_option("--frequency-response", options.frequency_response_path,
                      "Write Z_t, α_f·α_p·Z_e and the four h-parameters (magnitude and phase, units in the column "
                      "names) from analysis.band_min to the Nyquist frequency as CSV.");
  SetExamples(command, {
                          "nanoteleop analyze",
                          "nanoteleop analyze --set controller.architecture=four_channel --json",
                          "nanoteleop analyze --frequency-response response.csv --plot bode.png"});
  return command;
}

int RunAnalyzeCommand(const AnalyzeOptions& options) {
  config::Scenario scenario(config::ScenarioSchema());
  if (!options.scenario_path.empty()) scenario.LoadYamlFile(options.scenario_path);
  for (const auto& assignment : options.sets) scenario.ApplySet(assignment);
  const assembly::ControllerAnalysisSetup setup = assembly::BuildControllerAnalysisSetup(scenario);
  const teleop::ControllerAnalysisParams& p = setup.params;
  const teleop::ControllerAnalysis a = teleop::AnalyzeController(p);
  const assembly::ContactEnvironment& environment = setup.environment;
  const double alpha_p = p.two_port.alpha_p;
  const double alpha_f = p.two_port.alpha_f;
  const double rate = 1.0 / p.bounds.loop_period_s;
  const std::string& name = scenario.GetChoice("controller.architecture");
  const std::string& contact_model = scenario.GetChoice("interaction.contact.model");
  const std::string& control_mode = scenario.GetChoice("master.control_mode");

  if (!options.frequency_response_path.empty() || !options.plot_path.empty()) {
    const std::string table_text = FrequencyResponseTable(a.frequency_response);
    const bool keep_table = !options.frequency_response_path.empty();
    const std::string table = keep_table ? options.frequency_response_path : options.plot_path + ".csv";
    WriteTextFile(table, table_text);
    if (!options.plot_path.empty()) {
      const PlotResult plot = RunPlotScript(
          "plot_impedance.py",
          {table, options.plot_path, "--title", name + ", α_f·α_p = " + FormatQuantity(alpha_f * alpha_p, ""),
           "--band", Number(p.band_min_hz), Number(p.band_max_hz)});
      if (!plot.written) std::cerr << "nanoteleop: warning: " << plot.warning << "\n";
    }
    if (!keep_table) std::remove(table.c_str());
  }

  const double worst_hz = a.transparency.omega_at_max / (2 * kPi);
  if (options.json) {
    const nlohmann::json json = {
        {"architecture", name},
        {"loop_rate_Hz", rate},
        {"position_scale", alpha_p},
        {"force_scale", alpha_f},
        {"impedance_scale", alpha_f * alpha_p},
        {"power_scale", alpha_f / alpha_p},
        {"felt_contact_stiffness_N_per_m", a.felt_stiffness},
        {"environment_stiffness_N_per_m", p.environment_stiffness},
        {"contact_model", contact_model},
        {"contact_load_N", environment.contact_load},
        {"contact_radius_m", environment.contact_radius},
        {"contact_stiffness_N_per_m", environment.contact_stiffness},
        {"cantilever_stiffness_N_per_m", environment.cantilever_stiffness},
        {"llewellyn_absolutely_stable", a.llewellyn.verdict == teleop::LlewellynVerdict::kAbsolutelyStable},
        {"llewellyn_verdict", VerdictName(a.llewellyn.verdict)},
        {"llewellyn_min_margin", std::isfinite(a.llewellyn.min_margin) ? nlohmann::json(a.llewellyn.min_margin)
                                                                        : nlohmann::json(nullptr)},
        {"llewellyn_pole_condition", PoleConditionName(a.poles)},
        {"colgate_schenkel_max_stiffness_N_per_m", a.colgate_schenkel_max_stiffness},
        {"abbott_okamura_max_stiffness_N_per_m", a.abbott_okamura_max_stiffness},
        {"passive_at_felt_stiffness", a.passive_at_felt_stiffness},
        {"coupled_stability_max_felt_stiffness_N_per_m", a.coupled.upper},
        {"coupled_stability_min_felt_stiffness_N_per_m", a.coupled.lower},
        {"coupled_stable_at_felt_stiffness", a.coupled_stable_at_felt_stiffness},
        {"transparency_error_max", a.transparency.max_error},
        {"transparency_worst_frequency_Hz", worst_hz},
        {"transparency_band_Hz", {p.band_min_hz, p.band_max_hz}},
        {"z_width_control_mode", control_mode},
        {"z_width_max_stiffness_N_per_m", a.z_width_max_stiffness},
        {"z_width_min_impedance_at_1Hz_N_s_per_m", a.z_min_at_1hz},
        {"z_width_max_impedance_at_1Hz_N_s_per_m", a.z_max_at_1hz},
    };
    std::cout << json.dump(2) << "\n";
    return 0;
  }
  std::cout << "architecture " << name << " at " << FormatQuantity(rate, "Hz") << ", α_p = " << alpha_p
            << ", α_f = " << alpha_f << " (impedance ×" << alpha_f * alpha_p << ", power ×" << alpha_f / alpha_p
            << ")\n";
  std::cout << "felt contact stiffness " << FormatQuantity(a.felt_stiffness, "N/m") << " (lever "
            << FormatQuantity(environment.cantilever_stiffness, "N/m") << " in series with the " << contact_model
            << " contact " << FormatQuantity(environment.contact_stiffness, "N/m") << " at the load "
            << FormatQuantity(environment.contact_load, "N") << ", contact radius "
            << FormatQuantity(environment.contact_radius, "m") << ")\n";
  std::cout << "Llewellyn absolute stability: " << VerdictName(a.llewellyn.verdict) << " (min margin "
            << a.llewellyn.min_margin << ")\n";
  std::cout << "Colgate–Schenkel passivity bound: " << FormatQuantity(a.colgate_schenkel_max_stiffness, "N/m")
            << " -> " << (a.passive_at_felt_stiffness ? "passive" : "NOT passive") << " at the felt stiffness\n";
  std::cout << "coupled stability with the hand: " << FormatQuantity(a.coupled.lower, "N/m") << " < K < "
            << FormatQuantity(a.coupled.upper, "N/m") << " -> "
            << (a.coupled_stable_at_felt_stiffness ? "stable" : "UNSTABLE") << "\n";
  std::cout << "transparency error max " << a.transparency.max_error << " in " << FormatQuantity(p.band_min_hz, "Hz")
            << "–" << FormatQuantity(p.band_max_hz, "Hz") << " (worst at " << FormatQuantity(worst_hz, "Hz") << ")\n";
  std::cout << "Z-width (" << control_mode << "): stiffest passive wall "
            << FormatQuantity(a.z_width_max_stiffness, "N/m") << "; at 1 Hz |Z_min| = " << a.z_min_at_1hz
            << " N*s/m, |Z_max| = " << a.z_max_at_1hz << " N*s/m\n";
  return 0;
}

}  // namespace nanoteleop::apps
