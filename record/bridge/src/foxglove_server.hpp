// A Foxglove WebSocket protocol server (subprotocol foxglove.websocket.v1, the
// published spec of foxglove/ws-protocol, docs/spec.md): serverInfo and the
// advertised channels to each client on connection, advertise to every
// client when a channel is added, subscribe/unsubscribe from clients, and
// Message Data frames (binary: opcode 0x01, u32 subscription id, u64 log time
// [ns], payload; little endian) to the clients subscribed to a channel.
// Channels are never unadvertised. No optional capability (client publish,
// parameters, services, time) is offered; a client request for one gets an
// error Status message.
//
// Threads: one I/O thread (started by the constructor, joined by stop())
// owns every socket and every session's state; add_channel() and publish()
// may be called from any thread and hand their work to it.
// Back-pressure: a client whose unsent data exceeds client_queue_bytes loses
// Message Data frames (counted in dropped()) until its queue drains; control
// messages are never dropped. A client that stops answering WebSocket pings
// is disconnected after 30 s; a client message over 1 MiB closes its
// connection.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace kairos::bridge {

struct ServerOptions {
  std::string address = "127.0.0.1";  ///< listen address (0.0.0.0: every interface)
  std::uint16_t port = 8765;          ///< 0: any free port (see FoxgloveServer::port())
  std::string name = "kairos-foxglove";
  std::size_t client_queue_bytes = 16u << 20;
};

/// A channel as the Advertise message describes it.
struct ChannelInfo {
  std::string topic, encoding, schema_name, schema, schema_encoding;
};
using ChannelId = std::uint32_t;

/// One message for the clients subscribed to `channel`.
struct Outgoing {
  ChannelId channel = 0;
  std::uint64_t log_ns = 0;
  std::shared_ptr<const std::vector<std::uint8_t>> payload;
};

/// The address cannot be listened on; what() is one line naming it and the fix.
class ListenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// --address is not an IP address (a usage error).
class BadAddress : public ListenError {
 public:
  using ListenError::ListenError;
};

class FoxgloveServer {
 public:
  /// Listens on options.address:port and starts the I/O thread; throws
  /// ListenError (port in use, address not local, bad address).
  explicit FoxgloveServer(ServerOptions options);
  ~FoxgloveServer();  ///< stop()
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// The port listened on (the chosen one when options.port was 0).
  std::uint16_t port() const;
  /// Adds a channel and advertises it to every connected client (and to each
  /// one that connects later). Ids are 1, 2, ... in call order.
  ChannelId add_channel(ChannelInfo c);
  /// Sends each message to the clients subscribed to its channel.
  void publish(std::vector<Outgoing> batch);
  /// Closes every connection (WebSocket close, going away) and the listening
  /// socket, and joins the I/O thread, within 3 s (clients that do not
  /// answer the close are cut off). Idempotent.
  void stop();

  std::size_t clients() const;          ///< connected WebSocket clients now
  std::uint64_t sent() const;           ///< Message Data frames queued for clients
  std::uint64_t dropped() const;        ///< Message Data frames dropped by back-pressure

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace kairos::bridge
