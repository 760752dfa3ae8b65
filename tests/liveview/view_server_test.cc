#include "liveview/view_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"
#include "liveview/web_assets.h"
#include "tests/liveview/loopback_client.h"

namespace nanoteleop::liveview {
namespace {

using testing::HttpGet;
using testing::WebSocketClient;
using std::chrono::milliseconds;

ViewServerOptions AnyFreePort() {
  ViewServerOptions options;
  options.port = 0;
  return options;
}

SceneDescription TestScene() {
  SceneDescription scene;
  scene.title = "test scene";
  scene.fixture_path_m = {{0.0, 0.0}, {50e-9, 0.0}};
  return scene;
}

live::LiveFrame FrameAt(std::uint64_t sequence) {
  live::LiveFrame frame;
  frame.sample.sequence = sequence;
  frame.sample.time_s = 1e-3 * static_cast<double>(sequence + 1);
  frame.sample.gap_m = 1e-9 * static_cast<double>(sequence % 50);
  frame.timing.period_s = 1e-3;
  frame.timing.ticks = sequence + 1;
  return frame;
}

TEST(ViewServerTest, ServesThePageItsScriptsAndThreeJsOnLoopback) {
  live::LatestValue<live::LiveFrame> frames;
  ViewServer server(AnyFreePort(), frames, TestScene());
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");
  EXPECT_TRUE(server.token().empty());

  const testing::HttpResponse page = HttpGet(server.port(), "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.body, std::string(FindWebAsset("/index.html")->body));
  for (const char* script : {"three/three.min.js", "view.js", "scene.js", "plots.js", "style.css"}) {
    EXPECT_NE(page.body.find(script), std::string::npos) << script;  // the page loads each
    EXPECT_EQ(HttpGet(server.port(), std::string("/") + script).status, 200) << script;
  }
  const testing::HttpResponse three = HttpGet(server.port(), "/three/three.min.js");
  EXPECT_EQ(three.status, 200);
  EXPECT_NE(three.body.find("REVISION"), std::string::npos);  // three.js r111 of Debian's libjs-three
  EXPECT_EQ(HttpGet(server.port(), "/no-such-file.js").status, 404);
}

TEST(ViewServerTest, BoundWiderRefusesEveryRequestWithoutTheToken) {
  live::LatestValue<live::LiveFrame> frames;
  ViewServerOptions options = AnyFreePort();
  options.bind_address = "0.0.0.0";  // every interface; the test talks to it over loopback only
  ViewServer server(options, frames, TestScene());
  ASSERT_EQ(server.token().size(), 32u);  // 16 random bytes as hex
  EXPECT_EQ(server.url(), "http://0.0.0.0:" + std::to_string(server.port()) + "/?token=" + server.token());

  EXPECT_EQ(HttpGet(server.port(), "/").status, 403);
  EXPECT_EQ(HttpGet(server.port(), "/three/three.min.js").status, 403);
  std::string wrong = server.token();
  wrong[0] = wrong[0] == 'a' ? 'b' : 'a';
  EXPECT_EQ(HttpGet(server.port(), "/?token=" + wrong).status, 403);
  EXPECT_EQ(HttpGet(server.port(), "/view.js", "nanoteleop_token=" + wrong).status, 403);
  WebSocketClient refused(server.port(), "/ws");
  EXPECT_FALSE(refused.connected());

  const testing::HttpResponse page = HttpGet(server.port(), "/?token=" + server.token());
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.set_cookie.find("nanoteleop_token=" + server.token()), std::string::npos);
  // The page's scripts come with the cookie the page set.
  EXPECT_EQ(HttpGet(server.port(), "/view.js", "nanoteleop_token=" + server.token()).status, 200);
  WebSocketClient accepted(server.port(), "/ws?token=" + server.token());
  EXPECT_TRUE(accepted.connected()) << accepted.error();
}

TEST(ViewServerTest, TwoServersWithTokensDrawDifferentTokens) {
  live::LatestValue<live::LiveFrame> frames;
  ViewServerOptions options = AnyFreePort();
  options.bind_address = "0.0.0.0";
  ViewServer first(options, frames, TestScene());
  ViewServer second(options, frames, TestScene());
  EXPECT_NE(first.token(), second.token());
}

TEST(ViewServerTest, RefusesABadAddressAndAPortInUse) {
  live::LatestValue<live::LiveFrame> frames;
  ViewServerOptions options = AnyFreePort();
  options.bind_address = "localhost:80";
  try {
    ViewServer server(options, frames, TestScene());
    FAIL() << "expected a refusal";
  } catch (const common::ValidationError& error) {
    EXPECT_NE(std::string(error.what()).find("ViewServerOptions.bind_address (\"localhost:80\") must be an IPv4"),
              std::string::npos)
        << error.what();
  }
  ViewServer taken(AnyFreePort(), frames, TestScene());
  ViewServerOptions same = AnyFreePort();
  same.port = taken.port();
  EXPECT_THROW(ViewServer(same, frames, TestScene()), common::IoError);
  ViewServerOptions slow = AnyFreePort();
  slow.frame_rate_Hz = 0.5;
  EXPECT_THROW(ViewServer(slow, frames, TestScene()), common::ValidationError);
}

// A 1 kHz writer and a page: the page gets the hello, then frames at >= 30 per second that follow the writer.
TEST(ViewServerTest, StreamsTheNewestFramesAtTheFrameRate) {
  live::LatestValue<live::LiveFrame> frames;
  ViewServer server(AnyFreePort(), frames, TestScene());
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> written{0};
  std::thread writer([&] {
    for (std::uint64_t n = 0; !stop.load(); ++n) {
      frames.Store(FrameAt(n));
      written.store(n);
      std::this_thread::sleep_for(milliseconds(1));
    }
  });
  WebSocketClient page(server.port(), "/ws");
  ASSERT_TRUE(page.connected()) << page.error();
  const auto start = std::chrono::steady_clock::now();
  page.WaitFor(1, milliseconds(2000));
  std::this_thread::sleep_for(milliseconds(1000));
  const std::vector<std::string> messages = page.messages();
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stop = true;
  writer.join();

  ASSERT_GE(messages.size(), 2u);
  const nlohmann::json hello = nlohmann::json::parse(messages[0]);
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["mode"], "live");
  EXPECT_EQ(hello["scene"]["title"], "test scene");
  EXPECT_EQ(hello["scene"]["fixture_path_m"][1][0], 50e-9);
  // 60 frames/s requested; >= 30 delivered even on a loaded machine.
  const double rate = static_cast<double>(messages.size() - 1) / elapsed_s;
  EXPECT_GE(rate, 30.0) << messages.size() - 1 << " frames in " << elapsed_s << " s";
  std::uint64_t previous = 0;
  for (std::size_t i = 1; i < messages.size(); ++i) {
    const nlohmann::json frame = nlohmann::json::parse(messages[i]);
    ASSERT_EQ(frame["type"], "frame");
    const auto sequence = frame["sequence"].get<std::uint64_t>();
    if (i > 1) {
      EXPECT_GT(sequence, previous);  // a frame is sent only when something new was stored
    }
    EXPECT_EQ(frame["loop"]["ticks"].get<std::uint64_t>(), sequence + 1);
    EXPECT_DOUBLE_EQ(frame["gap_m"].get<double>(), 1e-9 * static_cast<double>(sequence % 50));
    previous = sequence;
  }
  EXPECT_GT(previous, written.load() - 200);  // the last frame sent is recent, not a stale one
  EXPECT_GE(server.frames_sent(), messages.size() - 1);  // counted when sent; more may have gone since
}

RecordedFrames RecordedRun(std::size_t frames) {
  RecordedFrames recorded;
  recorded.source = "runs/test";
  for (std::size_t n = 0; n < frames; ++n) recorded.frames.push_back(FrameAt(n));
  return recorded;
}

// The newest frame message of `page` (waiting up to 1 s for one after `after` messages).
nlohmann::json NewestFrame(WebSocketClient& page, std::size_t after) {
  page.WaitFor(after + 1, milliseconds(1000));
  return nlohmann::json::parse(page.messages().back());
}

// Scrub mode: the page's seek, play and pause move its own cursor through the run.
TEST(ViewServerTest, ScrubModeSeeksPlaysAndPausesThePagesCursor) {
  ViewServer server(AnyFreePort(), RecordedRun(5000), TestScene());  // 5 s of frames at 1 ms
  WebSocketClient page(server.port(), "/ws");
  ASSERT_TRUE(page.connected());
  ASSERT_GE(page.WaitFor(2, milliseconds(2000)), 2u);
  const nlohmann::json hello = nlohmann::json::parse(page.messages()[0]);
  EXPECT_EQ(hello["mode"], "scrub");
  EXPECT_EQ(hello["run"]["frames"], 5000);
  EXPECT_EQ(hello["run"]["source"], "runs/test");
  EXPECT_EQ(hello["run"]["series"]["time_s"].size(), 2000u);  // downsampled for the whole-run plots
  EXPECT_DOUBLE_EQ(hello["run"]["series"]["time_s"].back().get<double>(), 5.0);
  EXPECT_EQ(NewestFrame(page, 1)["index"], 0);  // paused at the start

  page.Send(R"({"type":"seek","index":1234})");
  std::this_thread::sleep_for(milliseconds(200));
  nlohmann::json frame = NewestFrame(page, page.messages().size());
  EXPECT_EQ(frame["index"], 1234);
  EXPECT_EQ(frame["sequence"], 1234);
  EXPECT_FALSE(frame["playing"].get<bool>());

  page.Send(R"({"type":"play"})");
  std::this_thread::sleep_for(milliseconds(300));
  frame = NewestFrame(page, page.messages().size());
  EXPECT_TRUE(frame["playing"].get<bool>());
  EXPECT_GT(frame["index"].get<int>(), 1234 + 100);  // real time: ~300 frames of 1 ms in 0.3 s

  page.Send(R"({"type":"pause"})");
  std::this_thread::sleep_for(milliseconds(200));
  const int paused = NewestFrame(page, page.messages().size())["index"].get<int>();
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_EQ(NewestFrame(page, page.messages().size())["index"].get<int>(), paused);

  page.Send(R"({"type":"seek","index":99999})");  // clamped to the last frame
  page.Send(R"({"type":"nonsense"})");           // ignored
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_EQ(NewestFrame(page, page.messages().size())["index"], 4999);
}

// A socket that completes the WebSocket handshake and then never reads: the absent page of a stuck browser tab.
int ConnectWithoutReading(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) return -1;
  const std::string request =
      "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";
  if (write(fd, request.data(), request.size()) != static_cast<ssize_t>(request.size())) return -1;
  return fd;
}

// The writer's Store with a reading page and a page that never reads attached: it stays a wait-free copy. The
// bound is loose for a loaded 2-core machine (a Store is ~0.1 µs; a writer that waited for a page would take a
// whole frame period, ~17 ms).
TEST(ViewServerTest, ASlowOrAbsentClientNeverBlocksTheWriter) {
  live::LatestValue<live::LiveFrame> frames;
  ViewServerOptions options = AnyFreePort();
  options.frame_rate_Hz = 1000.0;  // the most the server sends: fills the silent client's socket fastest
  ViewServer server(options, frames, TestScene());
  WebSocketClient page(server.port(), "/ws");
  ASSERT_TRUE(page.connected());
  const int silent = ConnectWithoutReading(server.port());
  ASSERT_GE(silent, 0);
  while (server.clients() < 2) std::this_thread::sleep_for(milliseconds(1));

  constexpr int kStores = 2000;
  std::vector<double> store_s;
  store_s.reserve(kStores);
  for (int n = 0; n < kStores; ++n) {
    const live::LiveFrame frame = FrameAt(static_cast<std::uint64_t>(n));
    const auto before = std::chrono::steady_clock::now();
    frames.Store(frame);
    store_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count());
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  std::sort(store_s.begin(), store_s.end());
  const double median_s = store_s[kStores / 2];
  const double p99_s = store_s[kStores * 99 / 100];
  RecordProperty("store_median_us", std::to_string(median_s * 1e6));
  RecordProperty("store_p99_us", std::to_string(p99_s * 1e6));
  RecordProperty("store_max_us", std::to_string(store_s.back() * 1e6));
  std::printf("Store with 2 clients (one silent): median %.3f us, p99 %.3f us, max %.3f us\n", median_s * 1e6,
              p99_s * 1e6, store_s.back() * 1e6);
  EXPECT_LT(median_s, 10e-6);
  EXPECT_LT(p99_s, 1e-3);
  EXPECT_GT(page.WaitFor(100, milliseconds(2000)), 100u);  // the reading page was served all along
  close(silent);
}

}  // namespace
}  // namespace nanoteleop::liveview
