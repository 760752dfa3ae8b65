#pragma once
/// The run loop shared by the experiment kinds that drive a session/ Session (teleoperation, particle_pushing):
/// step to the end, honour the stop flag, report progress, log every N-th tick, stop at a slave failure, and fill
/// the RunResult's rows, wall time and real-time factor. Needs NANOTELEOP_HAVE_SESSION.

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "runner/log_writer.h"
#include "runner/runner.h"
#include "session/session.h"

namespace nanoteleop::runner {

/// Replay: the logged operator drive force (RunOptions::replay_operator_drive_force) becomes the session's input.
inline void ApplyReplayInput(const RunOptions& options, session::SessionParams& params) {
  for (const auto& drive : options.replay_operator_drive_force) {
    params.master.recorded_operator_drive_force.emplace_back(drive[0], drive[1], drive[2]);
  }
}

/// `observe(sample)` sees every tick (for the kind's own statistics); `append(sample, row)` fills the log row of a
/// logged tick (`row` = the next row of the RunLog of `columns`), which is written to log.csv in blocks of
/// `block_rows` (runner/log_writer.h). Returns the RunResult with its log, without summary.
template <typename Observe, typename Append>
RunResult RunSessionLoop(session::Session& session, const RunOptions& options, long every, long block_rows,
                         std::span<const LogColumn> columns, Observe&& observe, Append&& append) {
  RunResult run;
  run.log = RunLog(columns);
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
    run.max_gap_m = std::max(run.max_gap_m.value_or(sample.gap_m), sample.gap_m);
    observe(sample);
    if (sample.sequence % static_cast<std::uint64_t>(every) == 0) {
      append(sample, run.log.AppendRow());
      log.RowAppended();
    }
    if (sample.slave_status != 0) {
      run.ok = false;
      run.message = "slave model failed: " + std::string(session.slave().failure_message());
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
