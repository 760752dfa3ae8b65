// `nanoteleop analyze`: stability and transparency of the scaled bilateral controller (docs/analyze.md).
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "assembly/architecture_models.h"
#include "apps/commands.h"
#include "apps/plotting.h"
#include "assembly/slave_setup.h"
#include "common/physical_constants.h"
#include "common/validation.h"
#include "config/scenario_schema.h"
#include "teleop/analysis.h"

namespace nanoteleop::apps {
namespace {

using common::FormatQuantity;
using common::kPi;
using teleop::Complex;

teleop::MasterControlMode ParseMode(const std::string& name) {
  if (name == "closed_loop_impedance") return teleop::MasterControlMode::kClosedLoopImpedance;
  if (name == "closed_loop_admittance") return teleop::MasterControlMode::kClosedLoopAdmittance;
  return teleop::MasterControlMode::kOpenLoopImpedance;
}

const char* VerdictName(teleop::LlewellynVerdict verdict) {
  switch (verdict) {
    case teleop::LlewellynVerdict::kAbsolutelyStable: return "absolutely_stable";
    case teleop::LlewellynVerdict::kMarginal: return "marginal";
    case teleop::LlewellynVerdict::kNotAbsolutelyStable: return "not_absolutely_stable";
  }
  return "";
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
  command->add_option("--plot", options.plot_path, "Draw |Z_t| against α_f·α_p·|Z_e| over frequency as a PNG.");
  SetExamples(command, {
                          "nanoteleop analyze",
                          "nanoteleop analyze --set controller.architecture=four_channel --json"});
  return command;
}

int RunAnalyzeCommand(const AnalyzeOptions& options) {
  config::Scenario scenario(config::ScenarioSchema());
  if (!options.scenario_path.empty()) scenario.LoadYamlFile(options.scenario_path);
  for (const auto& assignment : options.sets) scenario.ApplySet(assignment);
  const assembly::SlaveSetup slave = assembly::BuildSlaveSetup(scenario);

  const double alpha_p = scenario.GetQuantity("scaling.position");
  const double alpha_f = scenario.GetQuantity("scaling.force");
  const double rate = scenario.GetQuantity("loop.rate");
  const double period = 1.0 / rate;
  const double band_min = scenario.GetQuantity("analysis.band_min");
  const double band_max = scenario.GetQuantity("analysis.band_max");
  if (!(band_max > band_min)) scenario.Fail("analysis.band_max", "must be above analysis.band_min");
  if (!(band_max < rate / 2)) scenario.Fail("analysis.band_max", "must be below the Nyquist frequency loop.rate/2");

  // The environment the hand feels through the lever in contact (architecture_models.h, docs/models.md §9.2).
  const assembly::ContactEnvironment environment = assembly::CalcContactEnvironment(scenario, slave);
  const double k_n = environment.contact_stiffness;
  const double k_c = environment.cantilever_stiffness;
  const double k_e = environment.stiffness;
  const double felt = alpha_f * alpha_p * k_e;
  const teleop::ImpedanceFunction z_e = [k_e](Complex s) { return Complex(k_e) / s; };

  const teleop::ControllerTwoPort architecture =
      teleop::MakeControllerTwoPort(assembly::BuildControllerTwoPortParams(scenario, alpha_p, alpha_f));
  const auto band = teleop::LogFrequencyGrid(2 * kPi * band_min, 2 * kPi * band_max, 200);
  const auto transparency = teleop::CalcTransparencyError(architecture.h, {z_e}, alpha_p, alpha_f, band);
  const auto all_frequencies = teleop::LogFrequencyGrid(2 * kPi * 1e-2, 2 * kPi * rate / 2, 400);
  const auto llewellyn = teleop::CheckLlewellyn(architecture.h, all_frequencies, architecture.poles);

  const double m_m = scenario.GetQuantity("master.mass");
  const double b_m = scenario.GetQuantity("master.damping");
  const teleop::StabilityBounds bounds =
      teleop::CalcStabilityBounds(assembly::BuildStabilityBoundsParams(scenario), architecture);
  const double colgate = bounds.colgate_schenkel_max_stiffness;
  const double abbott = teleop::CalcAbbottOkamuraMaxStiffness(
      b_m, period, scenario.GetQuantity("master.coulomb_friction"), scenario.GetQuantity("master.encoder_resolution"));
  const teleop::StiffnessInterval coupled = bounds.coupled;

  teleop::ZWidthParams zwidth;
  zwidth.mode = ParseMode(scenario.GetChoice("master.control_mode"));
  zwidth.device_mass = m_m;
  zwidth.device_damping = b_m;
  zwidth.sample_period_s = period;
  zwidth.force_gain = scenario.GetQuantity("master.force_gain");
  const double zwidth_stiffness = teleop::CalcZWidthMaxStiffness(zwidth);
  const double omega_1hz = 2 * kPi;
  const double z_min_1hz = std::abs(teleop::CalcZMin(zwidth, omega_1hz));
  const double z_max_1hz = std::abs(teleop::CalcZMax(zwidth, omega_1hz));

  const bool passive = felt < colgate;
  const bool coupled_stable = felt > coupled.lower && felt < coupled.upper;
  const std::string& name = scenario.GetChoice("controller.architecture");

  if (!options.plot_path.empty()) {
    const std::string table = options.plot_path + ".csv";
    {
      std::ofstream out(table);
      out << "frequency_Hz,transmitted_impedance_N_s_per_m,scaled_environment_impedance_N_s_per_m\n";
      for (double omega : teleop::LogFrequencyGrid(2 * kPi * band_min, 2 * kPi * rate / 2, 300)) {
        const Complex s(0.0, omega);
        const Complex z_t = teleop::TransmittedImpedance(architecture.h(s), z_e(s));
        char line[160];
        std::snprintf(line, sizeof line, "%.8g,%.8g,%.8g\n", omega / (2 * kPi), std::abs(z_t),
                      alpha_f * alpha_p * std::abs(z_e(s)));
        out << line;
      }
    }
    const PlotResult plot = RunPlotScript(
        "plot_impedance.py", {table, options.plot_path, "--title", name + ", α_f·α_p = " +
                                                                    FormatQuantity(alpha_f * alpha_p, "")});
    std::remove(table.c_str());
    if (!plot.written) std::cerr << "nanoteleop: warning: " << plot.warning << "\n";
  }

  if (options.json) {
    const nlohmann::json json = {
        {"architecture", name},
        {"loop_rate_Hz", rate},
        {"position_scale", alpha_p},
        {"force_scale", alpha_f},
        {"impedance_scale", alpha_f * alpha_p},
        {"power_scale", alpha_f / alpha_p},
        {"felt_contact_stiffness_N_per_m", felt},
        {"environment_stiffness_N_per_m", k_e},
        {"contact_model", scenario.GetChoice("interaction.contact.model")},
        {"contact_load_N", environment.contact_load},
        {"contact_radius_m", environment.contact_radius},
        {"contact_stiffness_N_per_m", k_n},
        {"cantilever_stiffness_N_per_m", k_c},
        {"llewellyn_absolutely_stable", llewellyn.verdict == teleop::LlewellynVerdict::kAbsolutelyStable},
        {"llewellyn_verdict", VerdictName(llewellyn.verdict)},
        {"llewellyn_min_margin", std::isfinite(llewellyn.min_margin) ? nlohmann::json(llewellyn.min_margin)
                                                                      : nlohmann::json(nullptr)},
        {"llewellyn_pole_condition", architecture.poles == teleop::PoleCondition::kVerifiedByStructure ? "verified"
                                     : architecture.poles == teleop::PoleCondition::kViolated           ? "violated"
                                                                                                        : "assumed"},
        {"colgate_schenkel_max_stiffness_N_per_m", colgate},
        {"abbott_okamura_max_stiffness_N_per_m", abbott},
        {"passive_at_felt_stiffness", passive},
        {"coupled_stability_max_felt_stiffness_N_per_m", coupled.upper},
        {"coupled_stability_min_felt_stiffness_N_per_m", coupled.lower},
        {"coupled_stable_at_felt_stiffness", coupled_stable},
        {"transparency_error_max", transparency.max_error},
        {"transparency_worst_frequency_Hz", transparency.omega_at_max / (2 * kPi)},
        {"transparency_band_Hz", {band_min, band_max}},
        {"z_width_control_mode", scenario.GetChoice("master.control_mode")},
        {"z_width_max_stiffness_N_per_m", zwidth_stiffness},
        {"z_width_min_impedance_at_1Hz_N_s_per_m", z_min_1hz},
        {"z_width_max_impedance_at_1Hz_N_s_per_m", z_max_1hz},
    };
    std::cout << json.dump(2) << "\n";
    return 0;
  }
  std::cout << "architecture " << name << " at " << FormatQuantity(rate, "Hz") << ", α_p = " << alpha_p
            << ", α_f = " << alpha_f << " (impedance ×" << alpha_f * alpha_p << ", power ×" << alpha_f / alpha_p
            << ")\n";
  std::cout << "felt contact stiffness " << FormatQuantity(felt, "N/m") << " (lever " << FormatQuantity(k_c, "N/m")
            << " in series with the " << scenario.GetChoice("interaction.contact.model") << " contact "
            << FormatQuantity(k_n, "N/m") << " at the load " << FormatQuantity(environment.contact_load, "N")
            << ", contact radius " << FormatQuantity(environment.contact_radius, "m") << ")\n";
  std::cout << "Llewellyn absolute stability: " << VerdictName(llewellyn.verdict) << " (min margin "
            << llewellyn.min_margin << ")\n";
  std::cout << "Colgate–Schenkel passivity bound: " << FormatQuantity(colgate, "N/m") << " -> "
            << (passive ? "passive" : "NOT passive") << " at the felt stiffness\n";
  std::cout << "coupled stability with the hand: " << FormatQuantity(coupled.lower, "N/m") << " < K < "
            << FormatQuantity(coupled.upper, "N/m") << " -> " << (coupled_stable ? "stable" : "UNSTABLE") << "\n";
  std::cout << "transparency error max " << transparency.max_error << " in " << FormatQuantity(band_min, "Hz") << "–"
            << FormatQuantity(band_max, "Hz") << " (worst at " << FormatQuantity(transparency.omega_at_max / (2 * kPi), "Hz")
            << ")\n";
  std::cout << "Z-width (" << scenario.GetChoice("master.control_mode") << "): stiffest passive wall "
            << FormatQuantity(zwidth_stiffness, "N/m") << "; at 1 Hz |Z_min| = " << z_min_1hz
            << " N*s/m, |Z_max| = " << z_max_1hz << " N*s/m\n";
  return 0;
}

}  // namespace nanoteleop::apps
