#include "live/session_recorder.h"

#include <chrono>
#include <filesystem>

#include "common/error.h"
#include "runner/session_loop.h"
#include "runner/teleoperation.h"

namespace nanoteleop::live {

namespace {

constexpr auto kIdle = std::chrono::milliseconds(5);  // the writer's nap when the ring is empty

}  // namespace

SessionRecorder::SessionRecorder(const session::SessionParams& params, const std::string& out_dir,
                                 std::size_t capacity, long block_rows)
    : params_(params),
      period_s_(1.0 / params.loop_rate_hz),
      ring_(capacity),
      log_(runner::SessionLogColumns(params, runner::TeleoperationLogColumns())) {
  const std::filesystem::path dir(out_dir);
  writer_ = std::make_unique<runner::LogWriter>(log_, (dir / "log.csv").string(), block_rows, false,
                                                static_cast<std::size_t>(block_rows));
  input_path_ = (dir / "operator_input.csv").string();
  input_ = std::fopen(input_path_.c_str(), "wb");
  if (input_ == nullptr) throw common::IoError(input_path_ + ": cannot open for writing");
  std::fputs("# The operator drive force of a live session, one row per tick (docs/live.md, docs/operator_input.md)\n"
             "time_s,hand_force_x_N,hand_force_y_N,hand_force_z_N\n",
             input_);
  std::fflush(input_);
  thread_ = std::thread([this] { WriterLoop(); });
}

SessionRecorder::~SessionRecorder() {
  try {
    Finish();
  } catch (const common::Error&) {
    // Reported by Finish to a caller that asks.
  }
}

void SessionRecorder::Drain() {
  session::SessionSample sample;
  bool any = false;
  while (ring_.Pop(&sample)) {
    runner::RunLog::RowAppender row = log_.AppendRow();
    runner::AppendTeleoperationFields(sample, row);
    runner::AppendSessionLogFields(params_, sample, row);
    writer_->RowAppended();
    std::fprintf(input_, "%.17g,%.17g,%.17g,%.17g\n", static_cast<double>(sample.sequence) * period_s_,
                 sample.f_operator_drive[0], sample.f_operator_drive[1], sample.f_operator_drive[2]);
    rows_.fetch_add(1, std::memory_order_relaxed);
    any = true;
  }
  if (any && std::fflush(input_) != 0) throw common::IoError(input_path_ + ": write failed");
}

void SessionRecorder::WriterLoop() noexcept {
  try {
    while (!stop_.load(std::memory_order_acquire)) {
      Drain();
      std::this_thread::sleep_for(kIdle);
    }
    Drain();
  } catch (...) {
    error_ = std::current_exception();
  }
}

void SessionRecorder::Finish() {
  if (finished_) return;
  finished_ = true;
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  const bool closed = std::fclose(input_) == 0;
  input_ = nullptr;
  if (error_) std::rethrow_exception(error_);
  writer_->Finish();
  if (!closed) throw common::IoError(input_path_ + ": write failed");
}

}  // namespace nanoteleop::live
