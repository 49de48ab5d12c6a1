# CAN bridge: DDS-free core libraries (transports, CANopen master, device file) and the
# can_bridge component.
harc_library(harc_can_transport ALIAS harc::can_transport
  SOURCES
    src/frame.cpp
    src/cannelloni.cpp
    src/posix_io.cpp
    src/transport.cpp
    src/udp_transport.cpp
    src/tcp_transport.cpp
    src/socketcan_transport.cpp
    src/transport_pump.cpp
  DEPS Threads::Threads)

foreach(t frame cannelloni transport transport_pump)
  harc_test(can_${t}_test SOURCES test/${t}_test.cpp DEPS harc::can_transport)
endforeach()
harc_test(can_socketcan_test SOURCES test/socketcan_transport_test.cpp DEPS harc::can_transport)

harc_library(harc_canopen ALIAS harc::canopen
  SOURCES
    src/canopen.cpp
    src/sdo_client.cpp
    src/cia402.cpp
    src/pdo.cpp
    src/encoder.cpp
    src/device_file.cpp
    src/node_manager.cpp
    src/torque_supervisor.cpp
    src/bus_monitor.cpp
    src/walker_drives.cpp
  DEPS harc::can_transport yaml-cpp)

foreach(t canopen sdo_client cia402 pdo device_file bus_monitor node_manager torque_supervisor)
  harc_test(can_${t}_test SOURCES test/${t}_test.cpp DEPS harc::canopen)
endforeach()
# Runs the master against the simulated bus (tools/sim/walker_can) on simulated time.
harc_test(can_walker_drives_test SOURCES test/walker_drives_test.cpp DEPS harc::canopen harc::walker_can_sim)

# libFuzzer on everything the bridge reads from outside: cannelloni packets and streams, frames
# into a running master, device-file text (HARC_FUZZ builds only: tools/run-fuzzers).
harc_fuzzer(can_input_fuzz SOURCES test/fuzz_can_input.cpp DEPS harc::canopen)
# The stateful path: a fuzzed stream of time steps, commands, service calls, forged frames and
# simulator faults into a running WalkerDrives, with safety and boundedness invariants.
harc_fuzzer(can_walker_drives_fuzz SOURCES test/fuzz_walker_drives.cpp CORPUS test/fuzz_corpus/can_walker_drives
  DEPS harc::canopen harc::walker_can_sim)

# Core values <-> IDL messages, shared by the bridge and the ZeroMQ facade.
harc_library(harc_can_msg_conversion ALIAS harc::can_msg_conversion
  SOURCES src/msg_conversion.cpp
  DEPS harc::canopen harc::runtime)

harc_component(can_bridge
  SOURCES src/can_bridge_component.cpp
  DEPS harc::can_msg_conversion)

# Optional ZeroMQ compatibility facade (the old BeagleBone services over REQ/REP + PUB).
if(HARC_ZMQ)
  harc_component(can_zmq_facade
    SOURCES src/zmq_facade_component.cpp src/zmq_protocol.cpp
    DEPS harc::can_msg_conversion PkgConfig::ZMQ)
  harc_test(can_zmq_protocol_test SOURCES test/zmq_protocol_test.cpp src/zmq_protocol.cpp DEPS harc::canopen)
endif()
