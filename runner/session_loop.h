#pragma once
/// The run loop shared by the experiment kinds that drive a session/ Session (teleoperation, particle_pushing):
/// step to the end, honour the stop flag, report progress, log every N-th tick, stop at a slave failure, and fill
/// the RunResult's rows, wall time and real-time factor.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "assembly/teleoperation_setup.h"
#include "runner/log_writer.h"
#include "runner/runner.h"
#include "session/master_side.h"
#include "session/session.h"
#include "session/slave_side.h"

namespace nanoteleop::runner {

/// What RunOptions give a session: the logged operator drive force of a replay
/// (RunOptions::replay_operator_drive_force) as its input, and the process's incarnation id of a distributed run
/// (RunOptions::session_incarnation, stamped on its messages for the peer's watchdog).
inline void ApplySessionRunOptions(const RunOptions& options, session::SessionParams& params) {
  if (options.session_incarnation) params.safety.incarnation = *options.session_incarnation;
  if (options.replay_operator_drive_force.empty()) return;
  params.master.recorded_operator_drive_force.clear();  // replaces an operator input file's force
  for (const auto& drive : options.replay_operator_drive_force) {
    params.master.recorded_operator_drive_force.emplace_back(drive[0], drive[1], drive[2]);
  }
}

/// The link columns every session log ends with (docs/run.md): per direction the messages sent, delivered and lost
/// so far, and the age of the newest message the receiver holds (empty before the first).
inline constexpr LogColumn kSessionLinkColumns[] = {
    {"link_command_sent", "", LogColumnKind::kInteger},
    {"link_command_delivered", "", LogColumnKind::kInteger},
    {"link_command_lost", "", LogColumnKind::kInteger},
    {"link_command_age_s", "s", LogColumnKind::kOptionalReal},
    {"link_feedback_sent", "", LogColumnKind::kInteger},
    {"link_feedback_delivered", "", LogColumnKind::kInteger},
    {"link_feedback_lost", "", LogColumnKind::kInteger},
    {"link_feedback_age_s", "s", LogColumnKind::kOptionalReal},
};

/// After them, the last columns of every session log: the true network energy per axis
/// (session::SessionSample::energy_network_J, docs/models.md §10.6).
inline constexpr LogColumn kSessionEnergyColumns[] = {
    {"energy_network_x_J", "J", LogColumnKind::kReal},
    {"energy_network_y_J", "J", LogColumnKind::kReal},
    {"energy_network_z_J", "J", LogColumnKind::kReal},
};

inline void AppendSessionTailFields(const session::SessionSample& sample, RunLog::RowAppender& row) {
  for (const session::SessionLinkSample* link : {&sample.command_link, &sample.feedback_link}) {
    row.Integer(static_cast<long long>(link->sent))
        .Integer(static_cast<long long>(link->delivered))
        .Integer(static_cast<long long>(link->lost))
        .Optional(std::isnan(link->newest_age_s) ? std::nullopt : std::optional<double>(link->newest_age_s));
  }
  for (const double energy : sample.energy_network_J) row.Real(energy);
}

/// The passivity values of summary.json (docs/run.md): the method, the minimum of the true network energy and what
/// the passivity controllers dissipated.
inline void AddSessionPassivitySummary(const session::SessionParams& params, const session::SessionSummary& summary,
                                       nlohmann::json& out) {
  out["passivity_method"] = std::string(teleop::PassivityMethodName(params.passivity_method));
  out["min_energy_network_J"] = summary.min_energy_network_J;
  out["dissipated_energy_J"] = summary.dissipated_energy_J;
  out["dissipated_master_J"] = summary.dissipated_master_J;
  out["dissipated_slave_J"] = summary.dissipated_slave_J;
}

/// summary.json "distributed" of a session whose slave ran in another process (docs/distributed.md): the clock and
/// what the transport counted. Absent in process.
inline void AddDistributedSummary(const session::Session& session, nlohmann::json& out) {
  const session::SlavePeer& peer = session.slave_peer();
  if (peer.local() != nullptr) return;
  const session::PeerLinkCounters c = peer.link_counters();
  out["distributed"] = {{"clock", std::string(peer.clock())},
                        {"frames_sent", c.frames_sent},
                        {"frames_received", c.frames_received},
                        {"deadline_misses", c.deadline_misses},
                        {"overruns", c.overruns},
                        {"max_lateness_s", c.max_lateness_s},
                        {"peer_restarts", c.peer_restarts}};
}

/// The columns a session log carries after its kind's own, before the link columns, when the controller renders the
/// slave's local force model (SessionParams::force_feedback = kLocalModel, docs/models.md §10.7; docs/run.md): the
/// model force f̂_T_S.z the master rendered and its gradient G_z. Absent with the measured force feedback.
inline constexpr LogColumn kLocalModelColumns[] = {
    {"local_model_force_z_N", "N", LogColumnKind::kReal},
    {"local_model_gradient_z_N_per_m", "N/m", LogColumnKind::kReal},
};

/// The columns a session log carries after the local model's, before the link columns, with the safety on
/// (SessionParams::safety.enabled, docs/safety.md; docs/run.md): the master gate's mode (engaged, safe_stop,
/// rejoining), its feedback watchdog's state (waiting_for_peer, linked, lost, peer_restarted) and whether the slave
/// holds (1) or follows (0) (kSlaveSafeHold of the feedback it sent). Absent with the safety off.
inline constexpr LogColumn kSafetyColumns[] = {
    {"safety_master_mode", "", LogColumnKind::kText},
    {"safety_feedback_link", "", LogColumnKind::kText},
    {"safety_slave_hold", "", LogColumnKind::kInteger},
};

inline void AppendSafetyFields(const session::SessionSample& sample, RunLog::RowAppender& row) {
  row.Text(teleop::MasterSafetyModeName(static_cast<teleop::MasterSafetyMode>(sample.safety_master_mode)))
      .Text(teleop::LinkStateName(static_cast<teleop::LinkState>(sample.safety_feedback_link)))
      .Integer((sample.slave_flags & teleop::kSlaveSafeHold) != 0u ? 1 : 0);
}

/// The safety values of summary.json (docs/run.md), with the safety on only: the master gate's counters and its
/// feedback watchdog's losses, restarts and longest gap; with the slave in this process, the slave hold's counters
/// and its command watchdog's (a remote slave reports its own).
inline void AddSessionSafetySummary(const session::Session& session, nlohmann::json& out) {
  if (!session.params().safety.enabled) return;
  const auto watchdog = [](const teleop::LinkWatchdogState& w) {
    return nlohmann::json{{"state", std::string(teleop::LinkStateName(w.state))},
                          {"losses", w.losses},
                          {"restarts", w.restarts},
                          {"longest_gap_s", w.longest_gap_s}};
  };
  const teleop::MasterSafetyState& gate = session.master().safety_state();
  nlohmann::json safety;
  safety["master"] = {{"mode", std::string(teleop::MasterSafetyModeName(gate.mode))},
                      {"trips", gate.trips},
                      {"re_enables", gate.re_enables},
                      {"refused_re_enables", gate.refused_re_enables},
                      {"rejoins", gate.rejoins},
                      {"emergency_stops", gate.emergency_stops},
                      {"feedback_watchdog", watchdog(session.master().watchdog_state())}};
  if (const session::SlaveSide* slave = session.slave_peer().local()) {
    const teleop::SlaveHoldState& hold = slave->hold_state();
    safety["slave"] = {{"mode", std::string(teleop::SlaveSafetyModeName(hold.mode))},
                       {"holds", hold.holds},
                       {"resumes", hold.resumes},
                       {"ignored_commands", hold.ignored_commands},
                       {"command_watchdog", watchdog(slave->watchdog_state())}};
  }
  out["safety"] = std::move(safety);
}

/// The link statistics of summary.json: per direction what the emulator counted (teleop::LinkDirectionStats).
inline nlohmann::json SessionLinkSummary(const session::SessionSummary& summary) {
  nlohmann::json link;
  for (const auto& [name, stats] : {std::pair{"command", &summary.command_link},
                                    std::pair{"feedback", &summary.feedback_link}}) {
    link[name] = {{"sent", stats->sent},
                  {"delivered", stats->forwarded},
                  {"lost", stats->lost + stats->lost_outage + stats->overflow},
                  {"lost_by_loss", stats->lost},
                  {"lost_in_outage", stats->lost_outage},
                  {"overflow", stats->overflow},
                  {"reordered", stats->reordered},
                  {"duplicated", stats->duplicated},
                  {"stale", stats->stale}};
  }
  return link;
}

/// The run's transparency of summary.json (session/force_transparency.h): the engaged contact ticks counted and,
/// per axis, the gain, normalized rms error and correlation of the felt against the scaled environment force
/// (null where undefined).
inline nlohmann::json SessionTransparencySummary(const session::SessionSummary& summary) {
  const auto number = [](double value) { return std::isnan(value) ? nlohmann::json(nullptr) : nlohmann::json(value); };
  nlohmann::json transparency;
  transparency["contact_ticks"] = summary.transparency_ticks;
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const session::ForceTransparency& t = summary.transparency[axis];
    transparency[kAxes[axis]] = {{"gain", number(t.gain)},
                                 {"normalized_rms_error", number(t.normalized_rms_error)},
                                 {"correlation", number(t.correlation)}};
  }
  return transparency;
}

/// The columns of a session's log.csv: the kind's `columns`, then kLocalModelColumns when the session renders the
/// local force model, kSafetyColumns with the safety on, then kSessionLinkColumns and kSessionEnergyColumns.
inline std::vector<LogColumn> SessionLogColumns(const session::SessionParams& params,
                                                std::span<const LogColumn> columns) {
  std::vector<LogColumn> all_columns(columns.begin(), columns.end());
  if (params.force_feedback == teleop::ForceFeedbackSource::kLocalModel) {
    all_columns.insert(all_columns.end(), std::begin(kLocalModelColumns), std::end(kLocalModelColumns));
  }
  if (params.safety.enabled) all_columns.insert(all_columns.end(), std::begin(kSafetyColumns), std::end(kSafetyColumns));
  all_columns.insert(all_columns.end(), std::begin(kSessionLinkColumns), std::end(kSessionLinkColumns));
  all_columns.insert(all_columns.end(), std::begin(kSessionEnergyColumns), std::end(kSessionEnergyColumns));
  return all_columns;
}

/// The fields of SessionLogColumns after the kind's own, in their order.
inline void AppendSessionLogFields(const session::SessionParams& params, const session::SessionSample& sample,
                                   RunLog::RowAppender& row) {
  if (params.force_feedback == teleop::ForceFeedbackSource::kLocalModel) {
    row.Real(sample.f_T_S_model[2]).Real(sample.model_gradient[2]);
  }
  if (params.safety.enabled) AppendSafetyFields(sample, row);
  AppendSessionTailFields(sample, row);
}

/// `observe(sample)` sees every tick (for the kind's own statistics); `append(sample, row)` fills the log row of a
/// logged tick (`row` = the next row of the RunLog of `columns` followed by kLocalModelColumns when the session
/// renders the local force model, kSafetyColumns with the safety on, then kSessionLinkColumns and
/// kSessionEnergyColumns, which the loop fills after `append`), which is written to log.csv in blocks of `block_rows` (runner/log_writer.h). Returns the RunResult
/// with its log and the session's load-time warnings (assembly::CalcForceFeedbackWarnings), without summary.
template <typename Observe, typename Append>
RunResult RunSessionLoop(session::Session& session, const RunOptions& options, long every, long block_rows,
                         std::span<const LogColumn> columns, Observe&& observe, Append&& append) {
  RunResult run;
  run.warnings = assembly::CalcForceFeedbackWarnings(session.params());
  run.log = RunLog(SessionLogColumns(session.params(), columns));
  LogWriter log(run.log, options, block_rows,
                static_cast<std::size_t>(session.num_ticks_total() / static_cast<std::uint64_t>(every)) + 1);
  const std::uint64_t total = session.num_ticks_total();
  const auto wall_start = std::chrono::steady_clock::now();
  while (!session.finished()) {
    if (options.stop && options.stop->load(std::memory_order_relaxed)) {
      run.interrupted = true;
      break;
    }
    const session::SessionSample& sample = session.Step();
    if (options.on_sample) options.on_sample(sample);
    run.max_gap_m = std::max(run.max_gap_m.value_or(sample.gap_m), sample.gap_m);
    observe(sample);
    if (sample.sequence % static_cast<std::uint64_t>(every) == 0) {
      RunLog::RowAppender row = run.log.AppendRow();
      append(sample, row);
      AppendSessionLogFields(session.params(), sample, row);
      log.RowAppended();
    }
    if (sample.slave_status != 0) {
      run.ok = false;
      run.message = sample.slave_status == session::kSlaveLinkLost
                        ? std::string(session::FailureMessage(session.slave_record()))
                        : "slave model failed: " + std::string(session::FailureMessage(session.slave_record()));
      break;
    }
    if (options.progress && total > 0) {
      options.progress(static_cast<double>(sample.sequence + 1) / static_cast<double>(total));
    }
  }
  log.Finish();
  run.rows = log.rows();
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double simulated = session.summary().simulated_time_s;
  run.real_time_factor = run.wall_time_s > 0 ? simulated / run.wall_time_s : 0.0;
  return run;
}

}  // namespace nanoteleop::runner
