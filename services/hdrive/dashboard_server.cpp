#include "dashboard_server.h"

#include <utility>  // before Boost 1.74's asio, whose awaitable.hpp uses std::exchange unincluded

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace hdrive::tool {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

namespace {

// What the server serves: a fixed table, so no request path ever reaches the file system.
struct StaticFile {
  const char* path;
  const char* file;  // under web_dir
  const char* type;
};
constexpr StaticFile kFiles[] = {
    {"/", "index.html", "text/html; charset=utf-8"},
    {"/index.html", "index.html", "text/html; charset=utf-8"},
    {"/dashboard.js", "dashboard.js", "text/javascript; charset=utf-8"},
    {"/dashboard.css", "dashboard.css", "text/css; charset=utf-8"},
    {"/vendor/uPlot.iife.min.js", "node_modules/uplot/dist/uPlot.iife.min.js", "text/javascript; charset=utf-8"},
    {"/vendor/uPlot.min.css", "node_modules/uplot/dist/uPlot.min.css", "text/css; charset=utf-8"},
};

std::string query_value(std::string_view target, std::string_view key) {
  const auto q = target.find('?');
  if (q == std::string_view::npos) return {};
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    const auto eq = pair.find('=');
    if (eq != std::string_view::npos && pair.substr(0, eq) == key) return std::string(pair.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    rest = rest.substr(amp + 1);
  }
  return {};
}

std::string cookie_value(std::string_view cookies, std::string_view key) {
  while (!cookies.empty()) {
    const auto semi = cookies.find(';');
    std::string_view c = cookies.substr(0, semi);
    while (!c.empty() && c.front() == ' ') c.remove_prefix(1);
    if (c.substr(0, key.size()) == key && c.size() > key.size() && c[key.size()] == '=') {
      return std::string(c.substr(key.size() + 1));
    }
    if (semi == std::string_view::npos) break;
    cookies = cookies.substr(semi + 1);
  }
  return {};
}

// Same time whatever the first differing byte (the token is a shared secret).
bool same_secret(const std::string& a, const std::string& b) {
  unsigned diff = a.size() == b.size() ? 0u : 1u;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i]) ^ static_cast<unsigned char>(b[i % (b.size() + 1)]);
  return diff == 0;
}

}  // namespace

class WsSession;

struct DashboardServer::Impl : std::enable_shared_from_this<DashboardServer::Impl> {
  DashboardServerOptions options;
  Handlers handlers;
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  std::map<std::uint64_t, std::shared_ptr<WsSession>> sessions;
  std::uint64_t next_id = 1;

  enum class Auth { ok, query, refused };
  /// ok: cookie or header carried the token (or none is needed); query: only the URL did.
  Auth authorize(const Request& req) const {
    if (options.token.empty()) return Auth::ok;
    const auto cookie = req.find(http::field::cookie);
    if (cookie != req.end() && same_secret(cookie_value(cookie->value(), "hdrive_token"), options.token)) return Auth::ok;
    const auto bearer = req.find(http::field::authorization);
    if (bearer != req.end() && same_secret(std::string(bearer->value()), "Bearer " + options.token)) return Auth::ok;
    if (same_secret(query_value(req.target(), "token"), options.token)) return Auth::query;
    return Auth::refused;
  }

  Response respond(const Request& req) const {
    Response res{http::status::ok, req.version()};
    res.set(http::field::server, "hdrive dashboard");
    res.set(http::field::cache_control, "no-store");
    res.keep_alive(req.keep_alive());
    const Auth auth = authorize(req);
    const std::string_view target = req.target();
    const std::string path(target.substr(0, target.find('?')));
    auto finish = [&](http::status s, std::string body, const char* type) {
      res.result(s);
      res.set(http::field::content_type, type);
      res.body() = std::move(body);
      res.prepare_payload();
      if (req.method() == http::verb::head) res.body().clear();
      return res;
    };
    if (auth == Auth::refused) return finish(http::status::unauthorized, "token required (?token=T)\n", "text/plain");
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      return finish(http::status::method_not_allowed, "GET only\n", "text/plain");
    }
    if (auth == Auth::query) {
      // The page's own requests (scripts, the WebSocket) then carry the token as a cookie.
      res.set(http::field::set_cookie, "hdrive_token=" + options.token + "; Path=/; HttpOnly; SameSite=Strict");
    }
    if (path == "/stats") {
      nlohmann::json clients = nlohmann::json::array();
      for (const auto& c : stats()) {
        clients.push_back({{"id", c.id}, {"peer", c.peer}, {"protocol", c.protocol == WsProtocol::foxglove ? "foxglove" : "dashboard"},
                           {"queued", c.queued}, {"sent", c.sent}, {"dropped", c.dropped}});
      }
      return finish(http::status::ok, nlohmann::json{{"clients", clients}}.dump() + "\n", "application/json");
    }
    for (const auto& f : kFiles) {
      if (path != f.path) continue;
      std::ifstream in(options.web_dir + "/" + f.file, std::ios::binary);
      if (!in) return finish(http::status::not_found, std::string(f.file) + " missing under " + options.web_dir + " (scripts/setup installs it)\n", "text/plain");
      std::ostringstream body;
      body << in.rdbuf();
      return finish(http::status::ok, body.str(), f.type);
    }
    return finish(http::status::not_found, "not found\n", "text/plain");
  }

  std::vector<DashboardClientStats> stats() const;
  void add(const std::shared_ptr<WsSession>& s);
  void remove(std::uint64_t id) {
    if (sessions.erase(id) > 0 && handlers.on_close) handlers.on_close(id);
  }

  void accept() {
    acceptor.async_accept([self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
      if (ec) return;  // stopped
      self->serve(std::move(socket));
      self->accept();
    });
  }
  void serve(tcp::socket socket);
};

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, DashboardServer::Impl& server) : ws_(std::move(socket)), server_(server) {
    boost::system::error_code ec;
    const auto ep = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
    if (!ec) peer_ = ep.address().to_string() + ":" + std::to_string(ep.port());
  }

  void run(Request req) {
    beast::get_lowest_layer(ws_).expires_never();
    beast::get_lowest_layer(ws_).socket().set_option(tcp::no_delay(true));
    if (server_.options.client_sndbuf > 0) {
      boost::system::error_code ignored;  // a hint to the kernel; the queue bounds the rest
      beast::get_lowest_layer(ws_).socket().set_option(net::socket_base::send_buffer_size(server_.options.client_sndbuf), ignored);
    }
    subprotocol_ = chosen_subprotocol(req);
    if (!subprotocol_.empty()) protocol_ = WsProtocol::foxglove;
    // A page sends nothing unless a command: ping it at half the idle time (browsers answer),
    // and close a peer that has answered nothing for 300 s.
    auto timeout = websocket::stream_base::timeout::suggested(beast::role_type::server);
    timeout.keep_alive_pings = true;
    ws_.set_option(timeout);
    ws_.auto_fragment(false);  // one frame per message
    ws_.set_option(websocket::stream_base::decorator([sub = subprotocol_](websocket::response_type& res) {
      res.set(http::field::server, "hdrive dashboard");
      if (!sub.empty()) res.set(http::field::sec_websocket_protocol, sub);
    }));
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->server_.add(self);
    });
  }

  /// The Foxglove subprotocol the client offered that we prefer; "" for the dashboard's own.
  static std::string chosen_subprotocol(const Request& req) {
    const auto offered = req.find(http::field::sec_websocket_protocol);
    if (offered == req.end()) return {};
    std::vector<std::string> tokens;
    std::string_view list = offered->value();
    while (!list.empty()) {
      const auto comma = list.find(',');
      std::string_view t = list.substr(0, comma);
      while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
      while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
      tokens.emplace_back(t);
      if (comma == std::string_view::npos) break;
      list = list.substr(comma + 1);
    }
    for (const char* mine : kFoxgloveSubprotocols) {
      for (const auto& t : tokens) {
        if (t == mine) return t;
      }
    }
    return {};
  }

  [[nodiscard]] WsProtocol protocol() const { return protocol_; }

  void start(std::uint64_t id, const std::vector<Message>& first) {
    id_ = id;
    for (const auto& m : first) send(m);
    read();
  }

  void send(const Message& m) {
    if (closed_) return;
    if (queue_.size() >= server_.options.client_queue) {
      ++dropped_;
      return;
    }
    queue_.push_back(m);
    if (queue_.size() == 1) write();
  }

  [[nodiscard]] DashboardClientStats stats() const { return {id_, peer_, protocol_, queue_.size(), sent_, dropped_}; }

 private:
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec || self->closed_) return self->close();
      const std::string text = beast::buffers_to_string(self->buffer_.data());
      self->buffer_.consume(self->buffer_.size());
      if (self->ws_.got_text() && self->server_.handlers.on_message) {
        self->server_.handlers.on_message(self->id_, self->protocol_, text);
      }
      self->read();
    });
  }
  void write() {
    const Message m = queue_.front();  // kept alive by the handler even if close() clears the queue
    ws_.binary(m->binary);
    ws_.async_write(net::buffer(m->bytes), [self = shared_from_this(), m](beast::error_code ec, std::size_t) {
      if (self->closed_) return;
      if (ec) return self->close();
      ++self->sent_;
      self->queue_.pop_front();
      if (!self->queue_.empty()) self->write();
    });
  }
  void close() {
    closed_ = true;
    queue_.clear();
    server_.remove(id_);
  }

  websocket::stream<beast::tcp_stream> ws_;
  DashboardServer::Impl& server_;
  beast::flat_buffer buffer_;
  std::deque<Message> queue_;
  std::string peer_, subprotocol_;
  WsProtocol protocol_ = WsProtocol::dashboard;
  std::uint64_t id_ = 0, sent_ = 0, dropped_ = 0;
  bool closed_ = false;
};

std::vector<DashboardClientStats> DashboardServer::Impl::stats() const {
  std::vector<DashboardClientStats> out;
  for (const auto& [id, s] : sessions) out.push_back(s->stats());
  return out;
}

void DashboardServer::Impl::add(const std::shared_ptr<WsSession>& s) {
  const std::uint64_t id = next_id++;
  sessions[id] = s;
  s->start(id, handlers.on_connect ? handlers.on_connect(id, s->protocol()) : std::vector<Message>{});
}

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, DashboardServer::Impl& server) : stream_(std::move(socket)), server_(server) {}
  void read() {
    req_ = {};
    stream_.expires_after(std::chrono::seconds(60));
    http::async_read(stream_, buffer_, req_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;  // closed, timed out or malformed: drop the connection
      self->handle();
    });
  }

 private:
  void handle() {
    const std::string_view target = req_.target();
    // The page's WebSocket is /ws; Foxglove and Lichtblick connect to the URL given (/ or /ws).
    const std::string_view path = target.substr(0, target.find('?'));
    if (websocket::is_upgrade(req_) && (path == "/ws" || path == "/") &&
        server_.authorize(req_) != DashboardServer::Impl::Auth::refused) {
      std::make_shared<WsSession>(stream_.release_socket(), server_)->run(std::move(req_));
      return;
    }
    auto res = std::make_shared<Response>(server_.respond(req_));
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      if (ec) return;
      if (res->need_eof()) {
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
        return;
      }
      self->read();
    });
  }

  beast::tcp_stream stream_;
  DashboardServer::Impl& server_;
  beast::flat_buffer buffer_;
  Request req_;
};

void DashboardServer::Impl::serve(tcp::socket socket) { std::make_shared<HttpSession>(std::move(socket), *this)->read(); }

DashboardServer::DashboardServer(DashboardServerOptions options, Handlers handlers) : impl_(std::make_shared<Impl>()) {
  impl_->options = std::move(options);
  impl_->handlers = std::move(handlers);
  boost::system::error_code ec;
  const auto address = impl_->options.address == "localhost" ? net::ip::make_address("127.0.0.1")
                                                               : net::ip::make_address(impl_->options.address, ec);
  if (ec) throw std::runtime_error("bad --bind address '" + impl_->options.address + "'");
  const tcp::endpoint ep(address, impl_->options.port);
  auto& a = impl_->acceptor;
  a.open(ep.protocol(), ec);
  if (!ec) a.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) a.bind(ep, ec);
  if (!ec) a.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error("cannot listen on " + impl_->options.address + ":" + std::to_string(impl_->options.port) + ": " +
                             ec.message());
  }
}

DashboardServer::~DashboardServer() { stop(); }

unsigned short DashboardServer::port() const { return impl_->acceptor.local_endpoint().port(); }

void DashboardServer::start() {
  impl_->accept();
  impl_->thread = std::thread([impl = impl_] { impl->ioc.run(); });
}

void DashboardServer::stop() {
  if (!impl_->thread.joinable()) return;
  impl_->ioc.stop();
  impl_->thread.join();
  impl_->sessions.clear();
}

void DashboardServer::post(std::function<void()> f) { net::post(impl_->ioc, std::move(f)); }

void DashboardServer::broadcast(const Message& m, WsProtocol protocol) {
  // Copy: a failed send may remove a session from the map.
  const auto sessions = impl_->sessions;
  for (const auto& [id, s] : sessions) {
    if (s->protocol() == protocol) s->send(m);
  }
}

void DashboardServer::send_to(std::uint64_t id, const Message& m) {
  if (const auto it = impl_->sessions.find(id); it != impl_->sessions.end()) it->second->send(m);
}

std::vector<DashboardClientStats> DashboardServer::clients() const { return impl_->stats(); }

}  // namespace hdrive::tool
