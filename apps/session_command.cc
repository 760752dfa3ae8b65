// `nanoteleop session [SCENARIO] --device sim`: a live session (docs/live.md) — the haptic loop on the wall clock,
// the terminal dashboard (or a line log when stdout is not a terminal) and the keys, the run directory at the end.
#include <signal.h>
#include <sys/select.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "apps/commands.h"
#include "apps/session_devices.h"
#include "liveview/browser_driver.h"
#include "liveview/run_frames.h"
#include "liveview/view_server.h"
#include "common/error.h"
#include "common/text.h"
#include "config/scenario_schema.h"
#include "distributed/master_connection.h"
#include "live/dashboard.h"
#include "live/live_session.h"

namespace nanoteleop::apps {

namespace {

constexpr double kKeyStep_m = 0.5e-3;  // a key's hand step: 0.5 nm at the tip with α_p = 1e-6
constexpr auto kRefresh = std::chrono::milliseconds(100);  // the dashboard at 10 Hz
constexpr auto kLogEvery = std::chrono::milliseconds(500);

// The terminal state to restore, and the stop flag, for the signal handler.
termios g_saved_terminal{};
std::atomic<bool> g_terminal_raw{false};
std::atomic<bool> g_stop{false};

void RestoreTerminal() noexcept {
  if (g_terminal_raw.exchange(false)) {
    ::tcsetattr(STDIN_FILENO, TCSANOW, &g_saved_terminal);
    static constexpr char kShowCursor[] = "\x1b[?25h\n";
    [[maybe_unused]] const ssize_t written = ::write(STDOUT_FILENO, kShowCursor, sizeof kShowCursor - 1);
  }
}

void OnStopSignal(int) {
  RestoreTerminal();  // tcsetattr and write are async-signal-safe
  g_stop.store(true);
}

// Raw keys (no echo, no line buffering; Ctrl-C still signals) for its lifetime, on every exit path.
class RawTerminal {
 public:
  RawTerminal() {
    if (::tcgetattr(STDIN_FILENO, &g_saved_terminal) != 0) return;
    termios raw = g_saved_terminal;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    if (::tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0) g_terminal_raw.store(true);
    std::fputs("\x1b[?25l\x1b[2J", stdout);  // hide the cursor, clear
    std::fflush(stdout);
  }
  ~RawTerminal() { RestoreTerminal(); }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;
};

void InstallStopSignals() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
  ::sigaction(SIGHUP, &action, nullptr);
}

live::LiveCommand Command(live::LiveCommandKind kind, double dx = 0.0, double dy = 0.0, double dz = 0.0) {
  live::LiveCommand command;
  command.kind = kind;
  command.delta = {dx, dy, dz};
  return command;
}

// The command of one key (docs/live.md "Keys"); nullopt for a key without one.
std::optional<live::LiveCommand> KeyCommand(char key) {
  using K = live::LiveCommandKind;
  const double d = kKeyStep_m;
  switch (key) {
    case 'w': return Command(K::kMove, 0.0, d);
    case 's': return Command(K::kMove, 0.0, -d);
    case 'a': return Command(K::kMove, -d);
    case 'd': return Command(K::kMove, d);
    case 'r': return Command(K::kMove, 0.0, 0.0, d);
    case 'f': return Command(K::kMove, 0.0, 0.0, -d);
    case 'W': return Command(K::kPush, 0.0, d);
    case 'S': return Command(K::kPush, 0.0, -d);
    case 'A': return Command(K::kPush, -d);
    case 'D': return Command(K::kPush, d);
    case 'p': return Command(K::kPress);
    case 'u': return Command(K::kRelease);
    case 'h': return Command(K::kHold);
    case 'c': return Command(K::kRecentre);
    case 'e':
    case '!': return Command(K::kEmergencyStop);
    case 'x': return Command(K::kClearEmergencyStop);
    case 'm': return Command(K::kDeadManToggle);
    case 'i': return Command(K::kClutchToggle);
    case 'q': return Command(K::kQuit);
    default: return std::nullopt;
  }
}

// Keys as the terminal sends them: plain characters, and the escape sequences of the arrows and PgUp/PgDn.
void PushKeys(std::string_view bytes, live::LiveCommandQueue& queue) {
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    char key = bytes[i];
    if (key == '\x1b' && i + 2 < bytes.size() && bytes[i + 1] == '[') {
      const char code = bytes[i + 2];
      i += 2;
      if (code == 'A') key = 'w';
      if (code == 'B') key = 's';
      if (code == 'C') key = 'd';
      if (code == 'D') key = 'a';
      if ((code == '5' || code == '6') && i + 1 < bytes.size() && bytes[i + 1] == '~') {
        key = code == '5' ? 'r' : 'f';
        ++i;
      }
    }
    if (const std::optional<live::LiveCommand> command = KeyCommand(key)) queue.Push(*command);
  }
}

// A line of stdin (not a terminal): a command by name (live/live_input.h), move and push with dx dy dz in m, or a
// string of keys.
void PushLine(const std::string& line, live::LiveCommandQueue& queue) {
  std::istringstream words(line);
  std::string name;
  words >> name;
  if (name.empty()) return;
  if (const std::optional<live::LiveCommandKind> kind = live::TryParseLiveCommand(name)) {
    std::array<double, 3> delta{};
    for (double& value : delta) {
      std::string word;
      if (words >> word) value = common::ParseDouble(word).value_or(0.0);
    }
    queue.Push(Command(*kind, delta[0], delta[1], delta[2]));
    return;
  }
  PushKeys(line, queue);
}

std::string DefaultOutDir() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char name[64];
  std::strftime(name, sizeof name, "runs/session-%Y%m%d-%H%M%S", &utc);
  return name;
}

// Up to `timeout` for stdin to be readable; the bytes read ("" on timeout, nullopt at the end of the input).
std::optional<std::string> ReadStdin(std::chrono::milliseconds timeout) {
  fd_set readable;
  FD_ZERO(&readable);
  FD_SET(STDIN_FILENO, &readable);
  timeval wait{};
  wait.tv_usec = static_cast<suseconds_t>(std::chrono::microseconds(timeout).count());
  if (::select(STDIN_FILENO + 1, &readable, nullptr, nullptr, &wait) <= 0) return std::string();
  char buffer[256];
  const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
  if (n == 0) return std::nullopt;
  return n < 0 ? std::string() : std::string(buffer, static_cast<std::size_t>(n));
}

void DrawDashboard(const live::LiveFrame& frame, live::DashboardHistory& history) {
  history.Add(frame);
  std::string screen = "\x1b[H";
  for (const std::string& line : live::RenderDashboard(frame, history)) screen += line + "\x1b[K\r\n";
  std::fwrite(screen.data(), 1, screen.size() - 2, stdout);  // no newline after the last row: it would scroll
  std::fflush(stdout);
}

// The UI until the session ends: the dashboard and raw keys on a terminal, else a line log and stdin lines.
void RunInterface(live::LiveSession& session) {
  const bool dashboard = ::isatty(STDOUT_FILENO) != 0;
  const bool keys = ::isatty(STDIN_FILENO) != 0;
  std::optional<RawTerminal> raw;
  if (dashboard && keys) raw.emplace();
  live::DashboardHistory history;
  bool input_open = true;
  std::string pending;
  auto next_draw = std::chrono::steady_clock::now();
  while (!session.finished()) {
    if (g_stop.load()) session.RequestStop();
    if (input_open) {
      const std::optional<std::string> bytes = ReadStdin(std::chrono::milliseconds(20));
      if (!bytes) {
        input_open = false;
      } else if (keys) {
        PushKeys(*bytes, session.commands());
      } else {
        pending += *bytes;
        for (std::size_t end; (end = pending.find('\n')) != std::string::npos; pending.erase(0, end + 1)) {
          PushLine(pending.substr(0, end), session.commands());
        }
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const auto now = std::chrono::steady_clock::now();
    if (now < next_draw) continue;
    const live::LiveFrame frame = session.frames().Load();
    if (frame.timing.ticks == 0) continue;  // nothing has run yet
    if (dashboard) {
      DrawDashboard(frame, history);
      next_draw = now + kRefresh;
    } else {
      std::cout << live::RenderLogLine(frame) << std::endl;
      next_draw = now + kLogEvery;
    }
  }
  const live::LiveFrame last = session.frames().Load();
  if (dashboard) {
    DrawDashboard(last, history);
  } else {
    std::cout << live::RenderLogLine(last) << std::endl;
  }
}

}  // namespace

CLI::App* AddSessionCommand(CLI::App& app, SessionCommandOptions& options) {
  CLI::App* command = app.add_subcommand(
      "session",
      "A live session: the teleoperated touch on the wall clock at loop.rate with a person at the device — sim: the "
      "simulated device and operator model steered from the keyboard; evdev: a Linux input device (a 3-D mouse, a "
      "joystick) as position or rate input, keys device.evdev.*; ros2: a ROS 2 haptic-device driver publishing "
      "geometry_msgs/PoseStamped on ros2.device_pose_topic and rendering the WrenchStamped of "
      "ros2.handle_wrench_topic, keys device.ros2.* on dds.domain_id. Shows a terminal dashboard (a line log when "
      "stdout is not a terminal, commands then from stdin lines), runs with the safety logic on, and records a run "
      "directory that nanoteleop replay reproduces. See docs/live.md.");
  command->add_option("scenario", options.scenario_path,
                      "Scenario YAML file (experiment.kind teleoperation); omitted = the embedded default as a "
                      "teleoperation.")
      ->check(CLI::ExistingFile);
  std::string devices;
  for (const std::string& name : SessionDeviceNames()) devices += (devices.empty() ? "" : ", ") + name;
  command->add_option("--device", options.device, "The device: " + devices + " (default: sim).");
  command->add_option("--slave", options.slave,
                      "Where the slave runs: inprocess (default), or dds: in another process, `nanoteleop slave "
                      "SCENARIO --clock realtime` on dds.domain_id and dds.partition (docs/distributed.md); with "
                      "--device sim.")
      ->check(CLI::IsMember({"inprocess", "dds"}));
  command->add_option("--duration", options.duration_s,
                      "End the session after this many seconds; 0 runs until q or Ctrl-C (default: 0).")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--out", options.out_dir, "Run directory (default: runs/session-<UTC date>-<time>).");
  command->add_option("--set", options.sets, "Override one scenario key (repeatable).")->allow_extra_args(false);
  command->add_flag("--force", options.force, "Allow a non-empty run directory (its run files are replaced).");
  command->add_flag("--quiet", options.quiet, "No notes and no closing summary on stderr.");
  AddViewServerOptions(command, options.view);
  SetExamples(command, {"nanoteleop session --device sim --duration 0.5 --out runs/session-example --force",
                        "nanoteleop replay runs/session-example"});
  return command;
}

int RunSessionCommand(const SessionCommandOptions& options) {
  config::Scenario scenario(config::ScenarioSchema());
  if (options.scenario_path.empty()) {
    scenario.ApplySet("experiment.kind=teleoperation");
  } else {
    scenario.LoadYamlFile(options.scenario_path);
  }
  for (const std::string& assignment : options.sets) scenario.ApplySet(assignment);
  SessionDeviceOptions device_options;
  device_options.scenario = &scenario;
  const std::unique_ptr<teleop::HapticDriver> driver = MakeHapticDriver(options.device, device_options);

  live::LiveSessionOptions live_options;
  // Declared before the session, so the remote peer (which publishes the end frame) goes before its connection.
  std::shared_ptr<distributed::MasterConnection> connection;
  if (options.slave == "dds") {
    if (driver) {
      throw common::ValidationError("--slave dds runs with --device sim only: a device's session keeps its slave in "
                                    "process (docs/live.md)");
    }
    // `nanoteleop slave SCENARIO --clock realtime` turns the safety logic on the same way, so the scenarios agree.
    if (!scenario.GetBoolean("safety.enabled")) scenario.ApplySet("safety.enabled=true");
    InstallStopSignals();
    distributed::ConnectOptions connect;
    connect.clock = teleop_dds::DdsParams::Clock::kRealtime;
    connect.stop = &g_stop;
    connect.caller_paces = true;  // the live loop keeps the period
    if (!options.quiet) {
      std::cerr << "nanoteleop session: waiting for the slave (nanoteleop slave SCENARIO --clock realtime)\n";
    }
    connection = distributed::MasterConnection::Connect(scenario, connect);
    live_options.slave_peer_factory = connection->MakeSlavePeerFactory();
  }
  const std::string out_dir = options.out_dir.empty() ? DefaultOutDir() : options.out_dir;
  live_options.out_dir = out_dir;
  live_options.force = options.force;
  live_options.duration_s = options.duration_s;
  live_options.scenario_file = options.scenario_path;
  live_options.driver = driver.get();
  live::LiveSession session(scenario, std::move(live_options));
  // The browser view serves the session (liveview/); its URL is the first line on stdout. With --device browser
  // the page's mouse is the hand. Declared after the session, so it stops before the frames it reads go.
  const liveview::ViewServer view(ToViewServerOptions(options.view), session.frames(),
                                  liveview::DescribeScene(scenario),
                                  dynamic_cast<liveview::BrowserDriver*>(driver.get()));
  std::cout << view.url() << std::endl;
  InstallStopSignals();
  session.Start();
  RunInterface(session);
  const live::LiveSessionResult result = session.Wait();
  RestoreTerminal();
  if (!options.quiet) {
    for (const std::string& note : session.notes()) std::cerr << "nanoteleop: note: " << note << "\n";
    const live::LiveLoopTiming& t = result.timing;
    std::fprintf(stderr,
                 "nanoteleop session: %llu ticks at %.0f Hz, %llu overruns, %llu deadline misses, worst lateness "
                 "%.3f ms; run directory %s (nanoteleop replay %s)\n",
                 static_cast<unsigned long long>(t.ticks), 1.0 / t.period_s,
                 static_cast<unsigned long long>(t.overruns), static_cast<unsigned long long>(t.deadline_misses),
                 t.max_lateness_s * 1e3, out_dir.c_str(), out_dir.c_str());
  }
  if (!result.ok) throw common::Error(result.message + " (the log up to it is kept)");
  return 0;
}

}  // namespace nanoteleop::apps
