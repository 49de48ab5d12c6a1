#include "harc/foxglove_bridge/websocket_server.hpp"

#include <harc/base/error.hpp>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <atomic>
#include <map>
#include <mutex>
#include <thread>

namespace harc::foxglove {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using Tcp = net::ip::tcp;

/// Whether a Sec-WebSocket-Protocol list ("a, b") names `wanted`.
bool offers(std::string_view list, const std::string& wanted) {
  std::size_t start = 0;
  while (start <= list.size()) {
    std::size_t end = list.find(',', start);
    if (end == std::string_view::npos) end = list.size();
    std::string_view token = list.substr(start, end - start);
    while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
    while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
    if (token == wanted) return true;
    start = end + 1;
  }
  return false;
}

}  // namespace

class WebSocketServer::Impl {
 public:
  class Connection;

  Impl(ServerOptions options, ServerHandlers handlers)
      : options_(std::move(options)), handlers_(std::move(handlers)), acceptor_(ioc_) {
    beast::error_code ec;
    const auto address = net::ip::make_address(options_.address, ec);
    if (ec) throw IoError("foxglove bridge: invalid address '" + options_.address + "'");
    const Tcp::endpoint endpoint(address, options_.port);
    const auto fail = [&](const char* what) {
      throw IoError("foxglove bridge: cannot " + std::string(what) + " " + options_.address + ":" +
                    std::to_string(options_.port) + ": " + ec.message());
    };
    if (acceptor_.open(endpoint.protocol(), ec); ec) fail("open");
    if (acceptor_.set_option(net::socket_base::reuse_address(true), ec); ec) fail("configure");
    if (acceptor_.bind(endpoint, ec); ec) fail("bind");
    if (acceptor_.listen(net::socket_base::max_listen_connections, ec); ec) fail("listen on");
  }

  void start() {
    if (thread_.joinable()) return;
    accept();
    thread_ = std::thread([this] { ioc_.run(); });
  }

  void stop() {
    if (!thread_.joinable()) return;
    ioc_.stop();  // pending handlers are destroyed with the io_context; nothing waits on peers
    thread_.join();
    std::lock_guard<std::mutex> g(mutex_);
    clients_.clear();
  }

  uint16_t port() const { return acceptor_.local_endpoint().port(); }

  std::shared_ptr<Connection> find(ClientId id) const {
    std::lock_guard<std::mutex> g(mutex_);
    const auto it = clients_.find(id);
    return it == clients_.end() ? nullptr : it->second;
  }

  void remove(ClientId id) {
    std::lock_guard<std::mutex> g(mutex_);
    clients_.erase(id);
  }

  std::vector<std::shared_ptr<Connection>> all() const {
    std::lock_guard<std::mutex> g(mutex_);
    std::vector<std::shared_ptr<Connection>> out;
    for (const auto& [id, c] : clients_) out.push_back(c);
    return out;
  }

  const ServerOptions& options() const { return options_; }
  const ServerHandlers& handlers() const { return handlers_; }

 private:
  void accept();

  ServerOptions options_;
  ServerHandlers handlers_;
  net::io_context ioc_{1};
  Tcp::acceptor acceptor_;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::map<ClientId, std::shared_ptr<Connection>> clients_;
  ClientId next_id_ = 1;
};

class WebSocketServer::Impl::Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(Tcp::socket socket, ClientId id, Impl& server)
      : ws_(std::move(socket)), id_(id), server_(server), queue_(server.options().queue) {
    beast::error_code ec;
    // Small message frames go out at once: with Nagle's algorithm a 100-byte JointState
    // waited for the previous frame's ACK (delayed ACK: up to 40 ms).
    beast::get_lowest_layer(ws_).socket().set_option(Tcp::no_delay(true), ec);
    const auto peer = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
    if (!ec) remote_ = peer.address().to_string() + ":" + std::to_string(peer.port());
  }

  void start() {
    beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(10));
    http::async_read(
        ws_.next_layer(), buffer_, request_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  /// Any thread. @return frames dropped from the queue.
  std::size_t enqueue(Frame frame) {
    std::size_t dropped = 0;
    bool overflow = false;
    {
      std::lock_guard<std::mutex> g(mutex_);
      if (closed_) return 0;
      dropped = queue_.push(std::move(frame));
      overflow = queue_.overflowed();
    }
    if (overflow) {
      shut();
    } else if (!write_scheduled_.exchange(true)) {
      net::post(ws_.get_executor(), [self = shared_from_this()] {
        self->write_scheduled_ = false;
        self->write_next();
      });
    }
    return dropped;
  }

  /// Any thread: closes the socket, which ends the pending reads and writes.
  void shut() {
    net::post(ws_.get_executor(), [self = shared_from_this()] {
      beast::error_code ec;
      auto& socket = beast::get_lowest_layer(self->ws_).socket();
      socket.shutdown(Tcp::socket::shutdown_both, ec);
      socket.close(ec);
      self->closed();
    });
  }

  ClientStats stats() const {
    std::lock_guard<std::mutex> g(mutex_);
    return ClientStats{id_, remote_, sent_, queue_.dropped(), queue_.frames(), queue_.bytes()};
  }

  bool open() const { return open_; }

 private:
  void on_request(beast::error_code ec) {
    if (ec) return closed();
    const auto& wanted = server_.options().subprotocol;
    if (!websocket::is_upgrade(request_) ||
        (!wanted.empty() &&
         !offers(std::string(request_[http::field::sec_websocket_protocol]), wanted))) {
      // Not a Foxglove client: answer plainly and hang up.
      auto res = std::make_shared<http::response<http::string_body>>(http::status::bad_request,
                                                                     request_.version());
      res->set(http::field::content_type, "text/plain");
      res->body() = "expected a WebSocket upgrade offering subprotocol " + wanted + "\n";
      res->prepare_payload();
      http::async_write(
          ws_.next_layer(), *res,
          [self = shared_from_this(), res](beast::error_code, std::size_t) { self->closed(); });
      return;
    }
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([wanted](websocket::response_type& res) {
      if (!wanted.empty()) res.set(http::field::sec_websocket_protocol, wanted);
      res.set(http::field::server, "harc foxglove_bridge");
    }));
    ws_.read_message_max(server_.options().max_message_bytes);
    ws_.async_accept(request_, [self = shared_from_this()](beast::error_code e) {
      if (e) return self->closed();
      self->open_ = true;
      self->guarded([&] {
        if (self->server_.handlers().on_open)
          self->server_.handlers().on_open(self->id_, self->remote_);
      });
      self->read();
      self->write_next();
    });
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->closed();
      std::string data = beast::buffers_to_string(self->buffer_.data());
      self->buffer_.consume(self->buffer_.size());
      const bool binary = self->ws_.got_binary();
      self->guarded([&] {
        if (self->server_.handlers().on_message)
          self->server_.handlers().on_message(self->id_, std::move(data), binary);
      });
      self->read();
    });
  }

  void write_next() {
    if (writing_ || !open_) return;
    std::optional<Frame> frame;
    {
      std::lock_guard<std::mutex> g(mutex_);
      if (closed_) return;
      frame = queue_.pop();
    }
    if (!frame || !frame->bytes) return;
    writing_ = true;
    current_ = std::move(*frame);
    ws_.binary(current_.binary);
    ws_.async_write(net::buffer(*current_.bytes),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      self->writing_ = false;
                      self->current_ = Frame{};
                      if (ec) return self->closed();
                      {
                        std::lock_guard<std::mutex> g(self->mutex_);
                        ++self->sent_;
                      }
                      self->write_next();
                    });
  }

  /// A handler that throws closes this client instead of the server.
  template <class F>
  void guarded(F f) {
    try {
      f();
    } catch (const std::exception&) {
      shut();
    }
  }

  void closed() {
    {
      std::lock_guard<std::mutex> g(mutex_);
      if (closed_) return;
      closed_ = true;
    }
    server_.remove(id_);
    if (open_) {
      open_ = false;
      guarded([&] {
        if (server_.handlers().on_close) server_.handlers().on_close(id_);
      });
    }
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  ClientId id_;
  std::string remote_;
  Impl& server_;
  // I/O thread only:
  bool writing_ = false;
  std::atomic<bool> open_{false};
  Frame current_;
  std::atomic<bool> write_scheduled_{false};
  // Shared with senders:
  mutable std::mutex mutex_;
  SendQueue queue_;
  uint64_t sent_ = 0;
  bool closed_ = false;
};

void WebSocketServer::Impl::accept() {
  acceptor_.async_accept(ioc_, [this](beast::error_code ec, Tcp::socket socket) {
    if (ec == net::error::operation_aborted) return;
    if (!ec) {
      std::shared_ptr<Connection> connection;
      {
        std::lock_guard<std::mutex> g(mutex_);
        if (clients_.size() < options_.max_clients) {
          connection = std::make_shared<Connection>(std::move(socket), next_id_, *this);
          clients_.emplace(next_id_++, connection);
        }
      }
      if (connection) connection->start();  // else the socket closes as it goes out of scope
    }
    accept();
  });
}

WebSocketServer::WebSocketServer(ServerOptions options, ServerHandlers handlers)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(handlers))) {}
WebSocketServer::~WebSocketServer() { stop(); }
void WebSocketServer::start() { impl_->start(); }
void WebSocketServer::stop() { impl_->stop(); }
uint16_t WebSocketServer::port() const { return impl_->port(); }

std::size_t WebSocketServer::send(ClientId client, Frame frame) {
  const auto c = impl_->find(client);
  return c ? c->enqueue(std::move(frame)) : 0;
}

void WebSocketServer::close(ClientId client) {
  if (const auto c = impl_->find(client)) c->shut();
}

std::vector<ClientStats> WebSocketServer::stats() const {
  std::vector<ClientStats> out;
  for (const auto& c : impl_->all())
    if (c->open()) out.push_back(c->stats());
  return out;
}

}  // namespace harc::foxglove
