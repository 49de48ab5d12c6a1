# Deployment files, DDS discovery profiles and the process supervisor behind `harc launch`.
harc_library(harc_launch ALIAS harc::launch
  SOURCES src/deployment.cpp src/dds_profile.cpp src/supervisor.cpp src/launch_plan.cpp
    src/line_splitter.cpp src/runtime_dir.cpp src/systemd_unit.cpp
    src/agent.cpp src/agent_protocol.cpp
  DEPS yaml-cpp)

harc_test(deployment_test SOURCES test/deployment_test.cpp DEPS harc::launch)
# Loads the generated XML into Fast DDS's own parser: the profile must mean what it says.
harc_test(dds_profile_test SOURCES test/dds_profile_test.cpp DEPS harc::launch fastrtps)
harc_test(supervisor_test SOURCES test/supervisor_test.cpp DEPS harc::launch TIMEOUT 60)
harc_test(launch_plan_test SOURCES test/launch_plan_test.cpp DEPS harc::launch)
harc_test(line_splitter_test SOURCES test/line_splitter_test.cpp DEPS harc::launch)
harc_test(runtime_dir_test SOURCES test/runtime_dir_test.cpp DEPS harc::launch)
harc_fuzzer(deployment_fuzz SOURCES fuzz/deployment_fuzz.cpp DEPS harc::launch CORPUS ../../deploy
  ARGS -max_len=8192)
harc_test(systemd_unit_test SOURCES test/systemd_unit_test.cpp DEPS harc::launch)
harc_test(agent_test SOURCES test/agent_test.cpp DEPS harc::launch TIMEOUT 60)
