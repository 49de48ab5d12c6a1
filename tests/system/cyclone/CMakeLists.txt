# Interop with a second, independent DDS implementation: Eclipse Cyclone DDS 0.10, the
# family ROS 2's rmw_cyclonedds ships (Debian's cyclonedds-dev and cyclonedds-tools, a
# test-only dependency). cyclone_peer is plain C on libddsc; its types come from Cyclone's
# own idlc: the ROS 2 layouts of ros2_types.idl, and harc's idl/system.idl as it is.
find_package(CycloneDDS CONFIG QUIET)
find_program(HARC_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT HARC_IDLC)
  message(WARNING "Cyclone DDS not found (cyclonedds-dev, cyclonedds-tools): the test "
                  "cyclone_interop_system will fail. `tools/install-deps full --tests` installs it.")
  add_test(NAME cyclone_interop_system
    COMMAND sh -c "echo 'FAIL: Cyclone DDS was not found when this build was configured: apt-get install cyclonedds-dev cyclonedds-tools (tools/install-deps full --tests), then re-run cmake'; exit 1")
  set_tests_properties(cyclone_interop_system PROPERTIES LABELS system)
  return()
endif()
enable_language(C)

set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${gen})
set(harc_idl ${PROJECT_SOURCE_DIR}/idl)
add_custom_command(
  OUTPUT ${gen}/ros2_types.c ${gen}/ros2_types.h
  COMMAND ${HARC_IDLC} -o ${gen} ${CMAKE_CURRENT_SOURCE_DIR}/ros2_types.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ros2_types.idl
  COMMENT "idlc ros2_types.idl (Cyclone test peer)"
  VERBATIM)
# system.h includes common.h (its types are laid out there; no code from common.c is needed).
add_custom_command(
  OUTPUT ${gen}/system.c ${gen}/system.h ${gen}/common.h
  COMMAND ${HARC_IDLC} -o ${gen} -I ${harc_idl} ${harc_idl}/system.idl
  COMMAND ${HARC_IDLC} -o ${gen} -I ${harc_idl} ${harc_idl}/common.idl
  DEPENDS ${harc_idl}/system.idl ${harc_idl}/common.idl
  COMMENT "idlc harc's system.idl (Cyclone test peer)"
  VERBATIM)
# harc's system.idl for libddsc, shared with tests/bench/pubsub_bench (its cyclone impl).
add_library(harc_cyclone_system_types STATIC ${gen}/system.c)
target_include_directories(harc_cyclone_system_types PUBLIC ${gen})
target_link_libraries(harc_cyclone_system_types PUBLIC CycloneDDS::ddsc)
set_target_properties(harc_cyclone_system_types PROPERTIES C_STANDARD 11
                      POSITION_INDEPENDENT_CODE ON)
add_executable(cyclone_peer cyclone_peer.c cyclone_health.c ${gen}/ros2_types.c)
target_link_libraries(cyclone_peer PRIVATE harc_cyclone_system_types)
set_target_properties(cyclone_peer PROPERTIES C_STANDARD 11
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

add_test(NAME cyclone_interop_system
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_interop_test.sh $<TARGET_FILE:harc>
          $<TARGET_FILE:cyclone_peer> ${PROJECT_SOURCE_DIR}/deploy/sim.yaml)
set_tests_properties(cyclone_interop_system PROPERTIES
  LABELS system TIMEOUT 180 RUN_SERIAL TRUE)
