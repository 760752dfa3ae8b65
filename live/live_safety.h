#pragma once
/// The operator's safety controls of a live session (docs/live.md "Safety", issue 15 item 4) on top of the master's
/// safety gate (teleop/master_safety.h, docs/safety.md), which does the rest: a zero force from the tick of a stop,
/// the rejoin that re-anchors the slave, and the safe start — force returns only once the commanded force has stayed
/// small for safety.rejoin_quiet_time.
///
/// Per tick, before the session steps, `Update` turns the operator's inputs into at most one request to the gate:
///   - safe start: the first tick stops the gate (the session starts with no force) and arms a re-enable;
///   - latched emergency stop: a press latches and stops at once; only the clear key unlatches (nothing else does,
///     not the dead-man), and the clear arms a re-enable;
///   - dead-man: released (the sim's key, or a device's kButtonPrimary) stops; pressed again arms a re-enable;
///   - a device that is disconnected or reports a fault stops.
/// Force is wanted when nothing latches, the dead-man is held and the device is ok. A stop is requested on every tick
/// force is not wanted while the gate is not in kSafeStop. An armed re-enable is requested on the first tick force
/// is wanted, the gate is in kSafeStop and its watchdog reports the link kLinked (the gate refuses it otherwise),
/// then disarmed: after a lost link (the DDS watchdog trips the gate) force returns only after an explicit operator
/// action (the clear key or a dead-man press), as docs/safety.md requires. Never both requests in one tick.
/// Real time: `Update` is noexcept, allocates nothing; the state is the caller's.

#include <cstdint>

#include "teleop/link_watchdog.h"
#include "teleop/master_safety.h"

namespace nanoteleop::live {

struct LiveSafetyInput {
  bool emergency_stop_pressed = false;  ///< the E-stop key since the last tick
  bool clear_pressed = false;           ///< the clear key since the last tick
  bool dead_man_held = true;            ///< the dead-man is held now
  bool device_ok = true;                ///< the device reads ok (not disconnected, no fault)
  teleop::MasterSafetyMode gate_mode = teleop::MasterSafetyMode::kEngaged;  ///< the gate after the last tick
  teleop::LinkState link = teleop::LinkState::kWaitingForPeer;              ///< its watchdog after the last tick
};

/// The request for this tick's gate (session::MasterSide::EmergencyStop / RequestReEnable).
struct LiveSafetyAction {
  bool emergency_stop = false;
  bool re_enable = false;
};

struct LiveSafetyState {
  bool started = false;
  bool latched = false;         ///< the E-stop is latched
  bool re_enable_armed = false;
  bool dead_man_held = true;    ///< as of the last tick
  std::uint64_t emergency_stops = 0;      ///< E-stop presses
  std::uint64_t clears = 0;               ///< clear presses that unlatched
  std::uint64_t dead_man_releases = 0;
  std::uint64_t stop_requests = 0;        ///< stops requested of the gate (the safe start's included)
  std::uint64_t re_enable_requests = 0;
};

/// Whether force is wanted (see the file comment). noexcept.
bool LiveForceWanted(const LiveSafetyState& state, const LiveSafetyInput& input) noexcept;

/// One tick (see the file comment). noexcept, no allocation.
LiveSafetyAction UpdateLiveSafety(const LiveSafetyInput& input, LiveSafetyState* state) noexcept;

}  // namespace nanoteleop::live
