#include "runner/teleoperation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <variant>
#include <nlohmann/json.hpp>

#include "assembly/slave_setup.h"
#include "common/validation.h"
#include "runner/log_writer.h"
#include "runner/scenario_errors.h"

#ifdef NANOTELEOP_HAVE_SESSION
#include "runner/session_loop.h"
#include "session/session.h"
#include "session/touch_scenario.h"
#endif

namespace nanoteleop::runner {

#ifdef NANOTELEOP_HAVE_SESSION
namespace {

teleop::ForceFilterParams FirstOrderFilter(double cutoff_hz, double dt) {
  teleop::ForceFilterParams filter;
  filter.kind = teleop::ForceFilterKind::kFirstOrder;
  filter.low_pass.cutoff_hz = cutoff_hz;
  filter.low_pass.sample_period_s = dt;
  return filter;
}

void ApplyController(const config::Scenario& scenario, double dt, teleop::ControllerConfig& controller) {
  controller.kind = teleop::ParseControllerKind(scenario.GetChoice("controller.architecture"));
  const teleop::ForceFilterParams filter = FirstOrderFilter(scenario.GetQuantity("controller.force_filter_cutoff"), dt);
  const Eigen::Vector3d pd_stiffness = Eigen::Vector3d::Constant(scenario.GetQuantity("controller.master_pd_stiffness"));
  const Eigen::Vector3d pd_damping = Eigen::Vector3d::Constant(scenario.GetQuantity("controller.master_pd_damping"));
  controller.force_reflecting.virtual_damping =
      Eigen::Vector3d::Constant(scenario.GetQuantity("controller.virtual_damping"));
  controller.force_reflecting.force_filter = filter;
  controller.position_position.master_stiffness = pd_stiffness;
  controller.position_position.master_damping = pd_damping;
  auto& four = controller.four_channel;
  four.master_mass = Eigen::Vector3d::Constant(scenario.GetQuantity("master.mass"));
  four.master_damping = Eigen::Vector3d::Constant(scenario.GetQuantity("master.damping"));
  four.master_pd_stiffness = pd_stiffness;
  four.master_pd_damping = pd_damping;
  four.sample_period_s = dt;
  four.force_filter = filter;
  controller.virtual_coupling.coupling_stiffness =
      Eigen::Vector3d::Constant(scenario.GetQuantity("controller.coupling_stiffness"));
  controller.virtual_coupling.coupling_damping =
      Eigen::Vector3d::Constant(scenario.GetQuantity("controller.coupling_damping"));
  controller.virtual_coupling.force_filter = filter;
}

session::SessionParams BuildParamsOrThrow(const config::Scenario& scenario) {
  const assembly::SlaveSetup setup = assembly::BuildSlaveSetup(scenario);
  session::TouchScenarioOptions options;
  options.loop_rate_hz = scenario.GetQuantity("loop.rate");
  options.slave_model = setup.kind;
  options.cantilever_stiffness = setup.slave.cantilever.stiffness;
  options.capillary = scenario.GetBoolean("interaction.capillary.enabled");
  options.seed = static_cast<std::uint64_t>(scenario.GetInteger("run.seed"));
  const double alpha_p = scenario.GetQuantity("scaling.position");
  const double alpha_p_lateral = scenario.GetQuantity("scaling.position_lateral");
  options.scale_factors.slave_meters_per_master_meter = Eigen::Vector3d(alpha_p_lateral, alpha_p_lateral, alpha_p);
  options.scale_factors.master_newtons_per_tip_newton = Eigen::Vector3d::Constant(scenario.GetQuantity("scaling.force"));
  session::SessionParams params = session::MakeTouchSessionParams(options);

  // The slave is the scenario's: tip, sample, interaction, cantilever, z piezo (the sensor is calibrated with k_c).
  params.slave.slave.tip_sample = setup.slave.tip_sample;
  params.slave.slave.cantilever = setup.slave.cantilever;
  params.slave.slave.piezo = setup.slave.piezo;
  params.slave.sensor.normal_spring_constant = setup.slave.cantilever.stiffness;

  auto& device = std::get<teleop::HapticDevice3Params>(params.master.device);
  device.mass = scenario.GetQuantity("master.mass");
  device.damping = scenario.GetQuantity("master.damping");
  device.max_force = scenario.GetQuantity("master.max_force");
  device.coulomb_friction = scenario.GetQuantity("master.coulomb_friction");
  device.encoder_resolution = scenario.GetQuantity("master.encoder_resolution");
  auto& human = params.master.human;
  human.arm_mass = scenario.GetQuantity("operator.mass");
  human.arm_damping = scenario.GetQuantity("operator.damping");
  human.arm_stiffness = scenario.GetQuantity("operator.stiffness");
  ApplyController(scenario, 1.0 / options.loop_rate_hz, params.controller);
  if (const auto duration = scenario.GetQuantityOrAuto("run.duration")) params.duration_s = *duration;
  params.ValidateOrThrow();
  return params;
}

}  // namespace

bool TeleoperationAvailable() { return true; }

session::SessionParams BuildTeleoperationParams(const config::Scenario& scenario) {
  return AsScenarioError(scenario, [&] { return BuildParamsOrThrow(scenario); });
}

void ValidateTeleoperation(const config::Scenario& scenario) {
  // Building the session also validates the controller with the session's scales and periods, and finds the
  // slave's initial equilibrium.
  AsScenarioError(scenario, [&] {
    session::Session probe(BuildParamsOrThrow(scenario));
    return 0;
  });
}

RunResult RunTeleoperationExperiment(const config::Scenario& scenario, const RunOptions& options,
                                     nlohmann::json& summary) {
  session::SessionParams params = BuildTeleoperationParams(scenario);
  ApplyReplayInput(options, params);
  const long every = scenario.GetInteger("logging.every");
  LogWriter log((std::filesystem::path(options.out_dir) / "log.csv").string(),
                "sequence,time_s,master_position_m,master_force_N,operator_force_N,slave_position_m,"
                "slave_reference_m,tip_force_N,tip_force_measured_N,gap_m,deflection_m,contact_state,neck_formed,"
                "clutch_engaged,energy_observed_J,operator_drive_force_x_N,operator_drive_force_y_N,"
                "operator_drive_force_z_N",
                scenario.GetInteger("logging.block_rows"));
  session::Session session(params);
  char line[512];
  const auto format = [&line](const session::SessionSample& s) {
    const int n = std::snprintf(
        line, sizeof line,
        "%llu,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%d,%d,%d,%.12g,%.17g,%.17g,%.17g\n",
        static_cast<unsigned long long>(s.sequence), s.time_s, s.p_MH[2], s.f_H_M[2], s.f_human[2], s.p_ST[2],
        s.p_ST_reference[2], s.f_T_S[2], s.f_T_S_measured[2], s.gap_m, s.deflection_m, s.in_contact ? 1 : 0,
        s.neck_formed ? 1 : 0, s.clutch_engaged ? 1 : 0, s.energy_observed_J[2], s.f_operator_drive[0],
        s.f_operator_drive[1], s.f_operator_drive[2]);
    return std::string_view(line, static_cast<std::size_t>(std::max(n, 0)));
  };
  RunResult run = RunSessionLoop(session, options, every, log, [](const session::SessionSample&) {}, format);
  const session::SessionSummary s = session.summary();
  run.summary = {
      {"felt_pull_off_force_N", s.felt_pull_off_force_N},
      {"felt_jump_in_force_N", s.jump_in_detected ? std::optional<double>(s.felt_jump_in_force_N) : std::nullopt},
      {"force_tracking_rms_error_N", s.force_tracking_rms_N},
      {"position_tracking_rms_error_m", s.position_tracking_rms_m},
      {"max_master_force_N", s.max_master_force_N},
      {"slave_pull_off_force_N", s.slave_pull_off_force_N},
      {"slave_jump_in_force_N", s.jump_in_detected ? std::optional<double>(s.slave_jump_in_force_N) : std::nullopt},
      {"min_energy_observed_J", s.min_energy_observed_J},
  };
  for (const auto& value : run.summary) {
    summary[value.name] = value.value ? nlohmann::json(*value.value) : nlohmann::json(nullptr);
  }
  summary["passive"] = s.passive;
  summary["jump_in_detected"] = s.jump_in_detected;
  summary["simulated_time_s"] = s.simulated_time_s;
  summary["samples"] = s.num_ticks;
  summary["stale_feedback_ticks"] = s.stale_feedback_ticks;
  summary["device_saturated_ticks"] = s.device_saturated_ticks;
  return run;
}

void DescribeTeleoperationValues(const config::Scenario& scenario, DerivedValueNotes& notes) {
  DescribeSlavePlantValues(scenario, notes);
  const session::SessionParams params = BuildTeleoperationParams(scenario);
  NoteIfAuto(scenario, notes, "run.duration",
             common::FormatQuantity(params.duration_s > 0 ? params.duration_s : params.intention.duration(), "s"));
}

#else

bool TeleoperationAvailable() { return false; }
void DescribeTeleoperationValues(const config::Scenario& scenario, DerivedValueNotes& notes) {
  DescribeSlavePlantValues(scenario, notes);
}
void ValidateTeleoperation(const config::Scenario& scenario) {
  scenario.Fail("experiment.kind", "needs the session module, which is not part of this build");
}
RunResult RunTeleoperationExperiment(const config::Scenario& scenario, const RunOptions&, nlohmann::json&) {
  ValidateTeleoperation(scenario);
  return {};
}

#endif

}  // namespace nanoteleop::runner
