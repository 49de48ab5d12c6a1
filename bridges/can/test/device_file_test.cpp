#include "harc/can/device_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "harc/can/error.hpp"

namespace harc::can {
namespace {

std::string shipped_text() {
  std::ifstream in("deploy/walker/walker_can.yaml");  // tests run from the source root
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "fixture text not found: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string error_of(const std::string& text) {
  try {
    parse_device_file(text, "walker_can.yaml");
  } catch (const DeviceFileError& e) {
    return e.what();
  }
  return "";
}

TEST(DeviceFile, ShippedFileLoads) {
  const DeviceConfig c = load_device_file("deploy/walker/walker_can.yaml");
  EXPECT_EQ(c.transport, "udp-bus:127.0.0.1:20000/8");
  EXPECT_EQ(c.master_node_id, 127);
  EXPECT_EQ(c.sync_period, std::chrono::milliseconds(10));
  EXPECT_EQ(c.watchdog, std::chrono::milliseconds(50));
  EXPECT_EQ(c.watchdog_stop, WatchdogStop::kQuickStop);
  EXPECT_EQ(c.drives[0].label, "right");
  EXPECT_EQ(c.drives[0].node_id, 1);
  EXPECT_EQ(c.drives[1].node_id, 2);
  EXPECT_DOUBLE_EQ(c.drives[0].max_torque_nm, 0.8);
  ASSERT_EQ(c.drives[0].tpdos.size(), 2u);
  EXPECT_EQ(c.drives[0].tpdos[0].entries.size(), 3u);
  EXPECT_EQ(c.drives[0].tpdos[0].entries[1].index, 0x6064);
  EXPECT_TRUE(c.drives[0].tpdos[0].entries[1].is_signed);
  EXPECT_EQ(c.encoders[1].label, "rear_left");
  EXPECT_EQ(c.encoders[1].node_id, 4);
}

TEST(DeviceFile, MissingNodeNamesFileAndLine) {
  // Drop the left drive by renaming its label.
  const std::string text = replace(shipped_text(), "label: left", "label: lefty");
  const std::string e = error_of(text);
  // "walker_can.yaml:<line>:<col>: drives: missing node with label 'left'"
  const std::string head = "walker_can.yaml:";
  const std::string tail = ": drives: missing node with label 'left'";
  ASSERT_EQ(e.rfind(head, 0), 0u) << e;
  const auto at = e.find(tail);
  ASSERT_NE(at, std::string::npos) << e;
  const std::string where = e.substr(head.size(), at - head.size());
  EXPECT_EQ(where.find_first_not_of("0123456789:"), std::string::npos) << e;
  EXPECT_EQ(std::count(where.begin(), where.end(), ':'), 1) << e;
}

TEST(DeviceFile, ImpossibleMappingsAreRejected) {
  std::string e =
      error_of(replace(shipped_text(), "map: [statusword, position_actual, torque_actual]}",
                       "map: [statusword, position_actual, velocity_actual, torque_actual]}"));
  EXPECT_NE(e.find("impossible mapping: 96 bits"), std::string::npos) << e;
  EXPECT_NE(e.find("drives.right.tpdo[0].map"), std::string::npos) << e;
  e = error_of(
      replace(shipped_text(), "map: [controlword, target_torque]}", "map: [controlword]}"));
  EXPECT_NE(e.find("no PDO carries target_torque"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "map: [controlword, target_torque]}",
                       "map: [controlword, \"0x6071:00/32\"]}"));
  EXPECT_NE(e.find("target_torque is 16 bits, not 32"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "map: [encoder_position]}", "map: [encoder_angle]}"));
  EXPECT_NE(e.find("unknown object 'encoder_angle'"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "{number: 2, transmission: 1, map: [velocity_actual]}",
                       "{number: 2, cob_id: 0x183, transmission: 1, map: [velocity_actual]}"));
  EXPECT_NE(e.find("COB-ID 0x183 also used"), std::string::npos) << e;
}

TEST(DeviceFile, BadValuesAndTyposAreRejected) {
  std::string e = error_of(replace(shipped_text(), "node_id: 2", "node_id: 1"));
  EXPECT_NE(e.find("node id 1 already used"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "node_id: 3", "node_id: 200"));
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "watchdog_ms: 50", "watchdog_ms: fifty"));
  EXPECT_NE(e.find("safety.watchdog_ms: expected a number, got 'fifty'"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "watchdog_ms: 50", "watchdogms: 50"));
  EXPECT_NE(e.find("safety.watchdogms: unknown key"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "watchdog_stop: quick_stop", "watchdog_stop: brake"));
  EXPECT_NE(e.find("'brake' is not"), std::string::npos) << e;
  e = error_of(
      replace(shipped_text(), "transport: udp-bus:127.0.0.1:20000/8", "transport: carrier-pigeon"));
  EXPECT_NE(e.find("bus.transport"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "reject_torque_nm: 5.0", "reject_torque_nm: 0.5"));
  EXPECT_NE(e.find("must be at least max_torque_nm"), std::string::npos) << e;
  e = error_of("bus: [unclosed");
  EXPECT_NE(e.find("walker_can.yaml:"), std::string::npos) << e;
  e = error_of("bus:\n  transport: udp-bus:127.0.0.1:20000\n");
  EXPECT_NE(e.find("drives: missing"), std::string::npos) << e;
  EXPECT_THROW(load_device_file("/nonexistent/walker_can.yaml"), DeviceFileError);
}

TEST(DeviceFile, MessagesNameFileLineColumnAndField) {
  EXPECT_EQ(error_of(replace(shipped_text(), "node_id: 3", "node_id: 200")),
            "walker_can.yaml:59:14: encoders.rear_right.node_id: 200 is out of range [1, 127]");
  EXPECT_EQ(error_of(replace(shipped_text(), "watchdog_ms: 50", "watchdog_ms: fifty")),
            "walker_can.yaml:19:16: safety.watchdog_ms: expected a number, got 'fifty'");
  EXPECT_EQ(error_of(replace(shipped_text(), "reject_torque_nm: 5.0", "reject_torque_nm: 0.5")),
            "walker_can.yaml:27:23: drives.right.reject_torque_nm: must be at least max_torque_nm");
  // Left out, a value takes its default; a check it then fails points at its map.
  EXPECT_EQ(error_of(replace(
                shipped_text(),
                "    heartbeat_ms: 20\n    heartbeat_timeout_ms: 60\n    quick_stop_option: 2",
                "    heartbeat_ms: 70\n    quick_stop_option: 2")),
            "walker_can.yaml:23:5: drives.right.heartbeat_timeout_ms: must exceed heartbeat_ms");
}

TEST(DeviceFile, IntegersAreDecimalOrHexAndNeverQuoted) {
  // A COB-ID in hex, as in the CANopen tables; 010 is ten (YAML 1.2), not octal eight.
  const DeviceConfig c = parse_device_file(
      replace(replace(shipped_text(), "{number: 2, transmission: 1, map: [velocity_actual]}",
                      "{number: 2, cob_id: 0x2A1, transmission: 010, map: [velocity_actual]}"),
              "emcy_history: 8", "emcy_history: 0x10"),
      "walker_can.yaml");
  EXPECT_EQ(c.drives[0].tpdos[1].cob_id, 0x2A1u);
  EXPECT_EQ(c.drives[0].tpdos[1].transmission_type, 10);
  EXPECT_EQ(c.emcy_history, 16);
  std::string e = error_of(replace(shipped_text(), "node_id: 3", "node_id: 3.5"));
  EXPECT_NE(e.find("encoders.rear_right.node_id: expected an integer, got '3.5'"),
            std::string::npos)
      << e;
  e = error_of(replace(shipped_text(), "node_id: 3", "node_id: \"3\""));
  EXPECT_NE(e.find("expected an integer"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "counts_per_rev: 4096", "counts_per_rev: \"4096\""));
  EXPECT_NE(e.find("encoders.rear_right.counts_per_rev: expected a number"), std::string::npos)
      << e;
  e = error_of(replace(shipped_text(), "counts_per_rev: 4096", "counts_per_rev: .inf"));
  EXPECT_NE(e.find("encoders.rear_right.counts_per_rev: must be finite"), std::string::npos) << e;
}

// Only a regular file of bounded size is read: the bridge must neither hang on a FIFO nor
// fill its memory from /dev/zero.
TEST(DeviceFile, LoadRefusesDevicesAndFifos) {
  auto load_error = [](const std::string& path) -> std::string {
    try {
      load_device_file(path);
    } catch (const DeviceFileError& e) {
      return e.what();
    }
    return "(no DeviceFileError)";
  };
  EXPECT_EQ(load_error("/dev/zero"), "/dev/zero: not a regular file");
  char dir[] = "/tmp/harc_device_file_testXXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string fifo = std::string(dir) + "/walker_can.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(load_error(fifo), fifo + ": not a regular file");  // no writer: must not block
  std::remove(fifo.c_str());
  ::rmdir(dir);
  EXPECT_NE(
      load_error("/nonexistent/walker_can.yaml").find("/nonexistent/walker_can.yaml: cannot read"),
      std::string::npos);
}

TEST(DeviceFile, ObjectTable) {
  EXPECT_EQ(find_object("statusword")->index, 0x6041);
  EXPECT_EQ(find_object(0x6030, 1)->bits, 16);
  EXPECT_FALSE(find_object("nope"));
}

}  // namespace
}  // namespace harc::can
