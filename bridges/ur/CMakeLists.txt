# UR socket bridge: DDS-free protocol libraries + the ur_bridge component.
# Byte helpers and POSIX TCP, shared with the UR controller simulator (tools/sim/ur).
harc_library(harc_ur_io ALIAS harc::ur_io
  SOURCES src/tcp.cpp
  DEPS Threads::Threads)
# Codecs: RTDE, primary interface, External Control.
harc_library(harc_ur_protocol ALIAS harc::ur_protocol
  SOURCES src/rtde_codec.cpp src/primary_codec.cpp src/external_control.cpp src/robot_state.cpp
  DEPS harc::ur_io)
# Socket clients, External Control servers and the driver core (time passed in).
harc_library(harc_ur_driver ALIAS harc::ur_driver
  SOURCES src/rtde_client.cpp src/primary_client.cpp src/external_control_server.cpp
          src/control_script.cpp src/motion_supervisor.cpp src/ur_driver.cpp
  DEPS harc::ur_protocol)

harc_test(ur_rtde_codec_test SOURCES test/rtde_codec_test.cpp DEPS harc::ur_protocol)
harc_test(ur_primary_codec_test SOURCES test/primary_codec_test.cpp DEPS harc::ur_protocol)
harc_test(ur_external_control_test SOURCES test/external_control_test.cpp DEPS harc::ur_protocol)
harc_test(ur_tcp_test SOURCES test/tcp_test.cpp DEPS harc::ur_io)
harc_test(ur_external_control_server_test SOURCES test/external_control_server_test.cpp
  DEPS harc::ur_driver)
harc_test(ur_motion_supervisor_test SOURCES test/motion_supervisor_test.cpp DEPS harc::ur_driver)
# UrDriver against the controller simulator over loopback TCP.
harc_test(ur_driver_test SOURCES test/ur_driver_test.cpp DEPS harc::ur_driver harc::ur_sim_core TIMEOUT 120)
# libFuzzer on the RTDE and primary-interface parsers (HARC_FUZZ builds only: tools/run-fuzzers).
harc_fuzzer(ur_rtde_fuzz SOURCES fuzz/rtde_fuzz.cpp DEPS harc::ur_protocol ARGS -max_len=4096)
harc_fuzzer(ur_primary_fuzz SOURCES fuzz/primary_fuzz.cpp DEPS harc::ur_protocol ARGS -max_len=4096)
# The stateful path: a fuzzed byte stream into a running UrDriver (bounds checked per poll).
harc_fuzzer(ur_driver_stream_fuzz SOURCES fuzz/ur_driver_stream_fuzz.cpp DEPS harc::ur_driver
  CORPUS fuzz/corpus/ur_driver_stream ARGS -max_len=4096)

# The DDS shell: topics and parameters onto UrDriver.
harc_component(ur_bridge SOURCES src/ur_bridge_component.cpp DEPS harc::ur_driver harc::msgs)
