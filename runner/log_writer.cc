#include "runner/log_writer.h"

#include <filesystem>

#include "common/error.h"
#include "runner/runner.h"

namespace nanoteleop::runner {

LogWriter::LogWriter(RunLog& log, std::string path, long block_rows, bool keep_rows, std::size_t expected_rows)
    : log_(log), path_(std::move(path)), block_rows_(block_rows < 1 ? 1 : static_cast<std::size_t>(block_rows)),
      keep_rows_(keep_rows || path_.empty()) {
  log_.Reserve(keep_rows_ ? expected_rows : std::min(expected_rows, block_rows_));
  if (path_.empty()) return;
  file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) throw common::IoError(path_ + ": cannot open for writing");
  // Our own buffering decides when bytes reach the file: whole blocks only.
  std::setvbuf(file_, nullptr, _IONBF, 0);
  block_.reserve(block_rows_ * 128);
  block_ = log_.Header();
  block_.push_back('\n');
  if (std::fwrite(block_.data(), 1, block_.size(), file_) != block_.size()) {
    throw common::IoError(path_ + ": write failed");
  }
}

LogWriter::LogWriter(RunLog& log, const RunOptions& options, long block_rows, std::size_t expected_rows)
    : LogWriter(log,
                options.out_dir.empty() ? std::string()
                                        : (std::filesystem::path(options.out_dir) / "log.csv").string(),
                block_rows, options.keep_log_rows, expected_rows) {}

LogWriter::~LogWriter() {
  try {
    Finish();
  } catch (...) {  // a destructor must not throw; Finish() reports errors when called explicitly
  }
}

void LogWriter::WriteBlock() {
  block_.clear();
  for (std::size_t row = written_; row < log_.rows(); ++row) log_.AppendLine(block_, row);
  if (!block_.empty() && std::fwrite(block_.data(), 1, block_.size(), file_) != block_.size()) {
    throw common::IoError(path_ + ": write failed");
  }
  written_ = log_.rows();
  if (!keep_rows_) log_.DropStoredRows();
}

void LogWriter::Finish() {
  if (!file_) return;
  WriteBlock();
  const bool failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed) throw common::IoError(path_ + ": write failed");
}

}  // namespace nanoteleop::runner
