#pragma once
// A reader thread for a CanTransport and the bounded queue between it and the component's
// executor (no CANopen logic runs here). The thread appends what receive() returns to the
// queue; when the queue was empty it calls `on_ready` once, which, in a component, posts one
// drain to the executor that take()s everything queued. So the executor holds at most one
// pending drain per pump, and the queue at most `capacity` frames: frames of a batch that
// do not fit are dropped (the oldest are kept, in order) and counted in dropped(). While the
// queue is full the thread stops reading (until take() or 20 ms): a flood then fills the
// kernel's bounded socket buffer instead — UDP datagrams are dropped there at no cost to
// the process, a TCP sender is slowed by flow control.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "harc/can/transport.hpp"

namespace harc::can {

class TransportPump {
 public:
  using Ready = std::function<void()>;
  static constexpr std::size_t kDefaultCapacity = 4096;

  TransportPump() = default;
  ~TransportPump() { stop(); }
  TransportPump(const TransportPump&) = delete;
  TransportPump& operator=(const TransportPump&) = delete;

  /// @pre `transport` outlives the pump (or stop() is called first); capacity >= 1.
  /// `on_ready` runs on the reader thread each time frames arrive in an empty queue (not
  /// again until take() has emptied it).
  void start(CanTransport& transport, Ready on_ready, std::size_t capacity = kDefaultCapacity);
  /// Joins the thread (within one receive timeout). Idempotent.
  void stop();

  /// Every queued frame, oldest first; the next arrival calls `on_ready` again.
  std::vector<CanFrame> take();
  /// Frames dropped because the queue was full, over the pump's life.
  uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable room_;  // take() made room
  std::vector<CanFrame> queue_;   // guarded by mutex_
  bool ready_signalled_ = false;  // guarded by mutex_: on_ready called, take() not yet
  std::size_t capacity_ = kDefaultCapacity;
  std::atomic<uint64_t> dropped_{0};
};

}  // namespace harc::can
