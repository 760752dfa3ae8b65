#pragma once
/// The live session (docs/live.md, issue 15): a person at a device — the `sim` device steered from the keyboard, or
/// a physical one behind teleop::HapticDriver — runs the teleoperation kind's session on the wall clock.
///
/// Construction builds the session exactly as `run` does for experiment.kind = teleoperation
/// (assembly::BuildTeleoperationSetup; the touch script gives the start only), with three live changes: the safety
/// logic is on (safety.enabled = true, said once in notes()), the script's clutch schedule is dropped (the clutch
/// is the operator's key, engaged until pressed) and the session runs until stopped (or options.duration_s). The
/// master device is the scenario's simulated one, steered by a teleop::LiveIntention the keys move (`sim`), or a
/// DriverMasterDevice around the driver (live/driver_master_device.h; refused at load by CheckDriverCanRender when
/// the device cannot render the session stably). The slave is in process, or the one options.slave_peer_factory
/// builds (distributed/: `--slave dds`, the sim device only).
///
/// The loop thread (Start) runs tick n at the absolute time t_0 + n·T of CLOCK_MONOTONIC (clock_nanosleep
/// TIMER_ABSTIME), T = 1/loop.rate, under SCHED_FIFO when the system permits (else at normal priority, said once in
/// notes()). Tick n:
///   1. lateness = wake − (t_0 + n·T); > T counts a deadline miss, the worst is kept (LiveLoopTiming);
///   2. up to kMaxCommandsPerTick commands from commands() (live/live_input.h): hand moves to the intention, the
///      E-stop, clear and dead-man keys to the safety controls (live/live_safety.h), the clutch key to the master
///      (MasterSide::SetClutchOpen: open, the hand moves without the tip; closed, the map re-anchors), quit ends the
///      loop;
///   3. the safety controls' request (a stop, or a re-enable) to the master's gate, its time n·T recorded;
///   4. sim: the intention steps (with the felt force of the last tick) and steers the operator model;
///   5. session.Step(); the sample to the recorder's ring (live/session_recorder.h), a LiveFrame to frames();
///   6. the tick's work ends after t_0 + (n+1)·T: an overrun.
/// Per tick nothing allocates, throws, locks or touches the disk. A slave failure ends the loop with its message.
///
/// Wait() joins, then completes the run directory (options.out_dir; nothing without one): log.csv and
/// operator_input.csv from the recorder, events.csv (every command and gate request: time_s, tick, event, dx_m, dy_m,
/// dz_m), scenario.resolved.yaml — the scenario with operator.input = DIR/operator_input.csv (absolute), run.duration
/// = auto, logging.every = 1, safety.enabled = true, the gate requests as safety.emergency_stop_at and
/// safety.re_enable_at and the clutch key's toggles as scaling.clutch_toggle_at —, so `nanoteleop replay DIR`
/// re-simulates the session from the logged drive force and the same presses and matches log.csv field for field
/// (a sim session; a driver's handle is not re-simulated), and summary.json (the teleoperation kind's values, "live": the loop timing and the safety counters, the run's
/// metadata).

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "config/scenario.h"
#include "live/driver_master_device.h"
#include "live/latest_value.h"
#include "live/live_frame.h"
#include "live/live_input.h"
#include "live/live_safety.h"
#include "live/session_recorder.h"
#include "session/session.h"
#include "session/slave_peer.h"
#include "teleop/haptic_driver.h"
#include "teleop/live_intention.h"

namespace nanoteleop::live {

struct LiveSessionOptions {
  std::string out_dir;              ///< the run directory; "" = nothing recorded
  bool force = false;               ///< replace our files in a non-empty out_dir
  double duration_s = 0.0;          ///< s, >= 0; 0 = until quit or RequestStop
  bool realtime_priority = true;    ///< try SCHED_FIFO for the loop thread
  std::string scenario_file;        ///< recorded in summary.json ("" = the embedded default)
  teleop::HapticDriver* driver = nullptr;  ///< not owned, outlives the session; null = the `sim` device
  teleop::LiveIntentionParams intention{};  ///< sim; its workspace is replaced by the scaling's master workspace
  std::size_t ring_capacity = 16384;  ///< samples the recorder's ring holds (16 s at 1 kHz)
  std::size_t max_events = 65536;     ///< events (commands, gate requests) recorded; more are counted, not kept
  session::SlavePeerFactory slave_peer_factory;  ///< empty = the slave in process
};

/// What a finished session reports.
struct LiveSessionResult {
  bool ok = true;                 ///< false: the slave failed (message)
  std::string message;
  LiveLoopTiming timing{};
  std::uint64_t dropped_samples = 0;
  std::uint64_t dropped_commands = 0;
  std::uint64_t dropped_events = 0;
  std::string summary_json;       ///< as written to summary.json (also without out_dir)
};

class LiveSession {
 public:
  /// Builds everything (see the file comment). Throws config::ScenarioError (a scenario that is not a
  /// teleoperation with operator.input = model, a bad key), common::ValidationError (a device that cannot render
  /// the session), common::IoError (out_dir).
  LiveSession(const config::Scenario& scenario, LiveSessionOptions options);
  /// Stops and joins the loop (without completing the run directory unless Wait was called).
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  /// Starts the loop thread (once).
  void Start();
  /// Asks the loop to end after its current tick (any thread; async-signal-safe). noexcept.
  void RequestStop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  /// The loop has ended (quit, duration, stop or a slave failure).
  bool finished() const noexcept { return finished_.load(std::memory_order_acquire); }
  /// Joins the loop and completes the run directory (see the file comment). Throws common::IoError.
  LiveSessionResult Wait();

  /// The UI's end of the command queue (one producer thread).
  LiveCommandQueue& commands() noexcept { return commands_; }
  /// The newest frame (written every tick by the loop, read by any thread).
  const LatestValue<LiveFrame>& frames() const noexcept { return frames_; }
  /// Load-time and start-up notes for the operator (safety switched on, SCHED_FIFO refused, …), one line each.
  std::vector<std::string> notes() const;
  const session::SessionParams& params() const noexcept { return session_->params(); }
  const config::Scenario& scenario() const noexcept { return scenario_; }

 private:
  struct Event {
    std::uint64_t tick;
    std::int32_t kind;  // LiveCommandKind, or kGateStop / kGateReEnable below
    std::array<double, 3> delta;
  };
  static constexpr std::int32_t kGateStop = 100;
  static constexpr std::int32_t kGateReEnable = 101;

  void Loop() noexcept;
  void TickInputs(std::uint64_t tick, LiveSafetyInput* safety_input, bool* quit) noexcept;
  void RecordClutchToggle(double t) noexcept;
  void Record(std::uint64_t tick, std::int32_t kind, const std::array<double, 3>& delta) noexcept;
  void PublishFrame(const session::SessionSample& sample, bool finished) noexcept;
  void WriteRunDirectory(LiveSessionResult* result);

  std::vector<std::string> load_notes_;  // before scenario_: LiveScenario writes them
  config::Scenario scenario_;  // as run: safety on, logging every tick
  LiveSessionOptions options_;
  std::unique_ptr<session::Session> session_;
  const DriverMasterDevice* driver_device_ = nullptr;  // owned by the session; null for sim
  std::optional<teleop::LiveIntention> intention_;           // sim only
  std::unique_ptr<SessionRecorder> recorder_;
  LiveCommandQueue commands_{kCommandQueueCapacity};
  LatestValue<LiveFrame> frames_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::atomic<bool> realtime_priority_{false};
  std::atomic<int> priority_error_{0};
  std::thread thread_;
  bool started_ = false;
  bool waited_ = false;

  // Loop state (the loop thread's only, read after the join).
  LiveSafetyState safety_{};
  bool sim_dead_man_held_ = true;
  LiveLoopTiming timing_{};
  double wall_time_s_ = 0.0;
  std::vector<Event> events_;
  std::vector<double> stop_times_s_;
  std::vector<double> re_enable_times_s_;
  std::vector<double> clutch_toggle_times_s_;  // the clutch key's ticks n·T, as scaling.clutch_toggle_at
  bool clutch_open_ = false;
  std::uint64_t dropped_events_ = 0;
  double contact_since_s_ = -1.0;  // time the current contact began, < 0 out of contact
  bool slave_failed_ = false;
};

}  // namespace nanoteleop::live
