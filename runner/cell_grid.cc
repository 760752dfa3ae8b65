#include "runner/cell_grid.h"

#include <algorithm>
#include <cmath>

namespace nanoteleop::runner {
namespace {

RunLog& ResetLog(RunResult& run, std::span<const LogColumn> columns) {
  run.log = RunLog(columns);
  return run.log;
}

}  // namespace

bool SessionSampleFinite(const session::SessionSample& s) noexcept {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(s.p_MH[i]) || !std::isfinite(s.f_H_M[i]) || !std::isfinite(s.p_ST[i]) ||
        !std::isfinite(s.f_T_S[i]) || !std::isfinite(s.energy_observed_J[i])) {
      return false;
    }
  }
  return true;
}

void ReportCellProgress(const RunOptions& options, double done_before, double cells, std::uint64_t sequence,
                        std::uint64_t total) {
  if (options.progress && total > 0 && sequence % 256 == 0) {
    options.progress((done_before + static_cast<double>(sequence + 1) / static_cast<double>(total)) / cells);
  }
}

CellGridLog::CellGridLog(RunResult& run, std::span<const LogColumn> columns, const RunOptions& options,
                         long block_rows, std::size_t cells)
    : run_(run), options_(options), writer_(ResetLog(run, columns), options, block_rows, cells) {}

void CellGridLog::CellDone(double simulated_time_s, const std::optional<double>& max_gap_m) {
  simulated_s_ += simulated_time_s;
  if (max_gap_m) run_.max_gap_m = std::max(run_.max_gap_m.value_or(*max_gap_m), *max_gap_m);
  writer_.RowAppended();
}

void CellGridLog::Finish() {
  writer_.Finish();
  run_.rows = writer_.rows();
  run_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  run_.real_time_factor = run_.wall_time_s > 0 ? simulated_s_ / run_.wall_time_s : 0.0;
  if (options_.progress && !run_.interrupted) options_.progress(1.0);
}

}  // namespace nanoteleop::runner
