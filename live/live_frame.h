#pragma once
/// What a live session (docs/live.md) shows of itself: one plain record per haptic tick, published through
/// live::LatestValue (live/latest_value.h) for the terminal dashboard and the browser view, which read it at their
/// own rates (≥ 10 Hz and ≥ 30 frames/s) and never block the loop. SI throughout; frames as in
/// session/session_sample.h.

#include <array>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "session/session_sample.h"

namespace nanoteleop::live {

/// The tip's state as the dashboard names it.
enum class ContactState : std::int32_t {
  kFree = 0,        ///< out of the attractive range: |tip force| below the attraction threshold
  kAttractive = 1,  ///< not in contact, pulled towards the sample (f_T_S.z < −threshold)
  kContact = 2,     ///< in repulsive contact or on a capillary neck
  kJumped = 3,      ///< the tip has just snapped into contact (jump-to-contact), held for the dashboard to show
};

/// |f_T_S.z| below which a tip out of contact counts as free, N: the van der Waals pull on the reference tip
/// (R = 10 nm, A ≈ 1e-19 J, F = A·R/(6·d²), docs/models.md §2.1) is ≈ 7 pN at d = 5 nm and ≈ 0.4 pN at 20 nm.
inline constexpr double kAttractionThreshold_N = 1e-12;
/// How long kJumped is shown after the tip snaps into contact, s (two dashboard refreshes; the browser view derives a run's jumped frames with the same 0.2 s).
inline constexpr double kJumpShown_s = 0.2;

/// The state of a tick: kContact (in contact or on a neck), shown as kJumped while `time_since_contact_s` (since
/// the tick the contact began) is below kJumpShown_s; out of contact kAttractive when f_T_S.z < −threshold, else
/// kFree. noexcept.
ContactState ClassifyContact(const session::SessionSample& sample, double time_since_contact_s) noexcept;
/// "free", "attractive", "contact", "jumped".
std::string_view ContactStateName(ContactState state) noexcept;

/// The loop's own timing, counted since the session started.
struct LiveLoopTiming {
  double period_s = 0.0;             ///< s, the loop's nominal period
  std::uint64_t ticks = 0;           ///< ticks run
  std::uint64_t overruns = 0;        ///< ticks whose work ended after their period's end
  std::uint64_t deadline_misses = 0; ///< ticks that started more than one period late
  double last_tick_work_s = 0.0;     ///< s, wall time of the last tick's work
  double max_lateness_s = 0.0;       ///< s, worst start lateness
};

/// One frame of a live session.
struct LiveFrame {
  session::SessionSample sample{};   ///< the tick's record, as logged
  LiveLoopTiming timing{};
  ContactState contact = ContactState::kFree;
  std::array<double, 3> p_intent_M{};  ///< m, the hand position the operator (model) is steered to, in M
  double force_scale = 0.0;            ///< α_f, N at the hand per N at the tip, as currently set
  double position_scale = 0.0;         ///< α_p, m at the tip per m at the hand, as currently set
  bool emergency_stop = false;         ///< latched E-stop: no force until the operator clears it
  bool dead_man_released = false;     ///< the dead-man switch is released: no force
  bool clutch_open = false;            ///< indexing: the hand moves without moving the tip
  bool link_up = true;                 ///< the link to the slave (always true in process)
  bool finished = false;               ///< the session has ended (the last frame)
  bool simulated_device = true;        ///< the `sim` device (operator model steered from the keys)
  bool renders_force = true;           ///< the device renders force (else the felt force is only shown)
  bool realtime_priority = false;      ///< the loop thread runs SCHED_FIFO
  bool pressing = false;               ///< sim: a press is under way or held
  std::uint64_t dropped_samples = 0;   ///< samples the recorder's ring could not take (the log has gaps)
  std::uint64_t dropped_commands = 0;  ///< commands the input queue could not take
};
static_assert(std::is_trivially_copyable_v<LiveFrame>);

}  // namespace nanoteleop::live
