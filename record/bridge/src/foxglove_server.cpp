#include "foxglove_server.hpp"

#include <array>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdio>
#include <deque>
#include <future>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string_view>
#include <thread>
#include <unordered_map>

namespace kairos::bridge {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using Json = nlohmann::json;
using beast::error_code;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::uint8_t kOpMessageData = 0x01;
constexpr auto kHttpTimeout = std::chrono::seconds(10);       // the upgrade request must arrive within this
constexpr auto kHandshakeTimeout = std::chrono::seconds(10);  // WebSocket handshake and close
constexpr auto kIdleTimeout = std::chrono::seconds(30);       // pinged at half of it, dropped when silent
constexpr auto kStopTimeout = std::chrono::seconds(3);
constexpr std::size_t kMaxClientMessage = 1u << 20;           // a longer client message closes the connection

enum StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

// True when the comma-separated Sec-WebSocket-Protocol list offers ours.
bool offers_subprotocol(std::string_view list) {
  while (!list.empty()) {
    const auto comma = list.find(',');
    std::string_view tok = list.substr(0, comma);
    while (!tok.empty() && (tok.front() == ' ' || tok.front() == '\t')) tok.remove_prefix(1);
    while (!tok.empty() && (tok.back() == ' ' || tok.back() == '\t')) tok.remove_suffix(1);
    if (tok == kSubprotocol) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

Json channel_json(ChannelId id, const ChannelInfo& c) {
  return Json{{"id", id},
              {"topic", c.topic},
              {"encoding", c.encoding},
              {"schemaName", c.schema_name},
              {"schema", c.schema},
              {"schemaEncoding", c.schema_encoding}};
}

std::string status_json(StatusLevel level, const std::string& message) {
  // The message may quote client input: invalid UTF-8 is replaced, not thrown.
  return Json{{"op", "status"}, {"level", level}, {"message", message}}.dump(-1, ' ', false, Json::error_handler_t::replace);
}

class Session;

}  // namespace

struct FoxgloveServer::Impl {
  explicit Impl(ServerOptions o) : opt(std::move(o)) {}
  void accept();
  void remove(std::uint64_t id) { sessions.erase(id); }
  std::string advertise_json(ChannelId first) const;  // channels[first-1 ..]

  ServerOptions opt;
  std::string session_id;
  std::uint16_t port = 0;  // the bound one
  std::atomic<ChannelId> next_channel{1};
  std::atomic<std::size_t> n_clients{0};
  std::atomic<std::uint64_t> n_sent{0}, n_dropped{0};
  // I/O thread only:
  std::vector<ChannelInfo> channels;  // id = index + 1
  std::map<std::uint64_t, std::weak_ptr<Session>> sessions;
  std::uint64_t next_session = 0;
  // Declared after the state its handlers touch, so they are destroyed first.
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  std::future<void> done;
  std::once_flag stopped;
};

namespace {

// One client: the HTTP upgrade, then the WebSocket read loop and a write
// queue (one async_write in flight). Lives while an operation holds it.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket s, FoxgloveServer::Impl& srv, std::uint64_t id) : ws_(std::move(s)), srv_(srv), id_(id) {}

  void start() {
    beast::get_lowest_layer(ws_).expires_after(kHttpTimeout);
    http::async_read(ws_.next_layer(), buf_, req_,
                     [self = shared_from_this()](error_code ec, std::size_t) { self->on_request(ec); });
  }

  // A newly added channel (I/O thread).
  void advertise(const std::string& json) {
    if (open_) send_text(json);
  }

  void deliver(const Outgoing& m) {
    if (!open_) return;
    const auto it = by_channel_.find(m.channel);
    if (it == by_channel_.end()) return;
    if (queued_bytes_ > srv_.opt.client_queue_bytes) {
      srv_.n_dropped.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    Out o;
    o.text = false;
    o.head.resize(13);
    o.head[0] = static_cast<char>(kOpMessageData);
    for (int i = 0; i < 4; ++i) o.head[1 + i] = static_cast<char>((it->second >> (8 * i)) & 0xff);
    for (int i = 0; i < 8; ++i) o.head[5 + i] = static_cast<char>((m.log_ns >> (8 * i)) & 0xff);
    o.payload = m.payload;
    enqueue(std::move(o));
    srv_.n_sent.fetch_add(1, std::memory_order_relaxed);
  }

  void go_away() {
    if (!open_) {
      beast::get_lowest_layer(ws_).close();
      return;
    }
    open_ = false;
    closing_ = true;
    if (!writing_) start_close();
  }

 private:
  struct Out {
    bool text = true;
    std::string head;  // the whole text message, or the Message Data header
    std::shared_ptr<const std::vector<std::uint8_t>> payload;
    std::size_t size() const { return head.size() + (payload ? payload->size() : 0); }
  };

  void on_request(error_code ec) {
    if (ec) return finish();
    const auto offered = req_[http::field::sec_websocket_protocol];
    if (!websocket::is_upgrade(req_) || !offers_subprotocol(std::string_view(offered.data(), offered.size()))) {
      auto res = std::make_shared<http::response<http::string_body>>(http::status::bad_request, req_.version());
      res->set(http::field::server, srv_.opt.name);
      res->set(http::field::content_type, "text/plain");
      res->body() = srv_.opt.name + ": a Foxglove WebSocket server; connect with subprotocol " +
                    std::string(kSubprotocol) + " (Foxglove: Open connection, Foxglove WebSocket)\n";
      res->prepare_payload();
      res->keep_alive(false);
      http::async_write(ws_.next_layer(), *res, [self = shared_from_this(), res](error_code, std::size_t) {
        beast::get_lowest_layer(self->ws_).close();
        self->finish();
      });
      return;
    }
    beast::get_lowest_layer(ws_).expires_never();
    websocket::stream_base::timeout t{};
    t.handshake_timeout = kHandshakeTimeout;
    t.idle_timeout = kIdleTimeout;
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.read_message_max(kMaxClientMessage);
    ws_.set_option(websocket::stream_base::decorator([name = srv_.opt.name](websocket::response_type& res) {
      res.set(http::field::server, name);
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
    }));
    ws_.async_accept(req_, [self = shared_from_this()](error_code e) { self->on_accept(e); });
  }

  void on_accept(error_code ec) {
    if (ec) return finish();
    open_ = true;
    srv_.n_clients.fetch_add(1);
    counted_ = true;
    send_text(Json{{"op", "serverInfo"},
                   {"name", srv_.opt.name},
                   {"capabilities", Json::array()},
                   {"supportedEncodings", Json::array()},
                   {"metadata", Json::object()},
                   {"sessionId", srv_.session_id}}.dump());
    send_text(srv_.advertise_json(1));  // at least one Advertise, even with no channel yet
    read();
  }

  void read() {
    ws_.async_read(rbuf_, [self = shared_from_this()](error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(error_code ec) {
    if (ec) return finish();
    if (!ws_.got_text()) {
      send_text(status_json(kError, "binary client messages need the clientPublish or services capability, "
                                    "which this server does not offer"));
    } else {
      handle(beast::buffers_to_string(rbuf_.data()));
    }
    rbuf_.consume(rbuf_.size());
    read();
  }

  void handle(const std::string& text) {
    const Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) {
      send_text(status_json(kError, "not a JSON object with a string \"op\": " + text.substr(0, 200)));
      return;
    }
    const std::string op = j["op"];
    try {
      if (op == "subscribe") {
        for (const Json& s : j.at("subscriptions")) subscribe(s.at("id").get<std::uint32_t>(), s.at("channelId").get<ChannelId>());
      } else if (op == "unsubscribe") {
        for (const Json& s : j.at("subscriptionIds")) unsubscribe(s.get<std::uint32_t>());
      } else {
        send_text(status_json(kError, "operation \"" + op + "\" is not supported by " + srv_.opt.name));
      }
    } catch (const Json::exception& e) {
      send_text(status_json(kError, "malformed " + op + " message: " + e.what()));
    }
  }

  void subscribe(std::uint32_t sub, ChannelId ch) {
    if (ch == 0 || ch > srv_.channels.size())
      return send_text(status_json(kWarning, "subscribe: no channel " + std::to_string(ch)));
    if (by_sub_.count(sub))
      return send_text(status_json(kError, "subscribe: subscription id " + std::to_string(sub) + " is in use"));
    if (by_channel_.count(ch))
      return send_text(status_json(kWarning, "subscribe: channel " + std::to_string(ch) + " is already subscribed"));
    by_sub_[sub] = ch;
    by_channel_[ch] = sub;
  }

  void unsubscribe(std::uint32_t sub) {
    const auto it = by_sub_.find(sub);
    if (it == by_sub_.end())
      return send_text(status_json(kWarning, "unsubscribe: no subscription " + std::to_string(sub)));
    by_channel_.erase(it->second);
    by_sub_.erase(it);
  }

  void send_text(std::string s) {
    Out o;
    o.text = true;
    o.head = std::move(s);
    enqueue(std::move(o));
  }

  void enqueue(Out o) {
    if (closing_) return;  // the close handshake is the last write
    queued_bytes_ += o.size();
    q_.push_back(std::move(o));
    if (!writing_) write_front();
  }

  void write_front() {
    writing_ = true;
    const Out& o = q_.front();
    ws_.text(o.text);
    std::array<net::const_buffer, 2> bufs{net::buffer(o.head),
                                          o.payload ? net::buffer(*o.payload) : net::const_buffer()};
    ws_.async_write(bufs, [self = shared_from_this()](error_code ec, std::size_t) { self->on_write(ec); });
  }

  void on_write(error_code ec) {
    writing_ = false;
    queued_bytes_ -= q_.front().size();
    q_.pop_front();
    if (ec) return finish();
    if (closing_) return start_close();
    if (!q_.empty()) write_front();
  }

  void start_close() {
    ws_.async_close(websocket::close_code::going_away, [self = shared_from_this()](error_code) {
      beast::get_lowest_layer(self->ws_).close();
      self->finish();
    });
  }

  // The connection is over (error, close or stop): leave the server's list.
  void finish() {
    open_ = false;
    if (counted_) {
      srv_.n_clients.fetch_sub(1);
      counted_ = false;
    }
    srv_.remove(id_);
  }

  websocket::stream<beast::tcp_stream> ws_;
  FoxgloveServer::Impl& srv_;
  std::uint64_t id_;
  beast::flat_buffer buf_, rbuf_;
  http::request<http::string_body> req_;
  std::deque<Out> q_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false, open_ = false, closing_ = false, counted_ = false;
  std::unordered_map<std::uint32_t, ChannelId> by_sub_;
  std::unordered_map<ChannelId, std::uint32_t> by_channel_;
};

}  // namespace

std::string FoxgloveServer::Impl::advertise_json(ChannelId first) const {
  Json list = Json::array();
  for (ChannelId id = first; id <= channels.size(); ++id) list.push_back(channel_json(id, channels[id - 1]));
  return Json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

void FoxgloveServer::Impl::accept() {
  acceptor.async_accept(ioc, [this](error_code ec, tcp::socket s) {
    if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
    if (!ec) {
      s.set_option(tcp::no_delay(true), ec);
      const std::uint64_t id = next_session++;
      auto session = std::make_shared<Session>(std::move(s), *this, id);
      sessions[id] = session;
      session->start();
    }
    accept();
  });
}

FoxgloveServer::FoxgloveServer(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  Impl& m = *impl_;
  const std::string where = m.opt.address + ":" + std::to_string(m.opt.port);
  error_code ec;
  const auto address = net::ip::make_address(m.opt.address, ec);
  if (ec) throw BadAddress("--address " + m.opt.address + " is not an IPv4 or IPv6 address (e.g. 127.0.0.1 or 0.0.0.0)");
  const tcp::endpoint ep(address, m.opt.port);
  m.acceptor.open(ep.protocol(), ec);
  if (!ec) m.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) m.acceptor.bind(ep, ec);
  if (ec == net::error::address_in_use)
    throw ListenError("port " + std::to_string(m.opt.port) + " on " + m.opt.address +
                      " is in use (another kairos-foxglove or Foxglove bridge?); choose another with --port");
  if (ec == boost::system::errc::address_not_available)
    throw ListenError("cannot listen on " + where + ": not an address of this host (use --address 127.0.0.1 or 0.0.0.0)");
  if (ec == net::error::access_denied)
    throw ListenError("cannot listen on " + where + ": permission denied (ports below 1024 need privileges; choose --port 8765)");
  if (!ec) m.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) throw ListenError("cannot listen on " + where + ": " + ec.message());
  m.port = m.acceptor.local_endpoint(ec).port();
  if (ec) throw ListenError("cannot listen on " + where + ": " + ec.message());
  m.session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  m.accept();
  std::packaged_task<void()> task([&m] { m.ioc.run(); });
  m.done = task.get_future();
  m.thread = std::thread(std::move(task));
}

FoxgloveServer::~FoxgloveServer() { stop(); }

std::uint16_t FoxgloveServer::port() const { return impl_->port; }

ChannelId FoxgloveServer::add_channel(ChannelInfo c) {
  Impl& m = *impl_;
  const ChannelId id = m.next_channel.fetch_add(1);
  net::post(m.ioc, [&m, id, c = std::move(c)]() mutable {
    // Posts run in call order, so channels stay indexed by id.
    m.channels.push_back(std::move(c));
    const std::string json = m.advertise_json(id);
    for (auto& [sid, w] : m.sessions)
      if (auto s = w.lock()) s->advertise(json);
  });
  return id;
}

void FoxgloveServer::publish(std::vector<Outgoing> batch) {
  if (batch.empty()) return;
  Impl& m = *impl_;
  net::post(m.ioc, [&m, b = std::move(batch)] {
    for (auto& [sid, w] : m.sessions)
      if (auto s = w.lock())
        for (const Outgoing& o : b) s->deliver(o);
  });
}

void FoxgloveServer::stop() {
  Impl& m = *impl_;
  std::call_once(m.stopped, [&m] {
    net::post(m.ioc, [&m] {
      error_code ec;
      m.acceptor.close(ec);
      const auto sessions = m.sessions;  // go_away may remove entries
      for (auto& [sid, w] : sessions)
        if (auto s = w.lock()) s->go_away();
    });
    // The loop ends once every close handshake is over; a client that does
    // not answer is cut off at kStopTimeout.
    if (m.done.wait_for(kStopTimeout) != std::future_status::ready) m.ioc.stop();
    m.thread.join();
  });
}

std::size_t FoxgloveServer::clients() const { return impl_->n_clients.load(); }
std::uint64_t FoxgloveServer::sent() const { return impl_->n_sent.load(); }
std::uint64_t FoxgloveServer::dropped() const { return impl_->n_dropped.load(); }

}  // namespace kairos::bridge
