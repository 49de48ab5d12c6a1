#include "harc/can/sdo_client.hpp"

#include <cstdio>
#include <utility>

namespace harc::can {

namespace {
std::string label(const SdoRequest& r) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "node %u %s 0x%04X:%02X", r.node, r.write ? "write" : "read",
                r.index, r.sub);
  std::string s(buf);
  if (!r.what.empty()) s += " (" + r.what + ")";
  return s;
}
}  // namespace

SdoRequest sdo_write(uint8_t node, uint16_t index, uint8_t sub, uint32_t value, uint8_t size,
                     std::string what) {
  SdoRequest r{node, /*write=*/true, index, sub, value, size, /*optional=*/false, std::move(what)};
  return r;
}

SdoRequest sdo_read(uint8_t node, uint16_t index, uint8_t sub, std::string what) {
  SdoRequest r = sdo_write(node, index, sub, 0, 4, std::move(what));
  r.write = false;
  return r;
}

SdoClient::SdoClient(Duration timeout, int retries) : timeout_(timeout), retries_(retries) {}

void SdoClient::enqueue(const SdoRequest& r) { nodes_[r.node].queue.push_back(r); }

void SdoClient::cancel(uint8_t node) { nodes_.erase(node); }

bool SdoClient::idle(uint8_t node) const {
  auto it = nodes_.find(node);
  return it == nodes_.end() || (!it->second.in_flight && it->second.queue.empty());
}

void SdoClient::finish(uint8_t node, SdoResult r) {
  Node& n = nodes_[node];
  n.in_flight = false;
  n.attempts = 0;
  n.queue.pop_front();
  results_.push_back(std::move(r));
}

bool SdoClient::on_frame(const CanFrame& f, Duration /*now*/) {
  const canopen::CobId c = canopen::classify(f);
  if (c.function != canopen::Function::kSdoResponse) return false;
  auto it = nodes_.find(c.node);
  if (it == nodes_.end() || !it->second.in_flight) {
    ++stray_;
    return false;
  }
  const SdoRequest& req = it->second.queue.front();
  const canopen::SdoResponse resp = canopen::decode_sdo_response(f);
  SdoResult r;
  r.request = req;
  using K = canopen::SdoResponse::Kind;
  if (resp.kind == K::kMalformed) {
    r.status = SdoResult::Status::kMalformed;
    r.message = label(req) + ": malformed response: " + resp.error;
  } else if (resp.index != req.index || resp.sub != req.sub) {
    ++stray_;  // a late answer to an earlier, timed-out request
    return false;
  } else if (resp.kind == K::kAbort) {
    r.status = SdoResult::Status::kAbort;
    r.abort_code = resp.value;
    char code[16];
    std::snprintf(code, sizeof code, "0x%08X", resp.value);
    r.message = label(req) + ": aborted " + code + " (" + canopen::describe_abort(resp.value) + ")";
  } else if ((resp.kind == K::kDownloadDone) != req.write) {
    r.status = SdoResult::Status::kMalformed;
    r.message = label(req) + ": response of the wrong kind";
  } else {
    r.status = SdoResult::Status::kOk;
    r.value = resp.value;
  }
  finish(c.node, std::move(r));
  return true;
}

void SdoClient::poll(Duration now, std::vector<CanFrame>& tx) {
  for (auto& [id, n] : nodes_) {
    if (n.in_flight && now - n.sent_at >= timeout_) {
      if (n.attempts <= retries_) {
        n.in_flight = false;  // resend below
      } else {
        SdoResult r;
        r.request = n.queue.front();
        r.status = SdoResult::Status::kTimeout;
        r.message = label(r.request) + ": no response after " + std::to_string(n.attempts) +
                    " attempt(s) of " + std::to_string(timeout_.count() / 1000000) + " ms";
        // The server may still be mid-transfer: tell it we gave up (CiA 301 abort 0x05040000).
        tx.push_back(canopen::sdo_abort(canopen::sdo_request_id(id), r.request.index, r.request.sub,
                                        canopen::abort::kTimeout));
        finish(id, std::move(r));
      }
    }
    if (!n.in_flight && !n.queue.empty()) {
      const SdoRequest& r = n.queue.front();
      tx.push_back(r.write ? canopen::sdo_download(r.node, r.index, r.sub, r.value, r.size)
                           : canopen::sdo_upload(r.node, r.index, r.sub));
      n.in_flight = true;
      n.sent_at = now;
      ++n.attempts;
    }
  }
}

std::vector<SdoResult> SdoClient::take_results() {
  std::vector<SdoResult> out;
  out.swap(results_);
  return out;
}

}  // namespace harc::can
