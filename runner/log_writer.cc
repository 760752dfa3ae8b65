#include "runner/log_writer.h"

#include "common/error.h"

namespace nanoteleop::runner {

LogWriter::LogWriter(std::string path, std::string_view header, long block_rows)
    : path_(std::move(path)), block_rows_(block_rows < 1 ? 1 : block_rows) {
  file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) throw common::IoError(path_ + ": cannot open for writing");
  // Our own buffering decides when bytes reach the file: whole blocks only.
  std::setvbuf(file_, nullptr, _IONBF, 0);
  block_.reserve(static_cast<std::size_t>(block_rows_) * 128);
  block_.append(header);
  block_.push_back('\n');
  FlushBlock();
}

LogWriter::~LogWriter() {
  try {
    Finish();
  } catch (...) {  // a destructor must not throw; Finish() reports errors when called explicitly
  }
}

void LogWriter::Append(std::string_view line) {
  block_.append(line);
  ++rows_;
  if (++rows_in_block_ >= block_rows_) FlushBlock();
}

void LogWriter::FlushBlock() {
  if (!block_.empty() && std::fwrite(block_.data(), 1, block_.size(), file_) != block_.size()) {
    throw common::IoError(path_ + ": write failed");
  }
  block_.clear();
  rows_in_block_ = 0;
}

void LogWriter::Finish() {
  if (!file_) return;
  FlushBlock();
  const bool failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed) throw common::IoError(path_ + ": write failed");
}

}  // namespace nanoteleop::runner
