// The browser test's live session stand-in (browser_view_test.js): a ViewServer in live mode with a BrowserDriver,
// and a 1 kHz loop that reads the driver and stores a frame whose values follow known formulas, so the test can
// check what the page shows: gap = 20 nm + 5 nm·sin(π·t), the stage at α_p = 1e-6 of the hand, the tip force of a
// sphere–plane van der Waals law −A·R/(6·d²) (A = 1e-19 J, R = 20 nm). Prints the URL first, then "hand x y z
// buttons" (m) whenever the driver read a new hand from the page. Ends when stdin closes or after 120 s.
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "live/latest_value.h"
#include "live/live_frame.h"
#include "liveview/browser_driver.h"
#include "liveview/view_server.h"

int main() {
  using namespace nanoteleop;
  live::LatestValue<live::LiveFrame> frames;
  liveview::BrowserDriver driver;
  liveview::SceneDescription scene;
  scene.title = "browser test";
  scene.tip_radius_m = 20e-9;
  scene.cantilever_stiffness_N_per_m = 0.2;
  liveview::ViewServerOptions options;
  options.port = 0;
  liveview::ViewServer server(options, frames, scene, &driver);
  std::printf("%s\n", server.url().c_str());
  std::fflush(stdout);

  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> readings{0};
  std::array<std::atomic<double>, 3> hand{};
  std::atomic<std::uint32_t> buttons{0};
  std::thread loop([&] {
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    for (std::uint64_t n = 0; !stop.load(); ++n) {
      teleop::HapticDriverReading reading;
      if (driver.Read(reading) == teleop::HapticDriverStatus::kOk) {
        for (int i = 0; i < 3; ++i) hand[i].store(reading.p_MH[i]);
        buttons.store(reading.buttons);
        readings.fetch_add(1);
      }
      const double t = 1e-3 * static_cast<double>(n + 1);
      live::LiveFrame frame;
      frame.sample.sequence = n;
      frame.sample.time_s = t;
      for (int i = 0; i < 3; ++i) {
        frame.sample.p_MH[i] = reading.p_MH[i];
        frame.sample.p_ST[i] = 1e-6 * reading.p_MH[i];
      }
      frame.sample.gap_m = 20e-9 + 5e-9 * std::sin(M_PI * t);
      frame.sample.f_T_S[2] = -1e-19 * 20e-9 / (6.0 * frame.sample.gap_m * frame.sample.gap_m);
      frame.sample.f_H_M[2] = 1e8 * frame.sample.f_T_S[2];
      frame.sample.deflection_m = frame.sample.f_T_S[2] / 0.2;
      frame.contact = live::ContactState::kAttractive;
      frame.force_scale = 1e8;
      frame.position_scale = 1e-6;
      frame.timing.period_s = 1e-3;
      frame.timing.ticks = n + 1;
      frames.Store(frame);
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
    }
  });

  std::uint64_t printed = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd input{STDIN_FILENO, POLLIN, 0};
    if (poll(&input, 1, 10) > 0) {
      char buffer[256];
      if (read(STDIN_FILENO, buffer, sizeof buffer) <= 0) break;  // the test closed stdin: done
    }
    if (readings.load() != printed) {
      printed = readings.load();
      std::printf("hand %.9g %.9g %.9g %u\n", hand[0].load(), hand[1].load(), hand[2].load(), buttons.load());
      std::fflush(stdout);
    }
  }
  stop = true;
  loop.join();
  return 0;
}
