#pragma once
// A WebSocket server for the Foxglove protocol (Boost.Beast over Boost.Asio, one I/O
// thread). It accepts clients that offer the subprotocol `foxglove.websocket.v1`, hands
// every received message to the handlers, and writes each client's frames from that
// client's bounded SendQueue (send_queue.hpp), so that send() never blocks on the network:
// a client that stops reading only loses its oldest message frames. DDS-free.
//
// Threads: handlers run on the I/O thread, one at a time; send(), close() and stats() may
// be called from any thread. stop() returns within a second (the I/O thread is joined).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "harc/foxglove_bridge/send_queue.hpp"

namespace harc::foxglove {

using ClientId = uint64_t;

struct ServerOptions {
  std::string address = "127.0.0.1";  ///< IPv4 or IPv6 address to listen on
  uint16_t port = 8765;               ///< 0: an ephemeral port (see port())
  std::string subprotocol;            ///< required of clients; empty accepts any
  SendQueueLimits queue;
  std::size_t max_message_bytes = 16u << 20;  ///< longest client message accepted
  std::size_t max_clients = 32;
};

struct ServerHandlers {
  std::function<void(ClientId, const std::string& remote)> on_open;
  std::function<void(ClientId, std::string&& data, bool binary)> on_message;
  std::function<void(ClientId)> on_close;
};

struct ClientStats {
  ClientId id = 0;
  std::string remote;
  uint64_t frames_sent = 0;
  uint64_t frames_dropped = 0;
  std::size_t frames_queued = 0;
  std::size_t bytes_queued = 0;
};

class WebSocketServer {
 public:
  /// Binds and listens. @throws IoError when the address cannot be bound (in use, invalid).
  WebSocketServer(ServerOptions options, ServerHandlers handlers);
  ~WebSocketServer();  ///< stop()s
  WebSocketServer(const WebSocketServer&) = delete;
  WebSocketServer& operator=(const WebSocketServer&) = delete;

  /// Starts the I/O thread.
  void start();
  /// Closes every connection and joins the I/O thread (idempotent).
  void stop();
  /// The port actually bound.
  uint16_t port() const;

  /// Queues a frame for a client (dropped when the client is gone). @return frames the
  /// client's queue dropped to make room.
  std::size_t send(ClientId client, Frame frame);
  /// Closes a client's connection (e.g. its queue overflowed).
  void close(ClientId client);
  std::vector<ClientStats> stats() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace harc::foxglove
