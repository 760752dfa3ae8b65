#include "liveview/view_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <civetweb.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <list>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "common/validation.h"
#include "liveview/view_messages.h"
#include "liveview/web_assets.h"

namespace nanoteleop::liveview {
namespace {

constexpr char kTokenCookie[] = "nanoteleop_token";
constexpr unsigned kWebSocketFeature = 16;  // mg_check_feature: WebSocket support compiled in (civetweb.h)

bool IsLoopback(const std::string& address) {
  in_addr parsed{};
  if (inet_pton(AF_INET, address.c_str(), &parsed) != 1) return false;
  return (ntohl(parsed.s_addr) >> 24) == 127u;
}

std::string RandomToken() {
  std::ifstream in("/dev/urandom", std::ios::binary);
  unsigned char bytes[16] = {};
  if (!in.read(reinterpret_cast<char*>(bytes), sizeof bytes)) {
    throw common::IoError("/dev/urandom: cannot read the browser view's access token");
  }
  std::string token;
  char hex[3];
  for (unsigned char byte : bytes) {
    std::snprintf(hex, sizeof hex, "%02x", byte);
    token += hex;
  }
  return token;
}

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw common::IoError(path + ": cannot open (the browser view serves three.js from Debian's libjs-three)");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Constant-time comparison, so a wrong token's timing tells nothing of the right one.
bool SameToken(std::string_view given, const std::string& token) {
  if (given.size() != token.size()) return false;
  unsigned char difference = 0;
  for (std::size_t i = 0; i < token.size(); ++i) difference |= static_cast<unsigned char>(given[i] ^ token[i]);
  return difference == 0;
}

// A plain-text error response. Written here rather than with mg_send_http_error, which crashed CivetWeb 1.15 on a
// keep-alive request from Chromium (a favicon's 404).
int SendText(mg_connection* connection, int status, const char* reason, const std::string& text) {
  mg_printf(connection,
            "HTTP/1.1 %d %s\r\nContent-Type: text/plain; charset=utf-8\r\nContent-Length: %zu\r\n"
            "Cache-Control: no-store\r\nConnection: close\r\n\r\n",
            status, reason, text.size());
  mg_write(connection, text.data(), text.size());
  return status;
}

}  // namespace

void ViewServerOptions::ValidateOrThrow() const {
  const common::Validator v("ViewServerOptions");
  v.InClosedRange("port", port, "", 0, 65535);
  v.InClosedRange("frame_rate_Hz", frame_rate_Hz, "Hz", 1.0, 1000.0);
  in_addr parsed{};
  if (inet_pton(AF_INET, bind_address.c_str(), &parsed) != 1) {
    throw common::ValidationError("ViewServerOptions.bind_address (\"" + bind_address +
                                  "\") must be an IPv4 address such as 127.0.0.1 or 0.0.0.0");
  }
}

// One WebSocket client: its own sender thread, so a slow page slows only itself.
struct Client {
  mg_connection* connection = nullptr;
  std::thread sender;
  std::mutex mutex;  // guards the cursor and `stop`
  std::condition_variable wake;
  bool stop = false;
  // Scrub cursor.
  std::size_t index = 0;
  bool playing = false;
  double play_time_s = 0.0;
};

struct ViewServer::Impl {
  ViewServerOptions options;
  const live::LatestValue<live::LiveFrame>* live_frames = nullptr;
  RecordedFrames recorded;
  SceneDescription scene;
  BrowserDriver* hand = nullptr;
  std::string token;
  std::string url;
  int port = 0;
  std::string three_js;
  std::string hello;
  mg_context* context = nullptr;
  mutable std::mutex clients_mutex;
  std::list<Client> clients;
  std::atomic<std::uint64_t> frames_sent{0};

  bool scrub() const { return live_frames == nullptr; }

  void Start();
  void Stop();
  bool Authorised(const mg_connection* connection) const;
  int HandleHttp(mg_connection* connection);
  void SendLoop(Client& client);
  void OnMessage(mg_connection* connection, std::string_view text);
  Client* Find(const mg_connection* connection);
};

bool ViewServer::Impl::Authorised(const mg_connection* connection) const {
  if (token.empty()) return true;
  const mg_request_info* request = mg_get_request_info(connection);
  char given[128] = {};
  if (request->query_string != nullptr &&
      mg_get_var(request->query_string, std::strlen(request->query_string), "token", given, sizeof given) > 0 &&
      SameToken(given, token)) {
    return true;
  }
  const char* cookie = mg_get_header(connection, "Cookie");
  return cookie != nullptr && mg_get_cookie(cookie, kTokenCookie, given, sizeof given) > 0 && SameToken(given, token);
}

int ViewServer::Impl::HandleHttp(mg_connection* connection) {
  if (!Authorised(connection)) {
    return SendText(connection, 403, "Forbidden", "nanoteleop view: this address needs the token of the printed URL\n");
  }
  const mg_request_info* request = mg_get_request_info(connection);
  const std::string_view path = request->local_uri != nullptr ? request->local_uri : "/";
  std::string_view body;
  std::string_view type;
  if (path == "/three/three.min.js") {
    body = three_js;
    type = "text/javascript; charset=utf-8";
  } else if (const std::optional<WebAsset> asset = FindWebAsset(path)) {
    body = asset->body;
    type = asset->content_type;
  } else {
    return SendText(connection, 404, "Not Found", "nanoteleop view: no such page: " + std::string(path) + "\n");
  }
  const std::string cookie =
      token.empty() ? "" : std::string("Set-Cookie: ") + kTokenCookie + "=" + token + "; SameSite=Strict; HttpOnly\r\n";
  mg_printf(connection,
            "HTTP/1.1 200 OK\r\nContent-Type: %.*s\r\nContent-Length: %zu\r\nCache-Control: no-store\r\n%s"
            "Connection: close\r\n\r\n",
            static_cast<int>(type.size()), type.data(), body.size(), cookie.c_str());
  if (std::strcmp(request->request_method, "HEAD") != 0) mg_write(connection, body.data(), body.size());
  return 200;
}

Client* ViewServer::Impl::Find(const mg_connection* connection) {
  for (Client& client : clients) {
    if (client.connection == connection) return &client;
  }
  return nullptr;
}

void ViewServer::Impl::SendLoop(Client& client) {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options.frame_rate_Hz));
  mg_websocket_write(client.connection, MG_WEBSOCKET_OPCODE_TEXT, hello.data(), hello.size());
  std::uint64_t last_version = ~std::uint64_t{0};
  auto next = Clock::now();
  auto last = next;
  for (;;) {
    live::LiveFrame frame;
    std::int64_t index = -1;
    bool playing = false;
    {
      std::unique_lock lock(client.mutex);
      if (client.wake.wait_until(lock, next, [&] { return client.stop; })) return;
      const auto now = Clock::now();
      if (scrub()) {
        const std::vector<live::LiveFrame>& frames = recorded.frames;
        if (client.playing) {
          client.play_time_s += std::chrono::duration<double>(now - last).count();
          const auto after = std::upper_bound(frames.begin(), frames.end(), client.play_time_s,
                                              [](double t, const live::LiveFrame& f) { return t < f.sample.time_s; });
          client.index = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, after - frames.begin() - 1));
          if (client.index + 1 >= frames.size()) client.playing = false;
        }
        frame = frames[client.index];
        index = static_cast<std::int64_t>(client.index);
        playing = client.playing;
      }
      last = now;
    }
    next += period;
    if (next < Clock::now()) next = Clock::now() + period;  // a stalled write does not make the next ones burst
    if (!scrub()) {
      std::uint64_t version = 0;
      frame = live_frames->Load(&version);
      if (version == last_version) continue;  // nothing new since the last frame sent
      last_version = version;
    }
    const std::string message = FrameMessage(frame, index, playing);
    if (mg_websocket_write(client.connection, MG_WEBSOCKET_OPCODE_TEXT, message.data(), message.size()) <= 0) return;
    frames_sent.fetch_add(1, std::memory_order_relaxed);
  }
}

void ViewServer::Impl::OnMessage(mg_connection* connection, std::string_view text) {
  PageMessage message;
  if (!ParsePageMessage(text, message)) return;
  if (message.kind == PageMessage::Kind::kHand) {
    if (hand != nullptr) hand->Submit(message.p_M, message.buttons);
    return;
  }
  if (!scrub()) return;
  std::lock_guard clients_lock(clients_mutex);
  Client* client = Find(connection);
  if (client == nullptr) return;
  std::lock_guard lock(client->mutex);
  const std::vector<live::LiveFrame>& frames = recorded.frames;
  switch (message.kind) {
    case PageMessage::Kind::kSeek:
      client->index = static_cast<std::size_t>(
          std::clamp<std::int64_t>(message.index, 0, static_cast<std::int64_t>(frames.size()) - 1));
      client->play_time_s = frames[client->index].sample.time_s;
      break;
    case PageMessage::Kind::kPlay:
      if (client->index + 1 >= frames.size()) client->index = 0;  // play at the end starts again
      client->play_time_s = frames[client->index].sample.time_s;
      client->playing = true;
      break;
    case PageMessage::Kind::kPause: client->playing = false; break;
    case PageMessage::Kind::kHand: break;
  }
}

void ViewServer::Impl::Start() {
  options.ValidateOrThrow();
  if (scrub() && recorded.frames.empty()) {
    throw common::ValidationError("RecordedFrames.frames (0 frames) must not be empty: nothing to scrub");
  }
  if (mg_check_feature(kWebSocketFeature) == 0) {
    throw common::Error("the CivetWeb library has no WebSocket support; the browser view needs it");
  }
  three_js = ReadWholeFile(std::string(ThreeJsDirectory()) + "/three.min.js");
  if (!IsLoopback(options.bind_address)) token = RandomToken();
  hello = HelloMessage(scene, scrub() ? &recorded : nullptr, hand, options.frame_rate_Hz);

  mg_init_library(0);
  const std::string ports = options.bind_address + ":" + std::to_string(options.port);
  const char* config[] = {"listening_ports", ports.c_str(), "num_threads", "16", "enable_directory_listing", "no",
                          // A page may stay open for hours without sending anything.
                          "websocket_timeout_ms", "86400000", nullptr};
  mg_callbacks callbacks{};
  callbacks.log_message = [](const mg_connection*, const char*) { return 1; };  // errors are reported by us
  mg_init_data init{};
  init.callbacks = &callbacks;
  init.user_data = this;
  init.configuration_options = config;
  char error_text[256] = {};
  mg_error_data error{};
  error.text = error_text;
  error.text_buffer_size = sizeof error_text;
  context = mg_start2(&init, &error);
  if (context == nullptr) {
    mg_exit_library();
    throw common::IoError("browser view: cannot listen on " + ports + ": " +
                          (error_text[0] != '\0' ? std::string(error_text) : std::string("CivetWeb refused it")));
  }
  mg_set_request_handler(
      context, "/",
      [](mg_connection* connection, void* self) { return static_cast<Impl*>(self)->HandleHttp(connection); }, this);
  mg_set_websocket_handler(
      context, "/ws",
      [](const mg_connection* connection, void* self) -> int {
        // Nonzero refuses the upgrade.
        return static_cast<Impl*>(self)->Authorised(connection) ? 0 : 1;
      },
      [](mg_connection* connection, void* data) {
        Impl* self = static_cast<Impl*>(data);
        std::lock_guard lock(self->clients_mutex);
        Client& client = self->clients.emplace_back();
        client.connection = connection;
        client.sender = std::thread([self, &client] { self->SendLoop(client); });
      },
      [](mg_connection* connection, int opcode, char* data, std::size_t size, void* self) -> int {
        if ((opcode & 0xf) == MG_WEBSOCKET_OPCODE_TEXT) {
          static_cast<Impl*>(self)->OnMessage(connection, std::string_view(data, size));
        }
        return (opcode & 0xf) == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE ? 0 : 1;
      },
      [](const mg_connection* connection, void* data) {
        Impl* self = static_cast<Impl*>(data);
        std::thread sender;
        {
          std::lock_guard lock(self->clients_mutex);
          Client* client = self->Find(connection);
          if (client == nullptr) return;
          {
            std::lock_guard client_lock(client->mutex);
            client->stop = true;
          }
          client->wake.notify_all();
          sender = std::move(client->sender);
        }
        if (sender.joinable()) sender.join();
        std::lock_guard lock(self->clients_mutex);
        self->clients.remove_if([&](const Client& c) { return c.connection == connection; });
      },
      this);
  mg_server_port listening[4] = {};
  const int count = mg_get_server_ports(context, 4, listening);
  port = count > 0 ? listening[0].port : options.port;
  url = "http://" + options.bind_address + ":" + std::to_string(port) + "/" + (token.empty() ? "" : "?token=" + token);
}

void ViewServer::Impl::Stop() {
  if (context == nullptr) return;
  // CivetWeb's listening thread sees the stop request only when its poll returns, after up to 2 s without a
  // connection: a connection to our own port wakes it, so the program ends at once.
  std::atomic<bool> stopped{false};
  std::thread waker([&] {
    const std::string address = options.bind_address == "0.0.0.0" ? "127.0.0.1" : options.bind_address;
    for (int attempt = 0; attempt < 40 && !stopped.load(); ++attempt) {
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
      const int fd = socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in peer{};
      peer.sin_family = AF_INET;
      peer.sin_port = htons(static_cast<std::uint16_t>(port));
      inet_pton(AF_INET, address.c_str(), &peer.sin_addr);
      connect(fd, reinterpret_cast<const sockaddr*>(&peer), sizeof peer);
      close(fd);
    }
  });
  mg_stop(context);  // closes every connection: each close handler joins its sender
  stopped = true;
  waker.join();
  context = nullptr;
  mg_exit_library();
}

ViewServer::ViewServer(const ViewServerOptions& options, const live::LatestValue<live::LiveFrame>& frames,
                       SceneDescription scene, BrowserDriver* hand)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->live_frames = &frames;
  impl_->scene = std::move(scene);
  impl_->hand = hand;
  impl_->Start();
}

ViewServer::ViewServer(const ViewServerOptions& options, RecordedFrames recorded, SceneDescription scene)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->recorded = std::move(recorded);
  impl_->scene = std::move(scene);
  impl_->Start();
}

ViewServer::~ViewServer() { impl_->Stop(); }

const std::string& ViewServer::url() const { return impl_->url; }
int ViewServer::port() const { return impl_->port; }
const std::string& ViewServer::token() const { return impl_->token; }
std::size_t ViewServer::clients() const {
  std::lock_guard lock(impl_->clients_mutex);
  return impl_->clients.size();
}
std::uint64_t ViewServer::frames_sent() const { return impl_->frames_sent.load(std::memory_order_relaxed); }

}  // namespace nanoteleop::liveview
