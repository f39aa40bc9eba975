// The HTTP + WebSocket server of `hdrive dashboard` (Boost.Beast, one I/O thread of its own).
// It knows nothing of DDS: the dashboard posts work onto its thread and broadcasts messages.
// Every WebSocket client has a bounded send queue: a client that reads too slowly (or not at all)
// has messages dropped and counted for itself alone; nobody else waits for it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hdrive::tool {

struct DashboardServerOptions {
  std::string address = "127.0.0.1";
  unsigned short port = 8080;      ///< 0: any free port (see DashboardServer::port())
  std::string token;               ///< non-empty: every request and WebSocket must carry it
  std::string web_dir;             ///< index.html, dashboard.js, dashboard.css, node_modules/uplot
  std::size_t client_queue = 256;  ///< messages queued per client before new ones are dropped
  int client_sndbuf = 0;           ///< >0: SO_SNDBUF of each WebSocket (bytes; 0: the system's)
};

/// What a WebSocket speaks, chosen in its upgrade (Sec-WebSocket-Protocol).
enum class WsProtocol { dashboard, foxglove };
/// The Foxglove subprotocols served, in order of preference.
inline constexpr const char* kFoxgloveSubprotocols[] = {"foxglove.sdk.v1", "foxglove.websocket.v1"};

struct DashboardClientStats {
  std::uint64_t id = 0;
  std::string peer;
  WsProtocol protocol = WsProtocol::dashboard;
  std::size_t queued = 0;
  std::uint64_t sent = 0, dropped = 0;
};

struct Frame {
  std::string bytes;
  bool binary = false;
};
using Message = std::shared_ptr<const Frame>;
[[nodiscard]] inline Message text_frame(std::string s) { return std::make_shared<const Frame>(Frame{std::move(s), false}); }
[[nodiscard]] inline Message binary_frame(std::string s) { return std::make_shared<const Frame>(Frame{std::move(s), true}); }

class DashboardServer {
 public:
  struct Handlers {
    /// Messages a new client gets first (on the I/O thread).
    std::function<std::vector<Message>(std::uint64_t id, WsProtocol protocol)> on_connect;
    /// A text frame from client `id` (on the I/O thread).
    std::function<void(std::uint64_t id, WsProtocol protocol, const std::string& text)> on_message;
    /// Client `id` is gone (on the I/O thread).
    std::function<void(std::uint64_t id)> on_close;
  };
  /// Binds (throws std::runtime_error when it cannot); serves once start() is called.
  DashboardServer(DashboardServerOptions options, Handlers handlers);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  [[nodiscard]] unsigned short port() const;
  void start();
  void stop();
  /// Runs f on the I/O thread (any thread may call this).
  void post(std::function<void()> f);
  // The rest: I/O thread only.
  /// To every client speaking `protocol`.
  void broadcast(const Message& m, WsProtocol protocol = WsProtocol::dashboard);
  void send_to(std::uint64_t id, const Message& m);
  [[nodiscard]] std::vector<DashboardClientStats> clients() const;

  struct Impl;  // opaque: Beast stays in dashboard_server.cpp

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace hdrive::tool
