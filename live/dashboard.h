#pragma once
/// The terminal dashboard of a live session (docs/live.md "Dashboard"): a pure function of the newest LiveFrame and
/// a short history to the text of a plain 80×24 terminal — 24 lines, at most 80 ASCII characters each, no control
/// characters (the caller positions the cursor) — and the one-line log used when stdout is not a terminal.
///
/// Shown: the gap (nm), the tip force f_T_S.z (nN, > 0 repulsive), the felt force f_H_M.z (N, > 0 pushes the hand
/// up), the contact state (FREE, ATTRACTIVE, CONTACT, JUMPED), the hand and the intended hand position (mm, in M),
/// the stage (nm), the observed energy E_obs.z (J), the scales, the link and the safety gate's mode, the loop
/// timing (rate, ticks, overruns, deadline misses, worst lateness, the last tick's work), a banner for a latched
/// emergency stop and for a released dead-man, the tip force's recent history, and the keys.
/// Rendering allocates (it runs on the UI thread, never in the loop).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "live/live_frame.h"

namespace nanoteleop::live {

inline constexpr int kDashboardColumns = 80;
inline constexpr int kDashboardRows = 24;

/// The tip force of the last frames the dashboard drew (one per refresh), oldest first, for its history line.
class DashboardHistory {
 public:
  static constexpr std::size_t kLength = 60;
  void Add(const LiveFrame& frame) noexcept;
  /// The values held, oldest first (at most kLength).
  std::vector<double> tip_force_z_N() const;

 private:
  std::array<double, kLength> values_{};
  std::size_t next_ = 0;
  std::size_t count_ = 0;
};

/// The 24 lines (each ≤ 80 characters, no '\n') of the dashboard for `frame`.
std::vector<std::string> RenderDashboard(const LiveFrame& frame, const DashboardHistory& history);

/// One line for a log (stdout not a terminal): time, gap, tip force, felt force, contact, safety, loop counts.
std::string RenderLogLine(const LiveFrame& frame);

}  // namespace nanoteleop::live
