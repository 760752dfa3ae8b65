#pragma once
/// log.csv writer: serialises a RunLog (runner/run_log.h) as the experiment appends its rows. The header is
/// written and flushed at open; then, whenever `block_rows` rows are pending, they are formatted by the RunLog into
/// one block of complete lines that is written and flushed at once, so a killed run leaves a file that ends with a
/// complete line.
///
/// Without a path (an in-memory run, RunExperimentInMemory) nothing is opened or formatted: the rows only stay in
/// the RunLog. With `keep_rows` false the RunLog forgets the rows of each written block (RunLog::DropStoredRows),
/// so a long run holds at most one block in memory.

#include <cstddef>
#include <cstdio>
#include <string>

#include "runner/run_log.h"

namespace nanoteleop::runner {

struct RunOptions;

class LogWriter {
 public:
  /// Serialises `log` (its columns set, no rows yet) into `path` ("" = no file). Reserves the RunLog for
  /// `expected_rows` rows (one block when it keeps none). Truncates `path` and writes the header; throws
  /// common::IoError.
  LogWriter(RunLog& log, std::string path, long block_rows, bool keep_rows, std::size_t expected_rows);
  /// The same for an experiment run with `options`: OUT/log.csv of options.out_dir ("" = no file), rows kept as
  /// options.keep_log_rows says.
  LogWriter(RunLog& log, const RunOptions& options, long block_rows, std::size_t expected_rows);
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;
  ~LogWriter();

  /// Call after each appended row: writes a block when `block_rows` rows are pending. Throws common::IoError.
  void RowAppended() {
    if (file_ && log_.rows() - written_ >= block_rows_) WriteBlock();
  }
  /// Writes the last (partial) block and closes; idempotent. Throws common::IoError on a write error.
  void Finish();
  long rows() const { return static_cast<long>(log_.rows()); }

 private:
  void WriteBlock();
  RunLog& log_;
  std::string path_;
  std::FILE* file_ = nullptr;
  std::string block_;
  std::size_t block_rows_;
  bool keep_rows_;
  std::size_t written_ = 0;  // rows of the log already in the file
};

}  // namespace nanoteleop::runner
