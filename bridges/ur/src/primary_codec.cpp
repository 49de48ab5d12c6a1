#include "harc/ur/primary_codec.hpp"

#include "harc/ur/byte_io.hpp"

namespace harc::ur::primary {
namespace {

constexpr size_t kHeader = 5;
constexpr size_t kSubHeader = 5;
constexpr size_t kRobotModeBody = 8 + 7 + 2 + 3 * 8;    // 41
constexpr size_t kJointBody = 6 * (3 * 8 + 4 * 4 + 1);  // 246
constexpr size_t kCartesianBody = 12 * 8;               // 96

void parse_mode(ByteReader& r, RobotModeData* m) {
  m->timestamp = r.u64();
  m->real_robot_connected = r.u8() != 0;
  m->real_robot_enabled = r.u8() != 0;
  m->robot_power_on = r.u8() != 0;
  m->emergency_stopped = r.u8() != 0;
  m->protective_stopped = r.u8() != 0;
  m->program_running = r.u8() != 0;
  m->program_paused = r.u8() != 0;
  m->robot_mode = r.u8();
  m->control_mode = r.u8();
  m->target_speed_fraction = r.f64();
  m->speed_scaling = r.f64();
  m->target_speed_fraction_limit = r.f64();
}

}  // namespace

const char* to_string(Status s) {
  if (const char* text = framing_status_text(s)) return text;
  return s == Status::kUnknownType ? "unknown packet type" : "?";
}

Status next_frame(const uint8_t* data, size_t size, Frame* frame, size_t* consumed) {
  if (size < 4) return Status::kIncomplete;
  ByteReader r(data, size);
  const int32_t n = r.i32();
  if (n < static_cast<int32_t>(kHeader) || static_cast<size_t>(n) > kMaxPacketSize)
    return Status::kMalformed;
  if (size < static_cast<size_t>(n)) return Status::kIncomplete;
  frame->type = data[4];
  frame->payload = data + kHeader;
  frame->payload_size = static_cast<size_t>(n) - kHeader;
  *consumed = static_cast<size_t>(n);
  return Status::kOk;
}

Status parse_robot_state(const Frame& f, RobotState* out) {
  if (f.type != kRobotState) return Status::kUnknownType;
  *out = RobotState{};
  size_t pos = 0;
  while (pos < f.payload_size) {
    ByteReader hdr(f.payload + pos, f.payload_size - pos);
    const uint32_t sub_size = hdr.u32();
    const uint8_t subtype = hdr.u8();
    if (!hdr.ok() || sub_size < kSubHeader || sub_size > f.payload_size - pos)
      return Status::kTruncated;
    const size_t body = sub_size - kSubHeader;
    ByteReader r(f.payload + pos + kSubHeader, body);
    switch (subtype) {
      case 0: {
        if (body < kRobotModeBody) return Status::kTruncated;
        RobotModeData m;
        parse_mode(r, &m);
        out->mode = m;
        break;
      }
      case 1: {
        if (body < kJointBody) return Status::kTruncated;
        std::array<JointData, 6> joints{};
        for (auto& j : joints) {
          j.q_actual = r.f64();
          j.q_target = r.f64();
          j.qd_actual = r.f64();
          j.i_actual = r.f32();
          j.v_actual = r.f32();
          j.t_motor = r.f32();
          j.t_micro = r.f32();
          j.joint_mode = r.u8();
        }
        out->joints = joints;
        break;
      }
      case 4: {
        if (body < kCartesianBody) return Status::kTruncated;
        CartesianInfo c;
        for (auto& x : c.tcp) x = r.f64();
        for (auto& x : c.tcp_offset) x = r.f64();
        out->cartesian = c;
        break;
      }
      default: ++out->skipped_subpackages;
    }
    pos += sub_size;
  }
  return Status::kOk;
}

Status parse_robot_message(const Frame& f, RobotMessage* out) {
  if (f.type != kRobotMessage) return Status::kUnknownType;
  *out = RobotMessage{};
  ByteReader r(f.payload, f.payload_size);
  out->timestamp = r.u64();
  out->source = r.i8();
  out->message_type = r.u8();
  if (!r.ok()) return Status::kTruncated;
  if (out->message_type == kVersionMessage) {
    VersionMessage v;
    const int8_t name_len = r.i8();
    if (name_len < 0) return Status::kTruncated;
    v.project_name = r.str(static_cast<size_t>(name_len));
    v.major = r.u8();
    v.minor = r.u8();
    v.bugfix = r.i32();
    v.build = r.i32();
    if (!r.ok()) return Status::kTruncated;
    v.build_date = r.rest();
    out->version = v;
  } else if (out->message_type == kTextMessage) {
    out->text = r.rest();
  }
  return Status::kOk;
}

}  // namespace harc::ur::primary
