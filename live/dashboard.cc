#include "live/dashboard.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "teleop/link_watchdog.h"
#include "teleop/master_safety.h"

namespace nanoteleop::live {

namespace {

// printf into a string.
std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char text[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  return text;
}

// printf into a string, cut to the dashboard's width.
template <typename... Args>
std::string Line(const char* format, Args... args) {
  std::string line = Format(format, args...);
  if (line.size() > static_cast<std::size_t>(kDashboardColumns)) line.resize(kDashboardColumns);
  return line;
}

std::string Upper(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string_view SafetyName(const LiveFrame& frame) {
  return teleop::MasterSafetyModeName(static_cast<teleop::MasterSafetyMode>(frame.sample.safety_master_mode));
}

// One character per value of `values`, its height among " .:-=+*#" between the smallest and the largest.
std::string Sparkline(const std::vector<double>& values) {
  static constexpr char kLevels[] = " .:-=+*#";
  if (values.empty()) return "";
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  std::string line;
  for (const double v : values) {
    const double span = *high - *low;
    const int level = span > 0.0 ? static_cast<int>(std::lround((v - *low) / span * 7.0)) : 0;
    line += kLevels[std::clamp(level, 0, 7)];
  }
  return line;
}

constexpr double kNano = 1e9;
constexpr double kMilli = 1e3;

}  // namespace

void DashboardHistory::Add(const LiveFrame& frame) noexcept {
  values_[next_] = frame.sample.f_T_S[2];
  next_ = (next_ + 1) % kLength;
  count_ = std::min(count_ + 1, kLength);
}

std::vector<double> DashboardHistory::tip_force_z_N() const {
  std::vector<double> values;
  for (std::size_t i = 0; i < count_; ++i) values.push_back(values_[(next_ + kLength - count_ + i) % kLength]);
  return values;
}

std::vector<std::string> RenderDashboard(const LiveFrame& frame, const DashboardHistory& history) {
  const session::SessionSample& s = frame.sample;
  const LiveLoopTiming& t = frame.timing;
  const double rate_Hz = t.period_s > 0.0 ? 1.0 / t.period_s : 0.0;
  std::vector<std::string> lines;
  lines.push_back(Line("nanoteleop session   device %-7s  t %9.3f s   %s", frame.simulated_device ? "sim" : "driver",
                       s.time_s, frame.finished ? "[FINISHED]" : "[LIVE]"));
  lines.push_back(std::string(kDashboardColumns, '-'));
  lines.push_back(Line("gap          %10.3f nm      contact      %s", s.gap_m * kNano,
                       Upper(ContactStateName(frame.contact)).c_str()));
  lines.push_back(Line("tip force    %10.3f nN      (z, > 0 repulsive)", s.f_T_S[2] * kNano));
  lines.push_back(Line("felt force   %10.4f N       (z, > 0 up)%s", s.f_H_M[2],
                       frame.renders_force ? "" : "  shown only: the device renders none"));
  lines.push_back(Line("hand z       %10.3f mm      intended z   %10.3f mm%s", s.p_MH[2] * kMilli,
                       frame.p_intent_M[2] * kMilli, frame.pressing ? "  PRESS" : ""));
  lines.push_back(Line("hand x, y    %8.3f %8.3f mm   stage x, y %8.3f %8.3f nm", s.p_MH[0] * kMilli,
                       s.p_MH[1] * kMilli, s.p_ST[0] * kNano, s.p_ST[1] * kNano));
  lines.push_back(Line("energy obs   %10.3e J       scales a_p %.3g m/m  a_f %.3g N/N", s.energy_observed_J[2],
                       frame.position_scale, frame.force_scale));
  lines.push_back(Line("link         %-12s     safety       %s%s", frame.link_up ? "up" : "DOWN",
                       std::string(SafetyName(frame)).c_str(), frame.clutch_open ? "  CLUTCH OPEN" : ""));
  lines.push_back(Line("loop %6.0f Hz  ticks %llu  overruns %llu  misses %llu  worst late %.3f ms", rate_Hz,
                       static_cast<unsigned long long>(t.ticks), static_cast<unsigned long long>(t.overruns),
                       static_cast<unsigned long long>(t.deadline_misses), t.max_lateness_s * kMilli));
  lines.push_back(Line("     work %.1f us  priority %s  dropped: samples %llu  keys %llu", t.last_tick_work_s * 1e6,
                       frame.realtime_priority ? "SCHED_FIFO" : "normal",
                       static_cast<unsigned long long>(frame.dropped_samples),
                       static_cast<unsigned long long>(frame.dropped_commands)));
  lines.push_back(std::string(kDashboardColumns, '-'));
  lines.push_back(frame.emergency_stop ? Line("*** EMERGENCY STOP: no force. x clears (then the safe start) ***")
                                       : std::string());
  lines.push_back(frame.dead_man_released ? Line("*** DEAD-MAN RELEASED: no force (m toggles it for sim) ***")
                                          : std::string());
  lines.push_back(Line("tip force, last %zu refreshes:", history.tip_force_z_N().size()));
  lines.push_back(Line("[%s]", Sparkline(history.tip_force_z_N()).c_str()));
  lines.push_back(std::string(kDashboardColumns, '-'));
  lines.push_back(Line("keys  arrows/WASD move x,y   r/f or PgUp/PgDn z   shift+WASD push (slow)"));
  lines.push_back(Line("      p press   u release (lift)   h hold   c re-centre   i clutch (indexing)"));
  lines.push_back(Line("      e EMERGENCY STOP   x clear it   m dead-man (sim)   q quit"));
  while (lines.size() < static_cast<std::size_t>(kDashboardRows)) lines.emplace_back();
  return lines;
}

std::string RenderLogLine(const LiveFrame& frame) {
  const session::SessionSample& s = frame.sample;
  return Format("t %.3f s gap %.3f nm tip %.3f nN felt %.4f N %s safety %s%s%s%s overruns %llu misses %llu", s.time_s,
              s.gap_m * kNano, s.f_T_S[2] * kNano, s.f_H_M[2], std::string(ContactStateName(frame.contact)).c_str(),
              std::string(SafetyName(frame)).c_str(), frame.emergency_stop ? " E-STOP" : "",
              frame.dead_man_released ? " DEAD-MAN" : "", frame.clutch_open ? " CLUTCH" : "",
              static_cast<unsigned long long>(frame.timing.overruns),
              static_cast<unsigned long long>(frame.timing.deadline_misses));
}

}  // namespace nanoteleop::live
