#pragma once
// The bounded queue of frames waiting to be written to one WebSocket client. A client that
// reads slower than the bridge produces (a stalled browser tab) loses its oldest message
// frames, counted, so that neither memory nor the DDS side waits on it. Control frames
// (advertisements, status, service and parameter replies) are never dropped, since the
// client's view of the channels would break; they are bounded by the overflow limit, past
// which the connection is to be closed. Not thread-safe: the server guards it.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

namespace harc::foxglove {

struct Frame {
  bool binary = false;
  /// Message data (and time) frames may be dropped; everything else is control.
  bool droppable = false;
  std::shared_ptr<const std::string> bytes;
};

struct SendQueueLimits {
  std::size_t max_frames = 1024;           ///< queued frames before the oldest are dropped
  std::size_t max_bytes = 10u << 20;       ///< queued bytes before the oldest are dropped
  std::size_t overflow_bytes = 64u << 20;  ///< control frames alone past this: overflow
};

class SendQueue {
 public:
  explicit SendQueue(SendQueueLimits limits = {}) : limits_(limits) {}

  /// Appends `frame`; then drops the oldest droppable frames while a limit is exceeded.
  /// @return the number of frames dropped by this call.
  std::size_t push(Frame frame);
  std::optional<Frame> pop();

  std::size_t frames() const { return queue_.size(); }
  std::size_t bytes() const { return bytes_; }
  uint64_t dropped() const { return dropped_; }
  /// Control frames alone exceed the overflow limit: the client does not read.
  bool overflowed() const { return bytes_ > limits_.overflow_bytes; }

 private:
  SendQueueLimits limits_;
  std::deque<Frame> queue_;
  std::size_t bytes_ = 0;
  uint64_t dropped_ = 0;
};

}  // namespace harc::foxglove
