#include "harc/foxglove_bridge/send_queue.hpp"

namespace harc::foxglove {

std::size_t SendQueue::push(Frame frame) {
  bytes_ += frame.bytes ? frame.bytes->size() : 0;
  queue_.push_back(std::move(frame));
  std::size_t dropped = 0;
  // Oldest first: the frames the client would see last are the freshest.
  auto it = queue_.begin();
  while ((queue_.size() > limits_.max_frames || bytes_ > limits_.max_bytes) && it != queue_.end()) {
    if (it->droppable) {
      bytes_ -= it->bytes ? it->bytes->size() : 0;
      it = queue_.erase(it);
      ++dropped;
    } else {
      ++it;
    }
  }
  dropped_ += dropped;
  return dropped;
}

std::optional<Frame> SendQueue::pop() {
  if (queue_.empty()) return std::nullopt;
  Frame f = std::move(queue_.front());
  queue_.pop_front();
  bytes_ -= f.bytes ? f.bytes->size() : 0;
  return f;
}

}  // namespace harc::foxglove
