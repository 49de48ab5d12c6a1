# The CAN bridge against hostile peers (issue 12): forged error frames and EMCY, malformed
# packets, TCP and datagram floods, on loopback, against `harc run can_bridge` next to
# `harc run walker_can_sim`. The attacker is can_attacker.py (Debian's /usr/bin/python3).
if(NOT HARC_BUILD_TESTS)
  return()
endif()
harc_internal_executable(can_hostile_peers_test tests
  SOURCES can_hostile_peers_test.cpp
  DEPS harc::runtime harc::msgs GTest::gtest GTest::gtest_main)
target_compile_definitions(can_hostile_peers_test PRIVATE
  HARC_BINARY="$<TARGET_FILE:harc>"
  HARC_CAN_ATTACKER="${CMAKE_CURRENT_SOURCE_DIR}/can_attacker.py")
add_dependencies(can_hostile_peers_test harc harc_plugin_can_bridge harc_plugin_walker_can_sim)
add_test(NAME can_hostile_peers COMMAND can_hostile_peers_test)
set_tests_properties(can_hostile_peers PROPERTIES
  LABELS system RUN_SERIAL TRUE TIMEOUT 180 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
