#include "live/live_session.h"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>

#include "assembly/scenario_errors.h"
#include "assembly/teleoperation_setup.h"
#include "common/error.h"
#include "runner/derived_values.h"
#include "runner/runner.h"
#include "runner/teleoperation.h"

namespace nanoteleop::live {

namespace {

constexpr int kLoopPriority = 80;          // SCHED_FIFO priority of the loop thread (1–99)
constexpr double kUntilStopped_s = 1e7;    // the session's configured duration when it runs until stopped
constexpr long kBlockRows = 1000;          // log.csv block: one flush a second at 1 kHz

std::int64_t NowNs() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
}

void SleepUntilNs(std::int64_t deadline_ns) noexcept {
  timespec until{};
  until.tv_sec = static_cast<time_t>(deadline_ns / 1000000000);
  until.tv_nsec = static_cast<long>(deadline_ns % 1000000000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr) == EINTR) {
  }
}

// The scenario as the live session runs it, with its notes.
config::Scenario LiveScenario(const config::Scenario& given, std::vector<std::string>* notes) {
  config::Scenario scenario = given;
  if (scenario.GetChoice("experiment.kind") != "teleoperation") {
    scenario.Fail("experiment.kind", "must be teleoperation for a live session (its session is the touch's; "
                                     "docs/live.md)");
  }
  if (scenario.GetText("operator.input") != "model") {
    scenario.Fail("operator.input", "must be model for a live session: the person at the device is the operator");
  }
  if (!scenario.GetBoolean("safety.enabled")) {
    scenario.ApplySet("safety.enabled=true");
    notes->push_back("a live session runs with safety.enabled = true (docs/safety.md)");
  }
  if (scenario.GetInteger("logging.every") != 1) {
    scenario.ApplySet("logging.every=1");
    notes->push_back("a live session logs every tick (logging.every = 1): replay needs every tick's input");
  }
  for (const char* key : {"safety.emergency_stop_at", "safety.re_enable_at", "scaling.clutch_toggle_at"}) {
    if (scenario.GetText(key) != "none") {
      scenario.Fail(key, "must be none for a live session: the operator presses the keys");
    }
  }
  return scenario;
}

std::string TimeList(const std::vector<double>& times) {
  if (times.empty()) return "none";
  std::string list;
  char text[40];
  for (const double t : times) {
    std::snprintf(text, sizeof text, "%.17g s", t);
    list += (list.empty() ? "" : ", ") + std::string(text);
  }
  return list;
}

}  // namespace

LiveSession::LiveSession(const config::Scenario& scenario, LiveSessionOptions options)
    : scenario_(LiveScenario(scenario, &load_notes_)), options_(std::move(options)) {
  if (!(options_.duration_s >= 0.0) || !std::isfinite(options_.duration_s)) {
    throw common::ValidationError("live_session.duration_s (" + std::to_string(options_.duration_s) +
                                  " s) must be >= 0 and finite");
  }
  session::SessionParams params = assembly::BuildTeleoperationSetup(scenario_).params;
  params.master.clutch.clear();
  params.duration_s = kUntilStopped_s;
  const double dt = 1.0 / params.loop_rate_hz;
  if (options_.driver != nullptr) {
    if (options_.slave_peer_factory) {
      throw common::ValidationError("a device other than sim runs with the slave in process only (docs/live.md)");
    }
    CheckDriverCanRender(params, options_.driver->limits());
    auto device = std::make_unique<DriverMasterDevice>(*options_.driver, dt);
    driver_device_ = device.get();
    session_ = assembly::AsScenarioError(scenario_, [&] {
      return std::make_unique<session::Session>(params, std::move(device));
    });
  } else {
    session_ = assembly::AsScenarioError(scenario_, [&] {
      return options_.slave_peer_factory ? std::make_unique<session::Session>(params, options_.slave_peer_factory)
                                         : std::make_unique<session::Session>(params);
    });
    teleop::LiveIntentionParams intention = options_.intention;
    intention.workspace = params.scaling.master_workspace;
    intention_.emplace(intention, params.intention.Sample(0.0).position, dt);
  }
  events_.reserve(options_.max_events);
  stop_times_s_.reserve(options_.max_events);
  re_enable_times_s_.reserve(options_.max_events);
  clutch_toggle_times_s_.reserve(options_.max_events);
  timing_.period_s = dt;
  if (!options_.out_dir.empty()) {
    runner::PrepareOutDir(options_.out_dir, options_.force);
    recorder_ = std::make_unique<SessionRecorder>(session_->params(), options_.out_dir, options_.ring_capacity,
                                                  kBlockRows);
  }
  PublishFrame(session_->last_sample(), false);
}

LiveSession::~LiveSession() {
  RequestStop();
  if (thread_.joinable()) thread_.join();
}

void LiveSession::Start() {
  if (started_) return;
  started_ = true;
  thread_ = std::thread([this] { Loop(); });
}

std::vector<std::string> LiveSession::notes() const {
  std::vector<std::string> notes = load_notes_;
  if (started_ && options_.realtime_priority && !realtime_priority_.load(std::memory_order_acquire)) {
    const int error = priority_error_.load(std::memory_order_acquire);
    if (error != 0) {
      notes.push_back("the haptic loop runs at normal priority: SCHED_FIFO was refused (" +
                      std::string(std::strerror(error)) + ")");
    }
  }
  return notes;
}

void LiveSession::Record(std::uint64_t tick, std::int32_t kind, const std::array<double, 3>& delta) noexcept {
  if (events_.size() < events_.capacity()) {
    events_.push_back(Event{tick, kind, delta});
  } else {
    ++dropped_events_;
  }
}

// Two toggles in one tick cancel (the tick sees neither), so the list stays strictly ascending for the replay.
void LiveSession::RecordClutchToggle(double t) noexcept {
  if (!clutch_toggle_times_s_.empty() && clutch_toggle_times_s_.back() == t) {
    clutch_toggle_times_s_.pop_back();
  } else if (clutch_toggle_times_s_.size() < clutch_toggle_times_s_.capacity()) {
    clutch_toggle_times_s_.push_back(t);
  }
}

void LiveSession::TickInputs(std::uint64_t tick, LiveSafetyInput* safety_input, bool* quit) noexcept {
  LiveCommand command;
  for (std::size_t i = 0; i < kMaxCommandsPerTick && commands_.Pop(&command); ++i) {
    Record(tick, static_cast<std::int32_t>(command.kind), command.delta);
    const Eigen::Vector3d delta(command.delta[0], command.delta[1], command.delta[2]);
    switch (command.kind) {
      case LiveCommandKind::kMove:
        if (intention_) intention_->Move(delta);
        break;
      case LiveCommandKind::kPush:
        if (intention_) intention_->Push(delta);
        break;
      case LiveCommandKind::kPress:
        if (intention_) intention_->Press();
        break;
      case LiveCommandKind::kRelease:
        if (intention_) intention_->Release();
        break;
      case LiveCommandKind::kHold:
        if (intention_) intention_->Hold();
        break;
      case LiveCommandKind::kRecentre:
        if (intention_) intention_->Recentre();
        break;
      case LiveCommandKind::kEmergencyStop:
        safety_input->emergency_stop_pressed = true;
        break;
      case LiveCommandKind::kClearEmergencyStop:
        safety_input->clear_pressed = true;
        break;
      case LiveCommandKind::kDeadManToggle:
        sim_dead_man_held_ = !sim_dead_man_held_;
        break;
      case LiveCommandKind::kQuit:
        *quit = true;
        break;
      case LiveCommandKind::kClutchToggle:
        clutch_open_ = !clutch_open_;
        session_->mutable_master().SetClutchOpen(clutch_open_);
        RecordClutchToggle(static_cast<double>(tick) * session_->master().time_step());
        break;
    }
  }
}

void LiveSession::PublishFrame(const session::SessionSample& sample, bool finished) noexcept {
  LiveFrame frame;
  frame.sample = sample;
  frame.timing = timing_;
  if (sample.in_contact || sample.neck_formed) {
    if (contact_since_s_ < 0.0) contact_since_s_ = sample.time_s;
  } else {
    contact_since_s_ = -1.0;
  }
  frame.contact = ClassifyContact(sample, contact_since_s_ < 0.0 ? 0.0 : sample.time_s - contact_since_s_);
  const session::MasterSide& master = session_->master();
  if (intention_) {
    const Eigen::Vector3d& p = intention_->sample().position;
    frame.p_intent_M = {p.x(), p.y(), p.z()};
    frame.pressing = intention_->mode() == teleop::LiveIntentionMode::kPress;
  } else {
    frame.p_intent_M = sample.p_MH;
  }
  const scaling::ScaleFactors& scales = session_->params().scaling.scale_factors;
  frame.force_scale = scales.master_newtons_per_tip_newton.z();
  frame.position_scale = scales.slave_meters_per_master_meter.z();
  frame.emergency_stop = safety_.latched;
  frame.dead_man_released = driver_device_ != nullptr ? !driver_device_->dead_man_held() : !sim_dead_man_held_;
  frame.clutch_open = clutch_open_;
  frame.link_up = master.watchdog_state().state == teleop::LinkState::kLinked ||
                  (master.watchdog_state().state == teleop::LinkState::kWaitingForPeer && sample.sequence == 0);
  frame.finished = finished;
  frame.simulated_device = driver_device_ == nullptr;
  frame.renders_force = driver_device_ == nullptr || driver_device_->driver().renders_force();
  frame.realtime_priority = realtime_priority_.load(std::memory_order_relaxed);
  frame.dropped_samples = recorder_ ? recorder_->dropped() : 0;
  frame.dropped_commands = commands_.dropped();
  frames_.Store(frame);
}

void LiveSession::Loop() noexcept {
  if (options_.realtime_priority) {
    sched_param param{};
    param.sched_priority = kLoopPriority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    realtime_priority_.store(error == 0, std::memory_order_release);
    priority_error_.store(error, std::memory_order_release);
  }
  session::MasterSide& master = session_->mutable_master();
  const double dt = timing_.period_s;
  const auto period_ns = static_cast<std::int64_t>(std::llround(dt * 1e9));
  const std::uint64_t max_ticks =
      options_.duration_s > 0.0 ? static_cast<std::uint64_t>(std::ceil(options_.duration_s / dt - 1e-6)) : 0;
  const std::int64_t start_ns = NowNs();
  double felt_z = 0.0;
  for (std::uint64_t n = 0;; ++n) {
    if (stop_.load(std::memory_order_relaxed) || (max_ticks > 0 && n >= max_ticks)) break;
    const std::int64_t deadline_ns = start_ns + static_cast<std::int64_t>(n) * period_ns;
    const std::int64_t wake_ns = NowNs();
    const double lateness_s = 1e-9 * static_cast<double>(wake_ns - deadline_ns);
    if (lateness_s > dt) ++timing_.deadline_misses;
    if (lateness_s > timing_.max_lateness_s) timing_.max_lateness_s = lateness_s;

    LiveSafetyInput safety_input;
    bool quit = false;
    TickInputs(n, &safety_input, &quit);
    if (quit) break;
    safety_input.dead_man_held = driver_device_ != nullptr ? driver_device_->dead_man_held() : sim_dead_man_held_;
    safety_input.device_ok = driver_device_ == nullptr || driver_device_->device_ok();
    safety_input.gate_mode = master.safety_state().mode;
    safety_input.link = master.watchdog_state().state;
    const LiveSafetyAction action = UpdateLiveSafety(safety_input, &safety_);
    const double t = static_cast<double>(n) * master.time_step();  // the tick time the gate sees, n·T
    if (action.emergency_stop) {
      master.EmergencyStop();
      if (stop_times_s_.size() < stop_times_s_.capacity()) stop_times_s_.push_back(t);
      Record(n, kGateStop, {});
    }
    if (action.re_enable) {
      master.RequestReEnable();
      if (re_enable_times_s_.size() < re_enable_times_s_.capacity()) re_enable_times_s_.push_back(t);
      Record(n, kGateReEnable, {});
    }
    if (intention_) master.SteerIntention(intention_->Step(felt_z));

    const session::SessionSample& sample = session_->Step();
    felt_z = sample.f_H_M[2];
    if (recorder_) recorder_->Push(sample);
    const std::int64_t end_ns = NowNs();
    timing_.ticks = n + 1;
    timing_.last_tick_work_s = 1e-9 * static_cast<double>(end_ns - wake_ns);
    if (end_ns > deadline_ns + period_ns) ++timing_.overruns;
    PublishFrame(sample, false);
    if (sample.slave_status != 0) {
      slave_failed_ = true;
      break;
    }
    SleepUntilNs(deadline_ns + period_ns);
  }
  wall_time_s_ = 1e-9 * static_cast<double>(NowNs() - start_ns);
  PublishFrame(session_->last_sample(), true);
  finished_.store(true, std::memory_order_release);
}

LiveSessionResult LiveSession::Wait() {
  if (thread_.joinable()) thread_.join();
  LiveSessionResult result;
  if (waited_) return result;
  waited_ = true;
  result.timing = timing_;
  result.dropped_commands = commands_.dropped();
  result.dropped_events = dropped_events_;
  if (slave_failed_) {
    result.ok = false;
    result.message = "slave model failed: " + std::string(session::FailureMessage(session_->slave_record()));
  }
  if (recorder_) {
    recorder_->Finish();
    result.dropped_samples = recorder_->dropped();
  }
  WriteRunDirectory(&result);
  return result;
}

void LiveSession::WriteRunDirectory(LiveSessionResult* result) {
  namespace fs = std::filesystem;
  runner::RunResult run;
  run.ok = result->ok;
  run.message = result->message;
  run.rows = static_cast<long>(recorder_ ? recorder_->rows() : timing_.ticks);
  const session::SessionSummary summary = session_->summary();
  run.wall_time_s = wall_time_s_;
  run.real_time_factor = run.wall_time_s > 0.0 ? summary.simulated_time_s / run.wall_time_s : 0.0;
  if (result->dropped_samples > 0) {
    run.warnings.push_back(std::to_string(result->dropped_samples) +
                           " samples did not fit the recorder's ring: log.csv has gaps and does not replay");
  }
  if (result->dropped_events > 0) {
    run.warnings.push_back(std::to_string(result->dropped_events) + " events were not recorded (events.csv)");
  }
  runner::RunOptions run_options;
  run_options.scenario_file = options_.scenario_file;
  const auto count = [](std::uint64_t n) { return std::optional<double>(static_cast<double>(n)); };
  const std::vector<runner::SummaryValue> live_values = {
      {"loop_rate_Hz", 1.0 / timing_.period_s},
      {"ticks", count(timing_.ticks)},
      {"overruns", count(timing_.overruns)},
      {"deadline_misses", count(timing_.deadline_misses)},
      {"max_lateness_s", timing_.max_lateness_s},
      {"realtime_priority", realtime_priority_.load() ? 1.0 : 0.0},
      {"emergency_stops", count(safety_.emergency_stops)},
      {"emergency_stop_clears", count(safety_.clears)},
      {"dead_man_releases", count(safety_.dead_man_releases)},
      {"gate_stop_requests", count(safety_.stop_requests)},
      {"gate_re_enable_requests", count(safety_.re_enable_requests)},
      {"clutch_toggles", count(clutch_toggle_times_s_.size())},
      {"dropped_samples", count(result->dropped_samples)},
      {"dropped_commands", count(result->dropped_commands)},
      {"dropped_events", count(result->dropped_events)},
  };
  result->summary_json =
      runner::TeleoperationSummaryJson(scenario_, *session_, run, run_options, "live", live_values);
  if (options_.out_dir.empty()) return;

  const fs::path dir(options_.out_dir);
  std::string events = "time_s,tick,event,dx_m,dy_m,dz_m\n";
  char line[200];
  for (const Event& e : events_) {
    const std::string_view name = e.kind == kGateStop       ? std::string_view("gate_stop")
                                  : e.kind == kGateReEnable ? std::string_view("gate_re_enable")
                                                            : LiveCommandName(static_cast<LiveCommandKind>(e.kind));
    std::snprintf(line, sizeof line, "%.17g,%llu,%.*s,%.17g,%.17g,%.17g\n",
                  static_cast<double>(e.tick) * timing_.period_s, static_cast<unsigned long long>(e.tick),
                  static_cast<int>(name.size()), name.data(), e.delta[0], e.delta[1], e.delta[2]);
    events += line;
  }
  runner::WriteFileAtomically((dir / "events.csv").string(), events);

  config::Scenario resolved = scenario_;
  resolved.ApplySet("operator.input=" + fs::absolute(dir / "operator_input.csv").lexically_normal().string());
  resolved.ApplySet("run.duration=auto");
  resolved.ApplySet("safety.emergency_stop_at=" + TimeList(stop_times_s_));
  resolved.ApplySet("safety.re_enable_at=" + TimeList(re_enable_times_s_));
  resolved.ApplySet("scaling.clutch_toggle_at=" + TimeList(clutch_toggle_times_s_));
  if (run.rows >= 2) {
    runner::WriteFileAtomically((dir / "scenario.resolved.yaml").string(),
                                resolved.ToYaml(runner::DescribeDerivedValues(resolved)));
  } else {
    runner::WriteFileAtomically((dir / "scenario.resolved.yaml").string(), resolved.ToYaml());
  }
  runner::WriteFileAtomically((dir / "summary.json").string(), result->summary_json);
}

}  // namespace nanoteleop::live
