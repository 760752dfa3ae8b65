#include "live/live_safety.h"

namespace nanoteleop::live {

bool LiveForceWanted(const LiveSafetyState& state, const LiveSafetyInput& input) noexcept {
  return !state.latched && input.dead_man_held && input.device_ok;
}

LiveSafetyAction UpdateLiveSafety(const LiveSafetyInput& input, LiveSafetyState* state) noexcept {
  LiveSafetyState& s = *state;
  LiveSafetyAction action;
  if (input.emergency_stop_pressed) {
    if (!s.latched) ++s.emergency_stops;
    s.latched = true;
  } else if (input.clear_pressed) {
    if (s.latched) ++s.clears;
    s.latched = false;
    s.re_enable_armed = true;
  }
  if (s.dead_man_held && !input.dead_man_held) ++s.dead_man_releases;
  if (!s.dead_man_held && input.dead_man_held) s.re_enable_armed = true;
  s.dead_man_held = input.dead_man_held;

  if (!s.started) {
    // Safe start: no force until the gate's rejoin has seen a small commanded force.
    s.started = true;
    s.re_enable_armed = true;
    action.emergency_stop = true;
  } else if (!LiveForceWanted(s, input)) {
    action.emergency_stop = input.gate_mode != teleop::MasterSafetyMode::kSafeStop;
  } else if (s.re_enable_armed) {
    if (input.gate_mode != teleop::MasterSafetyMode::kSafeStop) {
      s.re_enable_armed = false;  // nothing to re-enable
    } else if (input.link == teleop::LinkState::kLinked) {
      action.re_enable = true;
      s.re_enable_armed = false;
    }
  }
  if (action.emergency_stop) ++s.stop_requests;
  if (action.re_enable) ++s.re_enable_requests;
  return action;
}

}  // namespace nanoteleop::live
