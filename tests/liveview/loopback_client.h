#pragma once
// Test clients of the browser view's server over loopback, on CivetWeb's client API: an HTTP GET and a WebSocket
// client that keeps every text message it receives.

#include <civetweb.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace nanoteleop::liveview::testing {

struct HttpResponse {
  int status = 0;
  std::string body;
  std::string set_cookie;
};

// GET http://127.0.0.1:port<path>; status 0 when the connection failed.
inline HttpResponse HttpGet(int port, const std::string& path, const std::string& cookie = "") {
  char error[256] = {};
  mg_connection* connection =
      mg_download("127.0.0.1", port, 0, error, sizeof error, "GET %s HTTP/1.0\r\nHost: 127.0.0.1\r\n%s%s%s\r\n",
                  path.c_str(), cookie.empty() ? "" : "Cookie: ", cookie.c_str(), cookie.empty() ? "" : "\r\n");
  HttpResponse response;
  if (connection == nullptr) return response;
  const mg_response_info* info = mg_get_response_info(connection);
  response.status = info->status_code;
  for (int i = 0; i < info->num_headers; ++i) {
    if (std::string(info->http_headers[i].name) == "Set-Cookie") response.set_cookie = info->http_headers[i].value;
  }
  char buffer[65536];
  for (int n; (n = mg_read(connection, buffer, sizeof buffer)) > 0;) response.body.append(buffer, static_cast<std::size_t>(n));
  mg_close_connection(connection);
  return response;
}

// A WebSocket client of ws://127.0.0.1:port<path>.
class WebSocketClient {
 public:
  WebSocketClient(int port, const std::string& path) {
    char error[256] = {};
    connection_ = mg_connect_websocket_client("127.0.0.1", port, 0, error, sizeof error, path.c_str(), nullptr,
                                              &WebSocketClient::OnData, &WebSocketClient::OnClose, this);
    error_ = error;
  }
  ~WebSocketClient() {
    if (connection_ != nullptr) mg_close_connection(connection_);
  }
  WebSocketClient(const WebSocketClient&) = delete;
  WebSocketClient& operator=(const WebSocketClient&) = delete;

  bool connected() const { return connection_ != nullptr; }
  const std::string& error() const { return error_; }

  void Send(const std::string& text) {
    mg_websocket_client_write(connection_, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
  }

  // Waits up to `timeout` for at least `count` messages; returns how many there are.
  std::size_t WaitFor(std::size_t count, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    arrived_.wait_for(lock, timeout, [&] { return messages_.size() >= count || closed_; });
    return messages_.size();
  }
  std::vector<std::string> messages() {
    std::lock_guard lock(mutex_);
    return messages_;
  }

 private:
  static int OnData(mg_connection*, int opcode, char* data, std::size_t size, void* self) {
    auto* client = static_cast<WebSocketClient*>(self);
    if ((opcode & 0xf) == MG_WEBSOCKET_OPCODE_TEXT) {
      std::lock_guard lock(client->mutex_);
      client->messages_.emplace_back(data, size);
    }
    client->arrived_.notify_all();
    return 1;
  }
  static void OnClose(const mg_connection*, void* self) {
    auto* client = static_cast<WebSocketClient*>(self);
    std::lock_guard lock(client->mutex_);
    client->closed_ = true;
    client->arrived_.notify_all();
  }

  mg_connection* connection_ = nullptr;
  std::string error_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<std::string> messages_;
  bool closed_ = false;
};

}  // namespace nanoteleop::liveview::testing
