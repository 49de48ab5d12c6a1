#include "harc/ur_sim/rtde_server.hpp"

#include <functional>

#include "harc/ur/byte_io.hpp"

namespace harc::ur_sim {

using harc::ur::ByteReader;
using harc::ur::ByteWriter;
using namespace std::chrono_literals;

namespace {

// ---- the simulator's own variable table: name → (type name, writer) ----------------------
using Writer = std::function<void(const ControllerOutputs&, ByteWriter&)>;
struct OutputVar {
  const char* type;
  Writer write;
};

void vec6(ByteWriter& w, const std::array<double, 6>& v) {
  for (double x : v) w.f64(x);
}

const std::map<std::string, OutputVar>& output_table() {
  static const std::map<std::string, OutputVar> table = [] {
    std::map<std::string, OutputVar> t;
    t["timestamp"] = {"DOUBLE",
                      [](const ControllerOutputs& o, ByteWriter& w) { w.f64(o.timestamp); }};
    t["actual_q"] = {"VECTOR6D",
                     [](const ControllerOutputs& o, ByteWriter& w) { vec6(w, o.actual_q); }};
    t["actual_qd"] = {"VECTOR6D",
                      [](const ControllerOutputs& o, ByteWriter& w) { vec6(w, o.actual_qd); }};
    t["target_q"] = {"VECTOR6D",
                     [](const ControllerOutputs& o, ByteWriter& w) { vec6(w, o.target_q); }};
    t["target_qd"] = {"VECTOR6D",
                      [](const ControllerOutputs& o, ByteWriter& w) { vec6(w, o.target_qd); }};
    t["actual_current"] = {
        "VECTOR6D", [](const ControllerOutputs& o, ByteWriter& w) { vec6(w, o.actual_current); }};
    t["actual_TCP_pose"] = {
        "VECTOR6D", [](const ControllerOutputs& o, ByteWriter& w) { vec6(w, o.actual_tcp_pose); }};
    t["actual_TCP_force"] = {
        "VECTOR6D", [](const ControllerOutputs& o, ByteWriter& w) { vec6(w, o.actual_tcp_force); }};
    t["robot_mode"] = {"INT32",
                       [](const ControllerOutputs& o, ByteWriter& w) { w.i32(o.robot_mode); }};
    t["safety_mode"] = {"INT32",
                        [](const ControllerOutputs& o, ByteWriter& w) { w.i32(o.safety_mode); }};
    t["safety_status"] = {
        "INT32", [](const ControllerOutputs& o, ByteWriter& w) { w.i32(o.safety_status); }};
    t["runtime_state"] = {
        "UINT32", [](const ControllerOutputs& o, ByteWriter& w) { w.u32(o.runtime_state); }};
    t["robot_status_bits"] = {
        "UINT32", [](const ControllerOutputs& o, ByteWriter& w) { w.u32(o.robot_status_bits); }};
    t["safety_status_bits"] = {
        "UINT32", [](const ControllerOutputs& o, ByteWriter& w) { w.u32(o.safety_status_bits); }};
    t["speed_scaling"] = {
        "DOUBLE", [](const ControllerOutputs& o, ByteWriter& w) { w.f64(o.speed_scaling); }};
    t["target_speed_fraction"] = {"DOUBLE", [](const ControllerOutputs& o, ByteWriter& w) {
                                    w.f64(o.target_speed_fraction);
                                  }};
    t["joint_mode"] = {"VECTOR6INT32", [](const ControllerOutputs& o, ByteWriter& w) {
                         for (int32_t x : o.joint_mode) w.i32(x);
                       }};
    t["actual_digital_input_bits"] = {"UINT64", [](const ControllerOutputs& o, ByteWriter& w) {
                                        w.u64(o.actual_digital_input_bits);
                                      }};
    for (size_t i = 0; i < 48; ++i) {
      t["output_int_register_" + std::to_string(i)] = {
          "INT32",
          [i](const ControllerOutputs& o, ByteWriter& w) { w.i32(o.output_int_register[i]); }};
      t["output_double_register_" + std::to_string(i)] = {
          "DOUBLE",
          [i](const ControllerOutputs& o, ByteWriter& w) { w.f64(o.output_double_register[i]); }};
    }
    return t;
  }();
  return table;
}

// Inputs: name → (type name, byte size, reader into ControllerInputs).
using Reader = std::function<void(ByteReader&, ControllerInputs*)>;
struct InputVar {
  const char* type;
  size_t size;
  Reader read;
};

const std::map<std::string, InputVar>& input_table() {
  static const std::map<std::string, InputVar> table = [] {
    std::map<std::string, InputVar> t;
    for (size_t i = 0; i < 48; ++i) {
      t["input_int_register_" + std::to_string(i)] = {
          "INT32", 4,
          [i](ByteReader& r, ControllerInputs* in) { in->input_int_register[i] = r.i32(); }};
      t["input_double_register_" + std::to_string(i)] = {
          "DOUBLE", 8,
          [i](ByteReader& r, ControllerInputs* in) { in->input_double_register[i] = r.f64(); }};
    }
    t["input_bit_registers0_to_31"] = {"UINT32", 4, [](ByteReader& r, ControllerInputs* in) {
                                         in->input_bit_registers0_to_31 = r.u32();
                                       }};
    t["speed_slider_mask"] = {
        "UINT32", 4, [](ByteReader& r, ControllerInputs* in) { in->speed_slider_mask = r.u32(); }};
    t["speed_slider_fraction"] = {"DOUBLE", 8, [](ByteReader& r, ControllerInputs* in) {
                                    in->speed_slider_fraction = r.f64();
                                  }};
    return t;
  }();
  return table;
}

std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

/// Package with header: uint16 size, uint8 type.
std::vector<uint8_t> package(uint8_t type, const std::vector<uint8_t>& body) {
  ByteWriter w;
  w.u16(static_cast<uint16_t>(body.size() + 3));
  w.u8(type);
  w.bytes(body.data(), body.size());
  return w.take();
}

std::vector<uint8_t> text_body(int protocol, const std::string& msg, const std::string& src,
                               uint8_t level) {
  ByteWriter w;
  if (protocol >= 2) {
    const std::string m = msg.substr(0, 255), s = src.substr(0, 255);
    w.u8(static_cast<uint8_t>(m.size()));
    w.bytes(m);
    w.u8(static_cast<uint8_t>(s.size()));
    w.bytes(s);
    w.u8(level);
  } else {
    w.u8(level);
    w.bytes(msg);
  }
  return w.take();
}

}  // namespace

struct RtdeServer::Client {
  net::Socket socket;
  std::vector<uint8_t> buf;
  int protocol = 0;  // 0 until a version is accepted
  bool started = false;
  std::vector<std::string> outputs;
  uint8_t output_recipe = 0;
  double frequency = 0;
  double accumulator = 0;
  struct Input {
    std::vector<std::string> names;
    size_t size = 0;
  };
  std::map<uint8_t, Input> inputs;
  bool closing = false;

  void send(uint8_t type, const std::vector<uint8_t>& body) {
    if (!net::write_all(socket, package(type, body), 50ms)) closing = true;
  }
};

RtdeServer::RtdeServer(const std::string& host, uint16_t port, std::array<uint32_t, 4> version,
                       double cycle_hz, int max_protocol)
    : listener_(net::Listener::bind(host, port)),
      version_(version),
      cycle_hz_(cycle_hz),
      max_frequency_(version[0] >= 5 ? 500.0 : 125.0),
      max_protocol_(max_protocol) {}

RtdeServer::~RtdeServer() = default;

void RtdeServer::fds(std::vector<int>* out) const {
  out->push_back(listener_.fd());
  for (const auto& c : clients_) out->push_back(c->socket.fd());
}

void RtdeServer::release_inputs(const Client& c) {
  for (auto it = input_owner_.begin(); it != input_owner_.end();)
    it = it->second == &c ? input_owner_.erase(it) : std::next(it);
}

void RtdeServer::service(ControllerInputs* inputs) {
  for (net::Socket s = listener_.accept(); s.valid(); s = listener_.accept()) {
    auto c = std::make_unique<Client>();
    c->socket = std::move(s);
    clients_.push_back(std::move(c));
    ++counters_.clients_accepted;
  }
  for (auto& cp : clients_) {
    Client& c = *cp;
    net::IoResult r;
    while ((r = net::read_available(c.socket, &c.buf)) == net::IoResult::kOk) {
    }
    if (r == net::IoResult::kClosed || r == net::IoResult::kError) c.closing = true;
    size_t pos = 0;
    while (!c.closing && c.buf.size() - pos >= 3) {
      ByteReader h(c.buf.data() + pos, 3);
      const uint16_t size = h.u16();
      const uint8_t type = h.u8();
      if (size < 3) {  // cannot find the next package boundary: drop the client
        ++counters_.requests_rejected;
        c.closing = true;
        break;
      }
      if (c.buf.size() - pos < size) break;
      handle(c, type, c.buf.data() + pos + 3, size - 3u, inputs);
      pos += size;
    }
    c.buf.erase(c.buf.begin(), c.buf.begin() + static_cast<long>(std::min(pos, c.buf.size())));
  }
  for (auto it = clients_.begin(); it != clients_.end();) {
    if ((*it)->closing) {
      release_inputs(**it);
      it = clients_.erase(it);
    } else {
      ++it;
    }
  }
}

void RtdeServer::handle(Client& c, uint8_t type, const uint8_t* p, size_t n,
                        ControllerInputs* inputs) {
  ByteReader r(p, n);
  auto reply_u8 = [&c, type](bool v) { c.send(type, {static_cast<uint8_t>(v ? 1 : 0)}); };
  auto error_text = [this, &c](const std::string& m) {
    ++counters_.requests_rejected;
    if (c.protocol > 0) c.send('M', text_body(c.protocol, m, "RTDE", 1));
  };
  switch (type) {
    case 'V': {
      const uint16_t v = r.u16();
      const bool ok = r.ok() && r.remaining() == 0 && v >= 1 && v <= max_protocol_;
      if (ok) c.protocol = v;
      else ++counters_.requests_rejected;
      reply_u8(ok);
      return;
    }
    case 'v': {
      ByteWriter w;
      for (uint32_t x : version_) w.u32(x);
      c.send('v', w.take());
      return;
    }
    case 'O': {
      const int proto = c.protocol == 0 ? 1 : c.protocol;
      const double f = proto >= 2 ? r.f64() : max_frequency_;
      const std::vector<std::string> names = split_names(r.rest());
      ByteWriter w;
      if (!r.ok() || c.started || !(f >= 0 && f <= max_frequency_)) {
        // Refused: recipe id 0 and no types, plus a reason as text.
        if (proto >= 2) w.u8(0);
        c.send('O', w.take());
        error_text(c.started
                       ? "RTDE: output setup while synchronizing"
                       : "RTDE: output frequency " + std::to_string(f) + " Hz is outside 0.." +
                             std::to_string(static_cast<int>(max_frequency_)));
        return;
      }
      std::vector<std::string> types;
      bool all_found = true;
      for (const auto& name : names) {
        auto it = output_table().find(name);
        all_found = all_found && it != output_table().end();
        types.push_back(it == output_table().end() ? "NOT_FOUND" : it->second.type);
      }
      if (all_found) {
        c.outputs = names;
        c.output_recipe = 1;
        c.frequency = f == 0 ? max_frequency_ : f;
      } else {
        ++counters_.requests_rejected;
      }
      if (proto >= 2) w.u8(all_found ? c.output_recipe : 0);
      w.bytes(join(types));
      c.send('O', w.take());
      return;
    }
    case 'I': {
      const std::vector<std::string> names = split_names(r.rest());
      std::vector<std::string> types;
      size_t size = 0;
      bool ok = !names.empty();
      for (const auto& name : names) {
        auto it = input_table().find(name);
        auto owner = input_owner_.find(name);
        if (it == input_table().end()) {
          types.push_back("NOT_FOUND");
          ok = false;
        } else if (owner != input_owner_.end() && owner->second != &c) {
          types.push_back("IN_USE");
          ok = false;
        } else {
          types.push_back(it->second.type);
          size += it->second.size;
        }
      }
      uint8_t id = 0;
      if (ok) {
        id = next_input_recipe_++;
        if (next_input_recipe_ == 0) next_input_recipe_ = 1;
        c.inputs[id] = Client::Input{names, size};
        for (const auto& name : names) input_owner_[name] = &c;
      } else {
        ++counters_.requests_rejected;
      }
      ByteWriter w;
      w.u8(id);
      w.bytes(join(types));
      c.send('I', w.take());
      return;
    }
    case 'S': {
      const bool ok = !c.outputs.empty() || !c.inputs.empty();
      c.started = ok;
      c.accumulator = 1.0;  // first package on the next cycle
      reply_u8(ok);
      return;
    }
    case 'P':
      c.started = false;
      reply_u8(true);
      return;
    case 'U': {
      const uint8_t id = r.u8();
      auto it = c.inputs.find(id);
      if (!r.ok() || it == c.inputs.end() || r.remaining() != it->second.size) {
        error_text("RTDE: data package with unknown input recipe " + std::to_string(id) +
                   " or wrong size");
        return;
      }
      if (!c.started) return;  // inputs take effect only while synchronizing
      for (const auto& name : it->second.names) input_table().at(name).read(r, inputs);
      return;
    }
    case 'M': {
      const int proto = c.protocol == 0 ? 1 : c.protocol;
      std::string msg;
      if (proto >= 2) {
        msg = r.str(r.u8());
      } else {
        r.u8();
        msg = r.rest();
      }
      if (r.ok()) received_messages_.push_back(msg);
      return;
    }
    default: error_text("RTDE: unknown package type " + std::to_string(type));
  }
}

void RtdeServer::tick(const ControllerOutputs& out) {
  for (auto& cp : clients_) {
    Client& c = *cp;
    if (!c.started || c.outputs.empty() || c.closing) continue;
    c.accumulator += c.frequency / cycle_hz_;
    if (c.accumulator < 1.0 - 1e-9) continue;
    c.accumulator -= 1.0;
    if (c.accumulator > 1.0) c.accumulator = 0;  // never send bursts: newest data only
    ByteWriter w;
    if (c.protocol >= 2) w.u8(c.output_recipe);
    for (const auto& name : c.outputs) output_table().at(name).write(out, w);
    c.send('U', w.take());
    ++counters_.packages_sent;
  }
}

void RtdeServer::broadcast_text(const std::string& message, const std::string& source,
                                uint8_t level) {
  for (auto& c : clients_)
    if (c->protocol > 0 && !c->closing)
      c->send('M', text_body(c->protocol, message, source, level));
}

}  // namespace harc::ur_sim
