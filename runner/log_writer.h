#pragma once
/// log.csv writer: rows are collected into blocks of complete lines and each block is written and flushed at
/// once, so a killed run leaves a file that ends with a complete line (the header is flushed at open).

#include <cstdio>
#include <string>
#include <string_view>

namespace nanoteleop::runner {

class LogWriter {
 public:
  /// Truncates `path` and writes `header` + "\n". Throws common::IoError.
  LogWriter(std::string path, std::string_view header, long block_rows);
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;
  ~LogWriter();

  /// `line` must end with '\n'.
  void Append(std::string_view line);
  /// Writes the last (partial) block and closes; idempotent. Throws common::IoError on a write error.
  void Finish();
  long rows() const { return rows_; }

 private:
  void FlushBlock();
  std::string path_;
  std::FILE* file_ = nullptr;
  std::string block_;
  long block_rows_;
  long rows_in_block_ = 0;
  long rows_ = 0;
};

}  // namespace nanoteleop::runner
