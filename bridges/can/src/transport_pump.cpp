#include "harc/can/transport_pump.hpp"

#include <algorithm>

#include "harc/can/error.hpp"

namespace harc::can {

void TransportPump::start(CanTransport& transport, Ready on_ready, std::size_t capacity) {
  if (capacity == 0) throw InvalidArgument("TransportPump: capacity must be at least 1");
  stop();
  capacity_ = capacity;
  running_ = true;
  thread_ = std::thread([this, &transport, ready = std::move(on_ready)] {
    std::vector<CanFrame> batch;
    while (running_) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        if (queue_.size() >= capacity_) {
          room_.wait_for(lock, std::chrono::milliseconds(20));
          continue;  // the socket buffer holds (or drops) what comes meanwhile
        }
      }
      batch.clear();
      if (transport.receive(batch, std::chrono::milliseconds(20)) == 0) continue;
      bool signal = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        const std::size_t room = capacity_ - std::min(capacity_, queue_.size());
        const std::size_t keep = std::min(room, batch.size());
        queue_.insert(queue_.end(), batch.begin(),
                      batch.begin() + static_cast<std::ptrdiff_t>(keep));
        if (keep < batch.size()) dropped_.fetch_add(batch.size() - keep, std::memory_order_relaxed);
        if (keep > 0 && !ready_signalled_) signal = ready_signalled_ = true;
      }
      if (signal) ready();
      // Keep the batch's buffer from growing to a flood's high-water mark for good.
      if (batch.capacity() > 4 * kMaxRxFramesPerCall) std::vector<CanFrame>().swap(batch);
    }
  });
}

void TransportPump::stop() {
  running_ = false;
  room_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::vector<CanFrame> TransportPump::take() {
  std::vector<CanFrame> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    out.swap(queue_);
    ready_signalled_ = false;
  }
  room_.notify_all();
  return out;
}

}  // namespace harc::can
