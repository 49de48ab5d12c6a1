#include "harc/can/device_file.hpp"

#include <harc/base/yaml.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "harc/can/error.hpp"
#include "harc/can/transport.hpp"

namespace harc::can {

const std::vector<MappableObject>& mappable_objects() {
  static const std::vector<MappableObject> table = {
      {"controlword", 0x6040, 0, 16, false},    {"statusword", 0x6041, 0, 16, false},
      {"target_torque", 0x6071, 0, 16, true},   {"torque_actual", 0x6077, 0, 16, true},
      {"position_actual", 0x6064, 0, 32, true}, {"velocity_actual", 0x606C, 0, 32, true},
      {"modes_display", 0x6061, 0, 8, true},    {"encoder_position", 0x6004, 0, 32, false},
      {"encoder_speed", 0x6030, 1, 16, true},
  };
  return table;
}

std::optional<MappableObject> find_object(const std::string& name) {
  for (const auto& o : mappable_objects()) {
    if (name == o.name) return o;
  }
  return std::nullopt;
}

std::optional<MappableObject> find_object(uint16_t index, uint8_t sub) {
  for (const auto& o : mappable_objects()) {
    if (o.index == index && o.sub == sub) return o;
  }
  return std::nullopt;
}

namespace {

namespace yaml = harc::yaml;

// The reading (shapes, keys, integers, "file:line:col: path: why") is harc::yaml's; the
// device file's own checks fail at the node they are about, with the field named by label
// ("drives.right.tpdo[0].map") rather than by index.

// A value that may have been left out (its default then broke a cross-field check): the
// value itself, or else its map, named as the value.
yaml::Node value_or_map(const yaml::Node& map, const std::string& key) {
  if (const auto n = map.find(key)) return *n;
  return yaml::Node(map.raw(), map.file(), map.path().empty() ? key : map.path() + "." + key);
}

// A number (decimal, 0x… hex, exponent), finite, in [lo, hi].
double number(const yaml::Node& n, double lo, double hi) {
  const std::string& text = n.scalar();
  const auto v = n.is_quoted() ? std::nullopt : yaml::parse_double(text, true);
  if (!v) n.fail("expected a number, got '" + text + "'");
  if (!std::isfinite(*v)) n.fail("must be finite");
  if (*v < lo || *v > hi) {
    std::ostringstream s;
    s << text << " is out of range [" << lo << ", " << hi << "]";
    n.fail(s.str());
  }
  return *v;
}

double real(const yaml::Node& map, const char* key, double fallback, double lo, double hi) {
  const auto n = map.find(key);
  return n ? number(*n, lo, hi) : fallback;
}

// An integer (decimal or 0x… hex: `cob_id: 0x181`) in [lo, hi].
template <class T>
T integer(const yaml::Node& map, const char* key, T fallback, int64_t lo, int64_t hi) {
  return static_cast<T>(map.get_int(key, fallback, lo, hi));
}

Duration ms(const yaml::Node& map, const char* key, Duration fallback, double lo, double hi) {
  const double v = real(map, key, static_cast<double>(fallback.count()) / 1e6, lo, hi);
  return Duration(static_cast<int64_t>(std::llround(v * 1e6)));
}

PdoEntry parse_entry(const yaml::Node& n) {
  const std::string text = n.as_string();
  if (auto o = find_object(text)) return {o->index, o->sub, o->bits, o->is_signed};
  // "0xIIII:SS/BITS" for an object outside the table (must still be a known one).
  unsigned idx = 0, sub = 0, bits = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "0x%4x:%2x/%u%c", &idx, &sub, &bits, &tail) == 3) {
    auto o = find_object(static_cast<uint16_t>(idx), static_cast<uint8_t>(sub));
    if (!o) n.fail("object " + text + " is not one the walker bridge understands");
    if (o->bits != bits) {
      n.fail("impossible mapping: " + std::string(o->name) + " is " + std::to_string(o->bits) +
             " bits, not " + std::to_string(bits));
    }
    return {o->index, o->sub, o->bits, o->is_signed};
  }
  std::string names;
  for (const auto& o : mappable_objects()) names += std::string(names.empty() ? "" : ", ") + o.name;
  n.fail("unknown object '" + text + "' (known: " + names + ", or 0xIIII:SS/BITS)");
}

std::vector<PdoConfig> parse_pdos(const std::optional<yaml::Node>& list, bool transmit) {
  std::vector<PdoConfig> out;
  if (!list) return out;
  if (!list->is_sequence()) list->fail("expected a list of PDOs");
  std::set<int> numbers;
  const auto items = list->items();
  for (std::size_t i = 0; i < items.size(); ++i) {
    const yaml::Node& p = items[i];
    p.allow_keys({"number", "cob_id", "transmission", "inhibit_100us", "event_timer_ms", "map"});
    PdoConfig c;
    c.transmit = transmit;
    c.number = integer<int>(p, "number", static_cast<int>(i + 1), 1, 4);
    if (!numbers.insert(c.number).second) value_or_map(p, "number").fail("PDO number used twice");
    c.cob_id = integer<uint32_t>(p, "cob_id", 0, 0, 0x7FF);
    c.transmission_type = integer<uint8_t>(p, "transmission", 1, 0, 255);
    if (c.transmission_type > 240 && c.transmission_type < 254) {
      value_or_map(p, "transmission").fail("reserved transmission type (241..253)");
    }
    c.inhibit_100us = integer<uint16_t>(p, "inhibit_100us", 0, 0, 65535);
    c.event_timer_ms = integer<uint16_t>(p, "event_timer_ms", 0, 0, 65535);
    const yaml::Node map = p.at("map");
    if (!map.is_sequence() || map.size() == 0) map.fail("expected a non-empty list of objects");
    for (const auto& entry : map.items()) c.entries.push_back(parse_entry(entry));
    if (pdo_bits(c) > 64) {
      map.fail("impossible mapping: " + std::to_string(pdo_bits(c)) +
               " bits, a classic CAN PDO carries at most 64");
    }
    out.push_back(c);
  }
  return out;
}

bool maps(const std::vector<PdoConfig>& pdos, const char* name) {
  const auto o = *find_object(name);
  for (const auto& p : pdos) {
    for (const auto& e : p.entries) {
      if (e.index == o.index && e.sub == o.sub) return true;
    }
  }
  return false;
}

void require_mapped(const yaml::Node& at, const std::vector<PdoConfig>& pdos,
                    std::initializer_list<const char*> names) {
  for (const char* n : names) {
    if (!maps(pdos, n)) at.fail(std::string("impossible mapping: no PDO carries ") + n);
  }
}

// The entry of `list` with this label, named "<list>.<label>" in messages.
yaml::Node find_labelled(const yaml::Node& list, const std::string& label) {
  if (!list.is_sequence()) list.fail("expected a list");
  for (const auto& item : list.items()) {
    if (!item.is_map()) continue;
    const auto l = item.find("label");
    if (l && l->is_scalar() && l->scalar() == label) {
      return yaml::Node(item.raw(), item.file(), list.path() + "." + label);
    }
  }
  list.fail("missing node with label '" + label + "'");
}

DeviceConfig parse_root(const yaml::Node& root) {
  root.allow_keys({"bus", "master", "safety", "drives", "encoders"});
  DeviceConfig c;
  c.source = root.file();

  const yaml::Node bus = root.at("bus");
  bus.allow_keys({"transport", "bitrate"});
  c.transport = bus.get_string("transport", c.transport);
  try {
    parse_transport_uri(c.transport);
  } catch (const TransportError& e) {
    value_or_map(bus, "transport").fail(e.what());
  }
  c.bitrate = integer<uint32_t>(bus, "bitrate", c.bitrate, 10000, 1000000);

  const yaml::Node master = root.find("master").value_or(
      yaml::Node(YAML::Node(YAML::NodeType::Map), root.file(), "master"));
  master.allow_keys({"node_id", "sync_period_ms", "heartbeat_ms", "heartbeat_timeout_ms",
                     "sdo_timeout_ms", "sdo_retries", "boot_retry_ms"});
  c.master_node_id = integer<uint8_t>(master, "node_id", c.master_node_id, 1, 127);
  c.sync_period = ms(master, "sync_period_ms", c.sync_period, 0.5, 1000);
  c.master_heartbeat = ms(master, "heartbeat_ms", c.master_heartbeat, 10, 10000);
  c.master_heartbeat_timeout =
      ms(master, "heartbeat_timeout_ms", c.master_heartbeat_timeout, 10, 65535);
  if (c.master_heartbeat_timeout <= c.master_heartbeat) {
    value_or_map(master, "heartbeat_timeout_ms")
        .fail("must exceed master.heartbeat_ms, or drives see the bridge as lost between beats");
  }
  c.sdo_timeout = ms(master, "sdo_timeout_ms", c.sdo_timeout, 1, 10000);
  c.sdo_retries = integer<int>(master, "sdo_retries", c.sdo_retries, 0, 10);
  c.boot_retry = ms(master, "boot_retry_ms", c.boot_retry, 10, 60000);

  const auto safety = root.find("safety");
  if (safety) {
    const yaml::Node& s = *safety;
    s.allow_keys({"watchdog_ms", "watchdog_stop", "emcy_history"});
    c.watchdog = ms(s, "watchdog_ms", c.watchdog, 5, 1000);
    const std::string stop = s.get_string("watchdog_stop", "quick_stop");
    if (stop == "zero_torque") c.watchdog_stop = WatchdogStop::kZeroTorque;
    else if (stop == "quick_stop") c.watchdog_stop = WatchdogStop::kQuickStop;
    else if (stop == "disable") c.watchdog_stop = WatchdogStop::kDisable;
    else
      value_or_map(s, "watchdog_stop")
          .fail("'" + stop + "' is not zero_torque, quick_stop or disable");
    c.emcy_history = integer<int>(s, "emcy_history", c.emcy_history, 1, 100);
  }
  if (c.watchdog < c.sync_period) {
    (safety ? value_or_map(*safety, "watchdog_ms") : value_or_map(root, "safety.watchdog_ms"))
        .fail("must be at least master.sync_period_ms");
  }

  std::map<int, std::string> used_ids;
  std::map<uint32_t, std::string> used_cobs;
  auto claim_node = [&](const yaml::Node& at, uint8_t id) {
    if (id == c.master_node_id) at.fail("node id " + std::to_string(id) + " is the master's");
    auto [it, fresh] = used_ids.emplace(id, at.path());
    if (!fresh) at.fail("node id " + std::to_string(id) + " already used by " + it->second);
  };
  auto claim_cobs = [&](const yaml::Node& at, const std::vector<PdoConfig>& pdos, uint8_t node) {
    for (const auto& p : pdos) {
      const uint32_t cob = pdo_cob_id(p, node);
      auto [it, fresh] = used_cobs.emplace(cob, at.path());
      if (!fresh) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "0x%03X", cob);
        at.fail(std::string("impossible mapping: COB-ID ") + buf + " also used by " + it->second);
      }
    }
  };
  auto hb = [&](const yaml::Node& n, Duration& period, Duration& timeout) {
    period = ms(n, "heartbeat_ms", period, 1, 65535);
    timeout = ms(n, "heartbeat_timeout_ms", timeout, 1, 65535);
    if (timeout <= period) value_or_map(n, "heartbeat_timeout_ms").fail("must exceed heartbeat_ms");
  };

  const yaml::Node drives = root.at("drives");
  const char* drive_labels[2] = {"right", "left"};
  for (int i = 0; i < 2; ++i) {
    const yaml::Node d = find_labelled(drives, drive_labels[i]);
    d.allow_keys({"label", "node_id", "rated_torque_nm", "max_torque_nm", "reject_torque_nm",
                  "slew_nm_per_s", "counts_per_rad", "direction", "heartbeat_ms",
                  "heartbeat_timeout_ms", "quick_stop_option", "abort_connection_option", "rpdo",
                  "tpdo"});
    DriveConfig& dc = c.drives[i];
    dc.label = drive_labels[i];
    const yaml::Node node_id = d.at("node_id");
    dc.node_id = static_cast<uint8_t>(node_id.as_int(1, 127));
    claim_node(node_id, dc.node_id);
    dc.rated_torque_nm = real(d, "rated_torque_nm", dc.rated_torque_nm, 1e-3, 1000);
    dc.max_torque_nm = real(d, "max_torque_nm", dc.max_torque_nm, 0, 1000);
    dc.reject_torque_nm = real(d, "reject_torque_nm", dc.reject_torque_nm, 0, 1000);
    if (dc.max_torque_nm > dc.rated_torque_nm * 32.767) {
      value_or_map(d, "max_torque_nm")
          .fail("not representable as per-mille of rated torque in 0x6071 (int16)");
    }
    if (dc.reject_torque_nm < dc.max_torque_nm) {
      value_or_map(d, "reject_torque_nm").fail("must be at least max_torque_nm");
    }
    dc.slew_nm_per_s = real(d, "slew_nm_per_s", dc.slew_nm_per_s, 1e-3, 1e6);
    dc.counts_per_rad = real(d, "counts_per_rad", dc.counts_per_rad, 1e-3, 1e9);
    dc.direction = integer<int8_t>(d, "direction", 1, -1, 1);
    if (dc.direction == 0) value_or_map(d, "direction").fail("must be 1 or -1");
    hb(d, dc.heartbeat_period, dc.heartbeat_timeout);
    dc.quick_stop_option =
        integer<int16_t>(d, "quick_stop_option", dc.quick_stop_option, -32768, 32767);
    dc.abort_connection_option =
        integer<int16_t>(d, "abort_connection_option", dc.abort_connection_option, -32768, 32767);
    dc.rpdos = parse_pdos(d.find("rpdo"), false);
    dc.tpdos = parse_pdos(d.find("tpdo"), true);
    require_mapped(value_or_map(d, "rpdo"), dc.rpdos, {"controlword", "target_torque"});
    require_mapped(value_or_map(d, "tpdo"), dc.tpdos, {"statusword", "position_actual"});
    for (const auto& p : dc.rpdos) {
      for (const auto& e : p.entries) {
        if (e.index != 0x6040 && e.index != 0x6071) {
          value_or_map(d, "rpdo").fail(
              "impossible mapping: the master writes only controlword and target_torque");
        }
      }
    }
    claim_cobs(d, dc.rpdos, dc.node_id);
    claim_cobs(d, dc.tpdos, dc.node_id);
  }

  const yaml::Node encoders = root.at("encoders");
  const char* enc_labels[2] = {"rear_right", "rear_left"};
  for (int i = 0; i < 2; ++i) {
    const yaml::Node e = find_labelled(encoders, enc_labels[i]);
    e.allow_keys({"label", "node_id", "counts_per_rev", "direction", "heartbeat_ms",
                  "heartbeat_timeout_ms", "tpdo"});
    EncoderConfig& ec = c.encoders[i];
    ec.label = enc_labels[i];
    const yaml::Node node_id = e.at("node_id");
    ec.node_id = static_cast<uint8_t>(node_id.as_int(1, 127));
    claim_node(node_id, ec.node_id);
    ec.counts_per_rev = real(e, "counts_per_rev", ec.counts_per_rev, 1, 1e9);
    ec.direction = integer<int8_t>(e, "direction", 1, -1, 1);
    if (ec.direction == 0) value_or_map(e, "direction").fail("must be 1 or -1");
    hb(e, ec.heartbeat_period, ec.heartbeat_timeout);
    ec.tpdos = parse_pdos(e.find("tpdo"), true);
    require_mapped(value_or_map(e, "tpdo"), ec.tpdos, {"encoder_position"});
    claim_cobs(e, ec.tpdos, ec.node_id);
  }
  return c;
}

// Runs one read; every error leaves as a DeviceFileError with harc::yaml's text.
template <class F>
DeviceConfig reading(const std::string& source, F&& read) {
  try {
    return read();
  } catch (const DeviceFileError&) {
    throw;
  } catch (const ConfigError& e) {
    throw DeviceFileError(e.what());
  } catch (const YAML::Exception& e) {  // not expected from harc::yaml; never let one out
    throw DeviceFileError(source + ": " + e.what());
  }
}

}  // namespace

DeviceConfig parse_device_file(const std::string& yaml_text, const std::string& source) {
  return reading(source, [&] { return parse_root(yaml::load_string(yaml_text, source)); });
}

DeviceConfig load_device_file(const std::string& path) {
  return reading(path, [&] { return parse_root(yaml::load_file(path)); });
}

}  // namespace harc::can
