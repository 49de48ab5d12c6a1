#include "harc/ur/external_control.hpp"

#include <cmath>
#include <limits>

#include "harc/ur/byte_io.hpp"

namespace harc::ur::ec {
namespace {

template <size_t N>
std::array<uint8_t, N> to_bytes(const ByteWriter& w) {
  std::array<uint8_t, N> out{};
  for (size_t i = 0; i < N; ++i) out[i] = w.data()[i];
  return out;
}

}  // namespace

std::optional<int32_t> to_fixed(double value) {
  if (!std::isfinite(value)) return std::nullopt;
  const double scaled = std::round(value * kMult);
  if (scaled > std::numeric_limits<int32_t>::max() || scaled < std::numeric_limits<int32_t>::min())
    return std::nullopt;
  return static_cast<int32_t>(scaled);
}

double from_fixed(int32_t value) { return static_cast<double>(value) / kMult; }

std::optional<ReverseMessage> make_joint_message(ControlMode mode,
                                                 const std::array<double, 6>& values,
                                                 int32_t read_timeout_ms) {
  ReverseMessage m;
  m.read_timeout_ms = read_timeout_ms;
  m.mode = mode;
  for (size_t i = 0; i < 6; ++i) {
    auto f = to_fixed(values[i]);
    if (!f) return std::nullopt;
    m.words[i] = *f;
  }
  return m;
}

ReverseMessage make_trajectory_control(TrajectoryAction action, int32_t point_count,
                                       int32_t read_timeout_ms) {
  ReverseMessage m;
  m.read_timeout_ms = read_timeout_ms;
  m.mode = ControlMode::kForward;
  m.words[0] = static_cast<int32_t>(action);
  m.words[1] = point_count;
  return m;
}

ReverseMessage make_mode_message(ControlMode mode, int32_t read_timeout_ms) {
  ReverseMessage m;
  m.read_timeout_ms = read_timeout_ms;
  m.mode = mode;
  return m;
}

std::array<uint8_t, 4 * kReverseWords> encode(const ReverseMessage& m) {
  ByteWriter w;
  w.i32(m.read_timeout_ms);
  for (int32_t v : m.words) w.i32(v);
  w.i32(static_cast<int32_t>(m.mode));
  return to_bytes<4 * kReverseWords>(w);
}

ReverseMessage decode_reverse(const uint8_t* bytes) {
  ByteReader r(bytes, 4 * kReverseWords);
  ReverseMessage m;
  m.read_timeout_ms = r.i32();
  for (auto& v : m.words) v = r.i32();
  m.mode = static_cast<ControlMode>(r.i32());
  return m;
}

std::optional<std::array<uint8_t, 4 * kTrajectoryWords>> encode(const TrajectoryPoint& p) {
  ByteWriter w;
  for (const auto* block : {&p.positions, &p.velocities, &p.accelerations}) {
    for (double v : *block) {
      auto f = to_fixed(v);
      if (!f) return std::nullopt;
      w.i32(*f);
    }
  }
  auto duration = to_fixed(p.duration);
  auto blend = to_fixed(p.blend_radius);
  if (!duration || !blend || p.duration < 0) return std::nullopt;
  w.i32(*duration);
  w.i32(p.motion == MotionType::kSpline ? static_cast<int32_t>(p.spline) : *blend);
  w.i32(static_cast<int32_t>(p.motion));
  return to_bytes<4 * kTrajectoryWords>(w);
}

ScriptCommand make_zero_ft_sensor() { return ScriptCommand{ScriptCommandType::kZeroFtSensor, {}}; }

std::optional<ScriptCommand> make_set_payload(double mass, const std::array<double, 3>& cog) {
  ScriptCommand c{ScriptCommandType::kSetPayload, {}};
  auto m = to_fixed(mass);
  if (!m || mass < 0) return std::nullopt;
  c.args[0] = *m;
  for (size_t i = 0; i < 3; ++i) {
    auto f = to_fixed(cog[i]);
    if (!f) return std::nullopt;
    c.args[1 + i] = *f;
  }
  return c;
}

ScriptCommand make_end_force_mode() { return ScriptCommand{ScriptCommandType::kEndForceMode, {}}; }

std::array<uint8_t, 4 * kScriptCommandWords> encode(const ScriptCommand& c) {
  ByteWriter w;
  w.i32(static_cast<int32_t>(c.type));
  for (int32_t v : c.args) w.i32(v);
  return to_bytes<4 * kScriptCommandWords>(w);
}

}  // namespace harc::ur::ec
