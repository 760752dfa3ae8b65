#include "runner/force_curve_experiment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "assembly/scenario_errors.h"
#include "assembly/slave_setup.h"
#include "common/validation.h"
#include "runner/log_writer.h"
#include "simulation/force_curve.h"

namespace nanoteleop::runner {
namespace {

// Thrown from the per-sample callback to unwind out of the force-curve driver when the stop flag is set.
struct StopRequested {};

nlohmann::json ToJson(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

struct ForceCurveModels {
  assembly::SlaveSetup setup;
  simulation::ForceCurveParams params;
  std::unique_ptr<simulation::SlaveModel> slave;
};

ForceCurveModels BuildForceCurveModels(const config::Scenario& scenario) {
  if (scenario.GetQuantityOrAuto("run.duration")) {
    scenario.Fail("run.duration", "must be auto for experiment.kind = force_curve (the ramps set the duration)");
  }
  ForceCurveModels models;
  assembly::AsScenarioError(scenario, [&] {
    models.setup = assembly::BuildSlaveSetup(scenario);
    models.params = assembly::BuildForceCurveParams(scenario);
    models.params.ValidateOrThrow();
    models.slave = simulation::MakeSlaveModel(models.setup.kind, models.setup.slave);
    return 0;
  });
  return models;
}

constexpr LogColumn kForceCurveColumns[] = {
    {"sequence", "", LogColumnKind::kInteger},        {"time_s", "s", LogColumnKind::kReal},
    {"piezo_position_m", "m", LogColumnKind::kReal},  {"deflection_m", "m", LogColumnKind::kReal},
    {"gap_m", "m", LogColumnKind::kReal},             {"force_N", "N", LogColumnKind::kReal},
    {"tip_sample_force_N", "N", LogColumnKind::kReal}, {"segment", "", LogColumnKind::kText},
};

void AppendRow(RunLog& log, long sequence, const simulation::ForceCurveSample& s) {
  log.AppendRow()
      .Integer(sequence)
      .Real(s.time_s)
      .Real(s.piezo_position_m)
      .Real(s.deflection_m)
      .Real(s.gap_m)
      .Real(s.force_N)
      .Real(s.tip_sample_force_N)
      .Text(s.segment == simulation::ForceCurveSegment::kApproach ? "approach" : "retract");
}

// ∫ max(−F, 0) dZ over the retraction (F = k_c·δ, Z the stage position), by the trapezoid over the samples from
// the turning point on — every tick is a sample here (assembly sets tick = output_interval) — with the slave's
// events inserted where they happened: a jump-off contributes its branch end (Z, k_c·δ_before) and its landing
// (Z, k_c·δ_after) at the same Z, so no trapezoid bridges the jump. Bridging it cost ½·F_po·ΔZ per curve (the
// grid-dependent ~4e-4 of the sample-only sum); what remains is the trapezoid's O(ΔZ²) on the smooth branches.
double CalcAdhesionEnergy(const simulation::ForceCurveResult& result, double k) {
  const auto& samples = result.samples;
  const auto first_retract =
      std::find_if(samples.begin(), samples.end(), [](const simulation::ForceCurveSample& s) {
        return s.segment == simulation::ForceCurveSegment::kRetract;
      });
  if (first_retract == samples.end()) return 0.0;
  const auto turn = first_retract == samples.begin() ? first_retract : first_retract - 1;
  double energy = 0.0;
  double z = turn->piezo_position_m;
  double adhesive = std::max(-turn->force_N, 0.0);
  const auto add = [&](double next_z, double force) {
    const double next = std::max(-force, 0.0);
    energy += 0.5 * (adhesive + next) * (next_z - z);
    z = next_z;
    adhesive = next;
  };
  auto event = std::find_if(result.events.begin(), result.events.end(),
                            [&](const simulation::SlaveEvent& e) { return e.time > turn->time_s; });
  for (auto sample = turn + 1; sample != samples.end(); ++sample) {
    for (; event != result.events.end() && event->time <= sample->time_s; ++event) {
      add(event->piezo_position, k * event->deflection_before);
      add(event->piezo_position, k * event->deflection_after);
    }
    add(sample->piezo_position_m, sample->force_N);
  }
  return energy;
}

}  // namespace

RunResult RunForceCurveExperiment(const config::Scenario& scenario, const RunOptions& options,
                                  nlohmann::json& summary) {
  ForceCurveModels models = BuildForceCurveModels(scenario);
  const simulation::ForceCurveParams& params = models.params;
  const long every = scenario.GetInteger("logging.every");
  const double k = models.slave->cantilever_stiffness();
  const double a0 = models.slave->tip_sample().contact_gap();
  const double travel = (params.start - params.end) + (params.retract_end - params.end);
  RunResult run;
  run.log = RunLog(kForceCurveColumns);
  const double expected_samples = travel / (params.speed * params.output_interval) + 3.0;
  LogWriter log(run.log, options, scenario.GetInteger("logging.block_rows"),
                static_cast<std::size_t>(expected_samples / static_cast<double>(every)) + 1);
  // Running results from the samples, so an interrupted run still reports what it saw (its adhesion energy is
  // the trapezoid over its retract samples; a complete run's is CalcAdhesionEnergy's).
  double adhesion_energy = 0.0;
  double sample_pull_off = 0.0;
  double max_indentation = 0.0;
  double last_time = 0.0;
  std::optional<simulation::ForceCurveSample> previous_retract;
  long sequence = 0;
  double max_gap = -std::numeric_limits<double>::infinity();
  const auto on_sample = [&](const simulation::ForceCurveSample& sample) {
    if (options.stop && options.stop->load(std::memory_order_relaxed)) throw StopRequested{};
    max_gap = std::max(max_gap, sample.gap_m);
    if (sequence % every == 0) {
      AppendRow(run.log, sequence, sample);
      log.RowAppended();
    }
    ++sequence;
    last_time = sample.time_s;
    max_indentation = std::max(max_indentation, a0 - sample.gap_m);
    if (sample.segment == simulation::ForceCurveSegment::kRetract) {
      const double adhesive = std::max(-sample.force_N, 0.0);
      sample_pull_off = std::max(sample_pull_off, adhesive);
      if (previous_retract) {
        const double previous_adhesive = std::max(-previous_retract->force_N, 0.0);
        adhesion_energy += 0.5 * (adhesive + previous_adhesive) *
                           (sample.piezo_position_m - previous_retract->piezo_position_m);
      }
      previous_retract = sample;
    }
    if (options.progress) {
      const double done = sample.segment == simulation::ForceCurveSegment::kApproach
                              ? params.start - sample.piezo_position_m
                              : (params.start - params.end) + (sample.piezo_position_m - params.end);
      options.progress(std::clamp(done / travel, 0.0, 1.0));
    }
  };

  const auto wall_start = std::chrono::steady_clock::now();
  simulation::ForceCurveResult result;
  try {
    result = simulation::RunForceCurve(*models.slave, params, on_sample);
  } catch (const StopRequested&) {
    run.interrupted = true;
  }
  log.Finish();
  run.rows = log.rows();
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double simulated = run.interrupted ? last_time : result.summary.simulated_time_s;
  run.real_time_factor = run.wall_time_s > 0 ? simulated / run.wall_time_s : 0.0;
  if (!run.interrupted && result.status != simulation::SlaveStatus::kOk) {
    run.ok = false;
    run.message = "slave model failed: " + result.message;
  }

  if (sequence > 0) run.max_gap_m = max_gap;
  const auto& s = result.summary;
  std::optional<double> jump_piezo, jump_gap, jump_force;
  // An interrupted run reports the largest adhesion its samples saw, without a position.
  std::optional<double> pull_off = sample_pull_off;
  std::optional<double> pull_off_piezo;
  if (!run.interrupted) {
    jump_piezo = s.jump_in_piezo_position_m;
    jump_gap = s.jump_in_gap_m;
    jump_force = s.jump_in_force_N;
    pull_off = s.pull_off_force_N;
    pull_off_piezo = s.pull_off_piezo_position_m;
    max_indentation = s.max_indentation_m;
    adhesion_energy = CalcAdhesionEnergy(result, k);
  }
  run.summary = {
      {"jump_in_piezo_position_m", jump_piezo},
      {"jump_in_gap_m", jump_gap},
      {"jump_in_force_N", jump_force},
      {"pull_off_force_N", pull_off},
      {"pull_off_piezo_position_m", pull_off_piezo},
      {"adhesion_energy_J", adhesion_energy},
      {"max_indentation_m", std::max(max_indentation, 0.0)},
  };
  for (const auto& value : run.summary) summary[value.name] = ToJson(value.value);
  summary["pull_off_status"] = run.interrupted ? "interrupted" : simulation::PullOffStatusName(s.pull_off_status);
  summary["pull_off_branch_end"] = !run.interrupted && s.pull_off_branch_end
                                       ? nlohmann::json(simulation::PullOffBranchEndName(*s.pull_off_branch_end))
                                       : nlohmann::json(nullptr);
  summary["trigger_reached"] = !run.interrupted && s.trigger_reached;
  summary["simulated_time_s"] = simulated;
  summary["model"] = models.setup.kind == simulation::SlaveModelKind::kDynamic ? "dynamic" : "quasi_static";
  summary["cantilever_stiffness_N_per_m"] = k;
  summary["cantilever_resonance_frequency_Hz"] = models.setup.slave.cantilever.resonance_frequency;
  summary["samples"] = sequence;
  return run;
}

void ValidateForceCurve(const config::Scenario& scenario) { BuildForceCurveModels(scenario); }

void DescribeForceCurveValues(const config::Scenario& scenario, DerivedValueNotes& notes) {
  DescribeSlavePlantValues(scenario, notes);
  const simulation::ForceCurveParams params = assembly::BuildForceCurveParams(scenario);
  NoteIfAuto(scenario, notes, "force_curve.trigger_force", "no trigger");
  NoteIfAuto(scenario, notes, "force_curve.retract_end", common::FormatQuantity(params.retract_end, "m"));
  NoteIfAuto(scenario, notes, "force_curve.output_interval", common::FormatQuantity(params.output_interval, "s"));
  const double travel = (params.start - params.end) + (params.retract_end - params.end);
  NoteIfAuto(scenario, notes, "run.duration",
             common::FormatQuantity(travel / params.speed, "s") + " at most (the approach may stop at the trigger)");
}

}  // namespace nanoteleop::runner
