#include "live/live_input.h"

#include "common/enum_names.h"

namespace nanoteleop::live {

namespace {

constexpr common::NameTable<LiveCommandKind, 11> kLiveCommandNames = {{
    {LiveCommandKind::kMove, "move"},
    {LiveCommandKind::kPush, "push"},
    {LiveCommandKind::kPress, "press"},
    {LiveCommandKind::kRelease, "release"},
    {LiveCommandKind::kHold, "hold"},
    {LiveCommandKind::kRecentre, "recentre"},
    {LiveCommandKind::kEmergencyStop, "emergency_stop"},
    {LiveCommandKind::kClearEmergencyStop, "clear_emergency_stop"},
    {LiveCommandKind::kDeadManToggle, "dead_man_toggle"},
    {LiveCommandKind::kQuit, "quit"},
    {LiveCommandKind::kClutchToggle, "clutch_toggle"},
}};

}  // namespace

std::string_view LiveCommandName(LiveCommandKind kind) noexcept { return common::NameOf(kLiveCommandNames, kind); }

std::optional<LiveCommandKind> TryParseLiveCommand(std::string_view name) noexcept {
  return common::TryParseName(kLiveCommandNames, name);
}

}  // namespace nanoteleop::live
