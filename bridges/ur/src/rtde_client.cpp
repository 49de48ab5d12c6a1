#include "harc/ur/rtde_client.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace harc::ur {

using namespace std::chrono;

RtdeClient::RtdeClient(RtdeClientConfig config) : config_(std::move(config)) {}

void RtdeClient::disconnect() {
  socket_.close();
  buf_.clear();
}

void RtdeClient::keep_setup_message(rtde::TextMessage m) {
  if (setup_messages_.size() < kMaxSetupMessages) setup_messages_.push_back(std::move(m));
  else ++setup_messages_dropped_;
}

std::vector<rtde::TextMessage> RtdeClient::take_setup_messages(int64_t* dropped) {
  *dropped = setup_messages_dropped_;
  setup_messages_dropped_ = 0;
  return std::move(setup_messages_);
}

bool RtdeClient::request(const std::vector<uint8_t>& pkg, uint8_t reply_type,
                         std::vector<uint8_t>* payload, std::string* error) {
  if (!net::write_all(socket_, pkg, config_.timeout)) {
    *error = "write failed";
    return false;
  }
  // One package per read_frames() call, so nothing after the reply is consumed here.
  net::ReadBudget one = config_.budget;
  one.max_frames = 1;
  bool got = false;
  while (true) {
    bool more = false;
    const auto end = net::read_frames<rtde::Frame>(
        socket_, &buf_, rtde::next_frame,
        [&](const rtde::Frame& f) {
          if (f.type == reply_type) {
            payload->assign(f.payload, f.payload + f.payload_size);
            got = true;
          } else if (f.type == 'M') {
            rtde::TextMessage m;
            if (rtde::decode_text_message(f, protocol_, &m) == rtde::Status::kOk)
              keep_setup_message(std::move(m));
          }  // anything else during setup is ignored
        },
        one, &more);
    if (got) return true;
    if (end == net::StreamEnd::kMalformed) {
      *error = "malformed package size";
      return false;
    }
    if (end == net::StreamEnd::kClosed) {
      *error = "connection closed during setup";
      return false;
    }
    if (config_.cancel && config_.cancel->load()) {
      *error = "cancelled";
      return false;
    }
    const auto left = duration_cast<microseconds>(setup_deadline_ - steady_clock::now());
    if (left.count() <= 0) {
      *error = std::string("no reply to '") + static_cast<char>(reply_type) + "' within the " +
               std::to_string(config_.timeout.count()) + " ms setup deadline";
      return false;
    }
    // Slices of 20 ms at most, so a cancel is seen promptly.
    if (!more) net::wait_readable({socket_.fd()}, std::min(left, microseconds(20000)));
  }
}

bool RtdeClient::connect(std::string* error) {
  disconnect();
  inputs_.clear();
  socket_ = config_.connect ? config_.connect(config_.host, config_.port, config_.timeout, error)
                            : net::connect_tcp(config_.host, config_.port, config_.timeout, error,
                                               config_.cancel);
  if (!socket_.valid()) return false;
  setup_deadline_ = steady_clock::now() + config_.timeout;
  auto fail = [this](std::string* e, const std::string& what) {
    *e = what;
    disconnect();
    return false;
  };
  std::vector<uint8_t> p;
  // Protocol version: 2, falling back to 1.
  bool accepted = false;
  for (uint16_t v : {uint16_t{2}, uint16_t{1}}) {
    if (!request(rtde::encode_request_protocol_version(v), 'V', &p, error))
      return fail(error, *error);
    rtde::Frame f{'V', p.data(), p.size()};
    if (rtde::decode_accepted(f, &accepted) != rtde::Status::kOk) return fail(error, "bad V reply");
    if (accepted) {
      protocol_ = v;
      break;
    }
  }
  if (!accepted) return fail(error, "controller refused RTDE protocol versions 2 and 1");

  if (!request(rtde::encode_get_urcontrol_version(), 'v', &p, error)) return fail(error, *error);
  if (rtde::decode_urcontrol_version(rtde::Frame{'v', p.data(), p.size()}, &version_) !=
      rtde::Status::kOk)
    return fail(error, "bad v reply");
  const double max_f = version_.max_frequency();
  frequency_ = config_.frequency <= 0 ? max_f : config_.frequency;
  if (frequency_ > max_f)
    return fail(error, "requested " + std::to_string(frequency_) +
                           " Hz exceeds the controller maximum " + std::to_string(max_f) + " Hz");

  if (!request(rtde::encode_setup_outputs({frequency_, output_recipe_names()}, protocol_), 'O', &p,
               error))
    return fail(error, *error);
  rtde::SetupReply reply;
  if (rtde::decode_setup_reply(rtde::Frame{'O', p.data(), p.size()}, protocol_ >= 2, &reply) !=
      rtde::Status::kOk)
    return fail(error, "bad O reply");
  if (reply.types.size() != output_recipe_names().size())
    return fail(error, "output setup refused (" + std::to_string(reply.types.size()) +
                           " types for " + std::to_string(output_recipe_names().size()) +
                           " names)");
  for (size_t i = 0; i < reply.types.size(); ++i) {
    const auto t = rtde::parse_data_type(reply.types[i]);
    if (!t) return fail(error, "output '" + output_recipe_names()[i] + "': " + reply.types[i]);
    if (*t != output_recipe_types()[i])
      return fail(error, "output '" + output_recipe_names()[i] + "' has type " + reply.types[i] +
                             ", expected " +
                             std::string(rtde::to_string(output_recipe_types()[i])));
  }
  output_ = rtde::Recipe{reply.recipe_id, output_recipe_names(), reply.data_types()};

  for (const auto& names : config_.input_recipes) {
    if (!request(rtde::encode_setup_inputs(names), 'I', &p, error)) return fail(error, *error);
    rtde::SetupReply in;
    if (rtde::decode_setup_reply(rtde::Frame{'I', p.data(), p.size()}, true, &in) !=
            rtde::Status::kOk ||
        !in.all_valid() || in.types.size() != names.size()) {
      std::string types;
      for (const auto& t : in.types) types += (types.empty() ? "" : ",") + t;
      keep_setup_message(
          {"input recipe refused: " + types, "ur_bridge", rtde::MessageLevel::kWarning});
      continue;
    }
    inputs_.push_back(rtde::Recipe{in.recipe_id, names, in.data_types()});
  }

  if (!request(rtde::encode_start(), 'S', &p, error)) return fail(error, *error);
  if (rtde::decode_accepted(rtde::Frame{'S', p.data(), p.size()}, &accepted) != rtde::Status::kOk ||
      !accepted)
    return fail(error, "controller refused RTDE start");
  return true;
}

void RtdeClient::decode_one(const rtde::Frame& f, RtdeReadResult* out) {
  // Reasons are built only for the first few rejections of a read: a flood is counted.
  auto reject = [out](auto make_reason) {
    if (out->errors.size() < kMaxRtdeErrorsPerRead) out->errors.push_back(make_reason());
    ++out->rejected;
  };
  if (f.type == 'U') {
    const auto st = rtde::decode_data(f, output_, protocol_ >= 2, &scratch_);
    RobotState s;
    if (st != rtde::Status::kOk || !to_robot_state(scratch_, &s)) {
      reject([&] { return std::string("data package rejected: ") + rtde::to_string(st); });
      return;
    }
    bool finite = std::isfinite(s.timestamp) && std::isfinite(s.speed_scaling);
    for (double v : s.actual_q) finite = finite && std::isfinite(v);
    for (double v : s.actual_qd) finite = finite && std::isfinite(v);
    if (!finite) {
      reject([] { return std::string("data package rejected: non-finite joint state"); });
      return;
    }
    out->states.push_back(s);
  } else if (f.type == 'M') {
    rtde::TextMessage m;
    const auto st = rtde::decode_text_message(f, protocol_, &m);
    if (st == rtde::Status::kOk) {
      out->messages.push_back(std::move(m));
    } else {
      reject([&] { return std::string("text message rejected: ") + rtde::to_string(st); });
    }
  } else {
    reject([&] {
      return std::string("unexpected package type ") + std::to_string(f.type) +
             (rtde::is_known_type(f.type) ? "" : " (unknown)");
    });
  }
}

RtdeReadResult RtdeClient::read() {
  RtdeReadResult out;
  if (!socket_.valid()) {
    out.closed = true;
    return out;
  }
  const net::StreamEnd end = net::read_frames<rtde::Frame>(
      socket_, &buf_, rtde::next_frame, [&](const rtde::Frame& f) { decode_one(f, &out); },
      config_.budget, &out.more);
  if (end == net::StreamEnd::kMalformed) {
    ++out.rejected;
    out.errors.push_back("malformed package size: resetting the RTDE connection");
  }
  if (end != net::StreamEnd::kOpen) {
    out.closed = true;
    out.more = false;
    disconnect();
  }
  return out;
}

bool RtdeClient::send_inputs(size_t index, const std::vector<rtde::Value>& values) {
  if (index >= inputs_.size() || !socket_.valid()) return false;
  try {
    return net::write_all(socket_, rtde::encode_data(inputs_[index], values, true),
                          config_.timeout);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace harc::ur
