#pragma once
// Expedited SDO client: one transfer in flight per node, a queue behind it, timeouts with
// bounded retries, abort codes reported as results. Time is passed in; no threads.
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "harc/can/canopen.hpp"

namespace harc::can {

struct SdoRequest {
  uint8_t node = 0;
  bool write = true;  ///< download (write) or upload (read)
  uint16_t index = 0;
  uint8_t sub = 0;
  uint32_t value = 0;     ///< write: value; low `size` bytes are sent
  uint8_t size = 4;       ///< write: 1..4 bytes
  bool optional = false;  ///< an abort is reported but does not fail the sequence
  std::string what;       ///< for messages: "TPDO1 mapping entry 2"
};

/// A download of the low `size` bytes of `value` to node's index:sub.
SdoRequest sdo_write(uint8_t node, uint16_t index, uint8_t sub, uint32_t value, uint8_t size,
                     std::string what = {});
/// An upload of node's index:sub.
SdoRequest sdo_read(uint8_t node, uint16_t index, uint8_t sub = 0, std::string what = {});

struct SdoResult {
  enum class Status { kOk, kAbort, kTimeout, kMalformed };
  SdoRequest request;
  Status status = Status::kOk;
  uint32_t value = 0;       ///< upload data
  uint32_t abort_code = 0;  ///< kAbort
  std::string message;      ///< "node 1 0x6060:00 (modes of operation): object does not exist"
};

class SdoClient {
 public:
  /// @param timeout per attempt; @param retries extra attempts after a timeout.
  SdoClient(Duration timeout, int retries);

  void enqueue(const SdoRequest& r);
  /// Drops the node's queue and in-flight transfer (node lost or reset).
  void cancel(uint8_t node);
  /// Consumes an SDO response frame (0x580 + node). Returns false if not ours
  /// (unexpected node, index mismatch: counted as stray).
  bool on_frame(const CanFrame& f, Duration now);
  /// Sends next requests and retries, and fails timed-out ones; appends frames to `tx`.
  void poll(Duration now, std::vector<CanFrame>& tx);
  /// Results completed since the last call, in completion order.
  std::vector<SdoResult> take_results();
  /// True when the node has nothing queued or in flight.
  bool idle(uint8_t node) const;
  uint64_t stray_responses() const { return stray_; }

 private:
  struct Node {
    std::deque<SdoRequest> queue;
    bool in_flight = false;
    Duration sent_at{0};
    int attempts = 0;
  };
  void finish(uint8_t node, SdoResult r);
  Duration timeout_;
  int retries_;
  std::map<uint8_t, Node> nodes_;
  std::vector<SdoResult> results_;
  uint64_t stray_ = 0;
};

}  // namespace harc::can
