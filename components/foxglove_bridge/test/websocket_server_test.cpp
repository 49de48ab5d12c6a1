// The WebSocket server against Beast's own client: the subprotocol handshake, messages both
// ways, a client that never reads (its queue drops, send() never waits, others unaffected)
// and stop() with clients connected.
#include <harc/base/error.hpp>
#include <harc/foxglove_bridge/websocket_server.hpp>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace harc::foxglove {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

struct Events {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<ClientId> opened;
  std::vector<std::pair<ClientId, std::string>> messages;
  std::vector<ClientId> closed;
  template <class P>
  bool wait(P pred) {
    std::unique_lock<std::mutex> l(mutex);
    return cv.wait_for(l, std::chrono::seconds(5), pred);
  }
};

ServerHandlers handlers(Events& e) {
  ServerHandlers h;
  h.on_open = [&e](ClientId c, const std::string&) {
    std::lock_guard<std::mutex> g(e.mutex);
    e.opened.push_back(c);
    e.cv.notify_all();
  };
  h.on_message = [&e](ClientId c, std::string&& d, bool) {
    std::lock_guard<std::mutex> g(e.mutex);
    e.messages.emplace_back(c, std::move(d));
    e.cv.notify_all();
  };
  h.on_close = [&e](ClientId c) {
    std::lock_guard<std::mutex> g(e.mutex);
    e.closed.push_back(c);
    e.cv.notify_all();
  };
  return h;
}

ServerOptions options() {
  ServerOptions o;
  o.port = 0;
  o.subprotocol = "foxglove.websocket.v1";
  return o;
}

struct Client {
  net::io_context ioc;
  websocket::stream<tcp::socket> ws{ioc};
  void connect(uint16_t port, const std::string& protocol = "foxglove.websocket.v1") {
    ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
    ws.set_option(websocket::stream_base::decorator([protocol](websocket::request_type& r) {
      if (!protocol.empty()) r.set(beast::http::field::sec_websocket_protocol, protocol);
    }));
    websocket::response_type res;
    ws.handshake(res, "127.0.0.1", "/");
    chosen = std::string(res[beast::http::field::sec_websocket_protocol]);
  }
  std::string read() {
    beast::flat_buffer b;
    ws.read(b);
    return beast::buffers_to_string(b.data());
  }
  std::string chosen;
};

TEST(FoxgloveWebSocketServer, HandshakesWithTheSubprotocolAndCarriesMessagesBothWays) {
  Events e;
  WebSocketServer server(options(), handlers(e));
  server.start();
  Client c;
  c.connect(server.port());
  EXPECT_EQ(c.chosen, "foxglove.websocket.v1");
  ASSERT_TRUE(e.wait([&] { return e.opened.size() == 1; }));
  const ClientId id = e.opened[0];
  server.send(id, Frame{false, false, std::make_shared<const std::string>("hello")});
  EXPECT_EQ(c.read(), "hello");
  c.ws.write(net::buffer(std::string("from client")));
  ASSERT_TRUE(e.wait([&] { return e.messages.size() == 1; }));
  EXPECT_EQ(e.messages[0].second, "from client");
  c.ws.close(websocket::close_code::normal);
  ASSERT_TRUE(e.wait([&] { return e.closed.size() == 1; }));
  EXPECT_TRUE(server.stats().empty());
}

TEST(FoxgloveWebSocketServer, RefusesClientsWithoutTheSubprotocol) {
  Events e;
  WebSocketServer server(options(), handlers(e));
  server.start();
  Client c;
  EXPECT_THROW(c.connect(server.port(), ""), boost::system::system_error);
  EXPECT_TRUE(e.opened.empty());
}

TEST(FoxgloveWebSocketServer, ABusyPortIsAnIoError) {
  Events e;
  WebSocketServer first(options(), handlers(e));
  ServerOptions o = options();
  o.port = first.port();
  EXPECT_THROW(WebSocketServer(o, handlers(e)), IoError);
}

TEST(FoxgloveWebSocketServer, AStalledClientDropsItsOldestFramesAndDelaysNoOne) {
  Events e;
  ServerOptions o = options();
  o.queue = {64, 4u << 20, 64u << 20};
  WebSocketServer server(o, handlers(e));
  server.start();
  Client stalled, reader;
  stalled.connect(server.port());
  reader.connect(server.port());
  ASSERT_TRUE(e.wait([&] { return e.opened.size() == 2; }));
  const ClientId stalled_id = e.opened[0], reader_id = e.opened[1];

  // The reader reads everything on its own thread; the stalled client never reads.
  constexpr int kFrames = 400;
  const auto payload = std::make_shared<const std::string>(64 * 1024, 'x');
  std::atomic<int> received{0};
  std::thread t([&] {
    try {
      for (int i = 0; i < kFrames; ++i) {
        reader.read();
        ++received;
      }
    } catch (const std::exception&) {
      // closed below when frames are missing
    }
  });
  std::size_t dropped = 0;
  for (int i = 0; i < kFrames; ++i) {
    dropped += server.send(stalled_id, Frame{true, true, payload});
    server.send(reader_id, Frame{true, true, payload});
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // 64 MB/s: the reader keeps up
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (received < kFrames && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (received < kFrames) reader.ws.next_layer().close();
  t.join();
  EXPECT_EQ(received.load(), kFrames);  // 26 MB to the reader, none lost
  EXPECT_GT(dropped, 0u);
  std::size_t stalled_dropped = 0, reader_dropped = 1;
  for (const auto& s : server.stats()) {
    if (s.id == stalled_id) stalled_dropped = s.frames_dropped;
    if (s.id == reader_id) reader_dropped = s.frames_dropped;
  }
  EXPECT_EQ(stalled_dropped, dropped);
  EXPECT_EQ(reader_dropped, 0u);

  const auto start = std::chrono::steady_clock::now();
  server.stop();  // with a client whose socket buffers are full
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

}  // namespace
}  // namespace harc::foxglove
