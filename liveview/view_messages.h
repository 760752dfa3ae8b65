#pragma once
/// The messages of the browser view's WebSocket (docs/live.md "Browser view", the one definition of the format):
/// JSON text, one object per message, SI values with unit-suffixed names (docs/conventions.md).
///   server → page  "hello" once per connection (mode, scene, run length and its downsampled series in scrub
///                  mode), then "frame" at the server's frame rate;
///   page → server  "seek" {index}, "play", "pause" (scrub mode), "hand" {p_m: [x, y, z], buttons} (the browser
///                  device, liveview/browser_driver.h).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "live/live_frame.h"
#include "liveview/view_server.h"

namespace nanoteleop::liveview {

/// The "hello" message. `recorded` is null in live mode; in scrub mode the series holds at most `max_points`
/// evenly spaced frames of the run (time, gap, tip force z, felt force x, y, z, observed energy z). With `hand` (the
/// `browser` device) it says so and gives the hand's workspace, which the page's drags span.
std::string HelloMessage(const SceneDescription& scene, const RecordedFrames* recorded, const BrowserDriver* hand,
                         double frame_rate_Hz, std::size_t max_points = 2000);

/// A "frame" message: `index` is the frame's index in the recorded run (−1 live), `playing` the cursor's state.
std::string FrameMessage(const live::LiveFrame& frame, std::int64_t index, bool playing);

/// A message from the page.
struct PageMessage {
  enum class Kind { kSeek, kPlay, kPause, kHand };
  Kind kind = Kind::kPlay;
  std::int64_t index = 0;                ///< kSeek
  std::array<double, 3> p_M{};           ///< kHand, m
  std::uint32_t buttons = 0;             ///< kHand
};

/// Parses a page message; false for text that is not one (unknown type, missing or non-finite field): the server
/// ignores it.
bool ParsePageMessage(std::string_view text, PageMessage& message);

}  // namespace nanoteleop::liveview
