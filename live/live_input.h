#pragma once
/// What the operator's interface (the terminal dashboard, stdin lines, the browser view) tells a live session
/// (docs/live.md): one plain command per key, passed to the haptic loop through a fixed-capacity single-producer
/// single-consumer ring of atomics (live/spsc_ring.h), so the UI thread never takes a lock the loop could wait on
/// and the loop never waits for the UI. The loop takes at most kMaxCommandsPerTick commands a tick; a full queue
/// drops the newest command and counts it.
/// Units: SI (m for a hand step, in the device base frame M, z away from the sample).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <type_traits>

#include "live/spsc_ring.h"

namespace nanoteleop::live {

enum class LiveCommandKind : std::int32_t {
  kMove = 0,             ///< move the intended hand position by `delta` (sim)
  kPush = 1,             ///< push slowly by `delta` at the current height (sim)
  kPress = 2,            ///< move down until the press force is felt, then hold (sim)
  kRelease = 3,          ///< end a press and lift (sim)
  kHold = 4,             ///< stop where the hand is (sim)
  kRecentre = 5,         ///< back to the start position (sim)
  kEmergencyStop = 6,    ///< latched E-stop: force 0 at once
  kClearEmergencyStop = 7,  ///< clears a latched E-stop; force returns after the safe start
  kDeadManToggle = 8,    ///< sim: the dead-man key (a device uses its kButtonPrimary)
  kQuit = 9,             ///< end the session (the log is completed)
  kClutchToggle = 10,    ///< clutch (indexing): opened, the hand moves without the tip; closed, the tip goes on
};

/// "move", "push", "press", "release", "hold", "recentre", "emergency_stop", "clear_emergency_stop",
/// "dead_man_toggle", "quit", "clutch_toggle" (events.csv and the stdin commands of `nanoteleop session`).
std::string_view LiveCommandName(LiveCommandKind kind) noexcept;
/// The kind named `name`; nullopt for another name. noexcept.
std::optional<LiveCommandKind> TryParseLiveCommand(std::string_view name) noexcept;

struct LiveCommand {
  LiveCommandKind kind = LiveCommandKind::kHold;
  std::array<double, 3> delta{};  ///< m, in M (kMove, kPush)
};
static_assert(std::is_trivially_copyable_v<LiveCommand>);

inline constexpr std::size_t kMaxCommandsPerTick = 8;

/// The commands of one UI thread to the loop (live/spsc_ring.h): kCommandQueueCapacity of them in flight.
inline constexpr std::size_t kCommandQueueCapacity = 256;
using LiveCommandQueue = SpscRing<LiveCommand>;

}  // namespace nanoteleop::live
