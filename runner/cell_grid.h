#pragma once
/// What the grid kinds (stability_map, delay_robustness) share: each cell is one in-memory session run whose verdict
/// becomes one row of log.csv, written in cell order as the cells finish (runner/log_writer.h), with one progress bar
/// over all cells; the run's simulated time is the sum over the cells and its largest gap the largest of theirs.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "runner/log_writer.h"
#include "runner/runner.h"
#include "session/session_sample.h"

namespace nanoteleop::runner {

/// Every logged state and the observed energy of the tick are finite.
bool SessionSampleFinite(const session::SessionSample& s) noexcept;

/// The progress of tick `sequence` of `total` in the cell after `done_before` of `cells` (every 256th tick).
void ReportCellProgress(const RunOptions& options, double done_before, double cells, std::uint64_t sequence,
                        std::uint64_t total);

/// The log of a grid run: `run.log` gets `columns`; a kind appends one row per finished cell and calls CellDone.
class CellGridLog {
 public:
  CellGridLog(RunResult& run, std::span<const LogColumn> columns, const RunOptions& options, long block_rows,
              std::size_t cells);
  /// After the cell's row was appended: writes it out when a block is full and counts its time and gap.
  void CellDone(double simulated_time_s, const std::optional<double>& max_gap_m);
  /// Writes the rest of the log; sets the run's rows, wall time and real-time factor; reports the end.
  void Finish();
  double simulated_time_s() const noexcept { return simulated_s_; }

 private:
  RunResult& run_;
  const RunOptions& options_;
  LogWriter writer_;
  double simulated_s_ = 0.0;
  const std::chrono::steady_clock::time_point wall_start_ = std::chrono::steady_clock::now();
};

}  // namespace nanoteleop::runner
