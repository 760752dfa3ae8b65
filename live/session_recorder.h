#pragma once
/// The recording of a live session (docs/live.md "Recording", issue 15 item 5): every tick's sample goes from the
/// haptic loop into a preallocated ring (live/spsc_ring.h) and a writer thread drains it into the run directory in
/// the runner's format, so the loop never waits for the disk:
///   log.csv             the teleoperation kind's columns and the session's (runner/teleoperation.h,
///                       runner/session_loop.h SessionLogColumns), one row per tick, written through the runner's
///                       LogWriter in flushed blocks of `block_rows` complete lines (a killed session leaves a
///                       readable prefix);
///   operator_input.csv  the operator drive force of every tick (time_s = n·T, hand_force_{x,y,z}_N, 17 significant
///                       digits: docs/operator_input.md's hand-force file), which scenario.resolved.yaml names as
///                       operator.input, so `nanoteleop replay DIR` and `nanoteleop run DIR/scenario.resolved.yaml`
///                       drive the handle exactly as the live operator did.
/// A full ring drops the sample (counted: dropped(); the log then has a gap and replay says where) rather than
/// block the loop. `Push` is noexcept and allocates nothing; the writer allocates (amortised) as the RunLog does.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <thread>

#include "live/spsc_ring.h"
#include "runner/log_writer.h"
#include "runner/run_log.h"
#include "session/session_params.h"
#include "session/session_sample.h"

namespace nanoteleop::live {

class SessionRecorder {
 public:
  /// Opens DIR/log.csv and DIR/operator_input.csv (the directory must exist) and starts the writer thread.
  /// `capacity` samples of ring (> 0). Throws common::IoError.
  SessionRecorder(const session::SessionParams& params, const std::string& out_dir, std::size_t capacity,
                  long block_rows);
  /// Finishes (errors are dropped: call Finish to see them).
  ~SessionRecorder();
  SessionRecorder(const SessionRecorder&) = delete;
  SessionRecorder& operator=(const SessionRecorder&) = delete;

  /// Loop thread: queues the tick's sample; false when the ring is full (the sample is dropped).
  bool Push(const session::SessionSample& sample) noexcept { return ring_.Push(sample); }
  /// Drains what is queued, writes the last block and closes both files; idempotent. Throws common::IoError (also
  /// for a write error of the writer thread).
  void Finish();

  std::uint64_t dropped() const noexcept { return ring_.dropped(); }
  /// Rows written so far (the writer's count).
  std::uint64_t rows() const noexcept { return rows_.load(std::memory_order_relaxed); }

 private:
  void Drain();
  void WriterLoop() noexcept;

  const session::SessionParams& params_;
  const double period_s_;
  SpscRing<session::SessionSample> ring_;
  runner::RunLog log_;
  std::unique_ptr<runner::LogWriter> writer_;
  std::FILE* input_ = nullptr;
  std::string input_path_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> rows_{0};
  std::exception_ptr error_;
  std::thread thread_;
  bool finished_ = false;
};

}  // namespace nanoteleop::live
