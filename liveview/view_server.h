#pragma once
/// The browser view's server (docs/live.md "Browser view"): an embedded HTTP/WebSocket server (CivetWeb) that
/// serves the page (liveview/web_assets.h), three.js from Debian's libjs-three at /three/three.min.js, and a
/// WebSocket at /ws that streams frames to every connected page at `frame_rate_Hz`.
///
/// Two modes, one page:
///   live   the frames come from a live::LatestValue<live::LiveFrame> that the 1 kHz haptic loop writes; each
///          client's sender thread Loads it at its own rate, so no client, slow or absent, ever blocks the loop
///          (the cell's Store is wait-free);
///   scrub  the frames of a finished run (liveview/run_frames.h); each page has its own cursor, moved by its slider
///          and its play/pause.
/// Messages are JSON text (docs/live.md "Browser view": hello, frame; from the page: seek, play, pause, hand).
///
/// Access: bound to 127.0.0.1 by default. Any other address requires a random token (16 bytes of /dev/urandom as
/// hex) in the URL (`?token=…`, then a same-site cookie); requests without it are refused with 403. url() is what
/// the program prints as its first line.
///
/// Construction starts the server and is the only place that throws: common::ValidationError for a bad option,
/// common::IoError when the address or port cannot be bound or three.js cannot be read, common::Error when the
/// CivetWeb library lacks WebSocket support. The destructor closes every connection and joins its thread.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "live/latest_value.h"
#include "live/live_frame.h"
#include "liveview/browser_driver.h"

namespace nanoteleop::liveview {

struct ViewServerOptions {
  std::string bind_address = "127.0.0.1";  ///< IPv4 address to listen on; outside 127.0.0.0/8 a token is required
  int port = 8765;                         ///< TCP port; 0 picks a free one (url() and port() tell which)
  double frame_rate_Hz = 60.0;             ///< frames sent per second to each page (≥ 30 for the view, ≤ 1000)

  /// Messages read "ViewServerOptions.port (70000) must be in [0, 65535]".
  void ValidateOrThrow() const;
};

/// What the page draws besides the frames: the fixed parts of the scene. SI.
struct SceneDescription {
  std::string title;                    ///< scenario name, shown in the page's header
  double tip_radius_m = 10e-9;          ///< m, apex radius of the tip
  double cantilever_stiffness_N_per_m = 1.0;  ///< N/m, k_c: the page draws δ = F/k_c exaggerated
  double particle_radius_m = 0.0;       ///< m, 0 without a particle
  std::vector<std::array<double, 2>> fixture_path_m;  ///< m, virtual-fixture polyline in the sample plane (S)
};

/// The frames of a finished run, in time order (liveview/run_frames.h reads them from a run directory).
struct RecordedFrames {
  std::string source;                   ///< the run directory, for the page
  std::vector<live::LiveFrame> frames;  ///< non-empty
};

class ViewServer {
 public:
  /// Live mode: streams `frames`; with `hand` (the `browser` device), the page's drags move it. Both must outlive
  /// the server.
  ViewServer(const ViewServerOptions& options, const live::LatestValue<live::LiveFrame>& frames,
             SceneDescription scene, BrowserDriver* hand = nullptr);
  /// Scrub mode: serves a finished run.
  ViewServer(const ViewServerOptions& options, RecordedFrames recorded, SceneDescription scene);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  /// "http://127.0.0.1:8765/" (with "?token=…" when bound wider): the program's first line.
  const std::string& url() const;
  /// The port listened on (the chosen one when ViewServerOptions::port was 0).
  int port() const;
  /// The access token, empty when bound to loopback.
  const std::string& token() const;
  /// WebSocket clients connected now.
  std::size_t clients() const;
  /// Frame messages sent so far, over all clients.
  std::uint64_t frames_sent() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nanoteleop::liveview
