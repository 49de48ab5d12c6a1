# Real processes (through the `harc` executable) and hosts (network namespaces).
harc_test(runtime_processes_test SOURCES runtime_processes_test.cpp LABELS system TIMEOUT 180)
if(TARGET runtime_processes_test)
  target_compile_definitions(runtime_processes_test PRIVATE HARC_BINARY="$<TARGET_FILE:harc>")
  add_dependencies(runtime_processes_test harc)
endif()

# Every component's configuration errors: exit 2, one line naming component and parameter.
harc_test(component_config_errors_test SOURCES component_config_errors_test.cpp
  DEPS harc::runtime LABELS system TIMEOUT 300)
if(TARGET component_config_errors_test)
  target_compile_definitions(component_config_errors_test PRIVATE HARC_BINARY="$<TARGET_FILE:harc>")
  add_dependencies(component_config_errors_test harc)
endif()

# Links Fast DDS only — no harc generated code — to prove that types are discoverable.
harc_test(wire_compat_test SOURCES wire_compat_test.cpp DEPS fastrtps fastcdr LABELS system TIMEOUT 60)
if(TARGET wire_compat_test)
  target_compile_definitions(wire_compat_test PRIVATE HARC_BINARY="$<TARGET_FILE:harc>")
  add_dependencies(wire_compat_test harc)
endif()

# --- issue 3: the command line -------------------------------------------------------------
if(NOT HARC_BUILD_TESTS)
  return()
endif()

# --- MCAP cross-check with the reference reader -------------------------------------------
set(HARC_NPM_DIR ${CMAKE_BINARY_DIR}/npm)
add_test(NAME npm_mcap_core_setup
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/npm_setup.sh ${HARC_NPM_DIR})
set_tests_properties(npm_mcap_core_setup PROPERTIES
  FIXTURES_SETUP mcap_core LABELS system TIMEOUT 300)

add_executable(mcap_sample_writer mcap_sample_writer.cpp)
target_link_libraries(mcap_sample_writer PRIVATE harc::bag)
target_compile_options(mcap_sample_writer PRIVATE ${HARC_WARNINGS})
set_target_properties(mcap_sample_writer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

set(crosscheck_dir ${CMAKE_BINARY_DIR}/tests/mcap_crosscheck)
add_test(NAME mcap_crosscheck_writer
  COMMAND sh -c "mkdir -p '${crosscheck_dir}' && '$<TARGET_FILE:mcap_sample_writer>' '${crosscheck_dir}/sample.mcap' '${crosscheck_dir}/sample.json' && node '${CMAKE_CURRENT_SOURCE_DIR}/mcap_crosscheck.mjs' '${crosscheck_dir}/sample.mcap' '${crosscheck_dir}/sample.json'")
set_tests_properties(mcap_crosscheck_writer PROPERTIES
  FIXTURES_REQUIRED mcap_core LABELS system TIMEOUT 60
  ENVIRONMENT "MCAP_NODE_MODULES=${HARC_NPM_DIR}/node_modules"
  PASS_REGULAR_EXPRESSION "mcap cross-check: OK")

# --- processes and hosts --------------------------------------------------------------------
# Each script takes the harc binary and prints "ok"/"FAIL" lines; exit 77 means skipped
# (with the reason printed), e.g. where network namespaces are not permitted.
foreach(t cli launch_respawn two_host)
  add_test(NAME ${t}_system COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.sh $<TARGET_FILE:harc>)
endforeach()
add_test(NAME two_host_server_system
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_host_test.sh $<TARGET_FILE:harc> server)
foreach(t cli launch_respawn two_host two_host_server)
  set_tests_properties(${t}_system PROPERTIES LABELS system TIMEOUT 180 SKIP_RETURN_CODE 77
                       RUN_SERIAL TRUE)
endforeach()

# The cross-check on a file recorded from live topics by `harc bag record`.
add_test(NAME mcap_crosscheck_record
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap_record_crosscheck.sh $<TARGET_FILE:harc> ${CMAKE_CURRENT_SOURCE_DIR}/mcap_crosscheck.mjs)
set_tests_properties(mcap_crosscheck_record PROPERTIES
  FIXTURES_REQUIRED mcap_core LABELS system TIMEOUT 120 RUN_SERIAL TRUE
  ENVIRONMENT "MCAP_NODE_MODULES=${HARC_NPM_DIR}/node_modules"
  PASS_REGULAR_EXPRESSION "mcap cross-check: OK")

# Every message of a recording of the simulated stack, decoded by Foxglove's decoder chain
# (issue 17 item 0), and the recording played back.
add_test(NAME mcap_sim_decode_system
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap_sim_decode_test.sh $<TARGET_FILE:harc>
          ${CMAKE_CURRENT_SOURCE_DIR}/mcap_decode_check.mjs ${PROJECT_SOURCE_DIR}/deploy/sim.yaml
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})  # parameters name files relative to the source tree
set_tests_properties(mcap_sim_decode_system PROPERTIES
  FIXTURES_REQUIRED mcap_core LABELS system TIMEOUT 120 RUN_SERIAL TRUE
  ENVIRONMENT "MCAP_NODE_MODULES=${HARC_NPM_DIR}/node_modules"
  PASS_REGULAR_EXPRESSION "mcap sim decode test: OK")

# `harc bag play` of a bag in rosbag2's form (issue 17 item 0).
add_executable(rosbag2_sample_writer rosbag2_sample_writer.cpp)
target_link_libraries(rosbag2_sample_writer PRIVATE harc::bag)
target_compile_options(rosbag2_sample_writer PRIVATE ${HARC_WARNINGS})
set_target_properties(rosbag2_sample_writer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME rosbag2_play_system
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rosbag2_play_test.sh $<TARGET_FILE:harc>
          $<TARGET_FILE:rosbag2_sample_writer> ${CMAKE_CURRENT_SOURCE_DIR}/mcap_decode_check.mjs)
set_tests_properties(rosbag2_play_system PROPERTIES LABELS system TIMEOUT 90 RUN_SERIAL TRUE
                     FIXTURES_REQUIRED mcap_core
                     ENVIRONMENT "MCAP_NODE_MODULES=${HARC_NPM_DIR}/node_modules"
                     PASS_REGULAR_EXPRESSION "rosbag2 play test: OK")

# A publisher that is not harc (plain Fast DDS, its own IDL): echo resolves over TypeLookup.
set(foreign_gen ${CMAKE_CURRENT_BINARY_DIR}/foreign)
file(MAKE_DIRECTORY ${foreign_gen})
set(foreign_idl ${CMAKE_CURRENT_SOURCE_DIR}/foreign/foreign_types.idl)
add_custom_command(
  OUTPUT ${foreign_gen}/foreign_types.cxx ${foreign_gen}/foreign_typesPubSubTypes.cxx
         ${foreign_gen}/foreign_typesTypeObject.cxx
  COMMAND ${FASTDDSGEN} -typeobject -replace -cs -d ${foreign_gen} ${foreign_idl}
  DEPENDS ${foreign_idl}
  COMMENT "fastddsgen foreign_types.idl (test publisher)"
  VERBATIM)
add_executable(foreign_publisher foreign/foreign_publisher.cpp ${foreign_gen}/foreign_types.cxx
               ${foreign_gen}/foreign_typesPubSubTypes.cxx ${foreign_gen}/foreign_typesTypeObject.cxx)
target_include_directories(foreign_publisher SYSTEM PRIVATE ${foreign_gen})
target_link_libraries(foreign_publisher PRIVATE fastrtps fastcdr)
target_compile_options(foreign_publisher PRIVATE -w)   # generated code is not ours
set_target_properties(foreign_publisher PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME foreign_type_system
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/foreign_type_test.sh $<TARGET_FILE:harc> $<TARGET_FILE:foreign_publisher>)
set_tests_properties(foreign_type_system PROPERTIES LABELS system TIMEOUT 120 RUN_SERIAL TRUE)

# Hostile and broken peers (issue 12).
add_subdirectory(hostile_peers)

# A second DDS implementation, Cyclone DDS (issue 11).
add_subdirectory(cyclone)

# The walker deployment, two processes through `harc launch` (issue 13).
if(TARGET harc_component_walker_arbitration)
  add_test(NAME walker_sim_launch_system
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/walker_sim_launch_test.sh $<TARGET_FILE:harc>
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(walker_sim_launch_system PROPERTIES LABELS system TIMEOUT 120 RUN_SERIAL TRUE)
endif()

# --- issue 17: foxglove_bridge with Foxglove's own client library under Node ----------------
if(TARGET harc_component_foxglove_bridge)
  add_test(NAME foxglove_bridge_system
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/foxglove_bridge_test.sh $<TARGET_FILE:harc>
            ${CMAKE_CURRENT_SOURCE_DIR}/foxglove_client_test.mjs)
  set_tests_properties(foxglove_bridge_system PROPERTIES
    FIXTURES_REQUIRED mcap_core LABELS system TIMEOUT 120 RUN_SERIAL TRUE
    ENVIRONMENT "FOXGLOVE_NODE_MODULES=${HARC_NPM_DIR}/node_modules"
    PASS_REGULAR_EXPRESSION "foxglove bridge system test: OK")
endif()

# DDS-Security end to end (issue 16 item 2): keystore, policy from the components'
# declarations, a secured deployment, intruders without certificates, without access
# control and with the wrong permissions, one-line start-up errors.
add_executable(intruder security/intruder.cpp)
target_link_libraries(intruder PRIVATE harc::msgs fastrtps fastcdr)
target_compile_options(intruder PRIVATE ${HARC_WARNINGS})
set_target_properties(intruder PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME security_system
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh $<TARGET_FILE:harc> $<TARGET_FILE:intruder>
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(security_system PROPERTIES LABELS system TIMEOUT 120 RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "security test: OK")

# One-command launch through host agents in network namespaces (issue 16 item 1).
if(TARGET harc_component_walker_arbitration)
  add_test(NAME agent_launch_system
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/agent_launch_test.sh $<TARGET_FILE:harc>
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(agent_launch_system PROPERTIES LABELS system TIMEOUT 120 RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77)
endif()

# Link cut and kill -9 between the FriWalk's NUC and BeagleBone (issue 16 item 4 b, c):
# the bridge's watchdog figure is printed on every run.
if(TARGET harc_component_walker_arbitration)
  add_test(NAME fault_system
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.sh $<TARGET_FILE:harc>
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(fault_system PROPERTIES LABELS system TIMEOUT 150 RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77 PASS_REGULAR_EXPRESSION "fault test: OK")
endif()

# A short soak of deploy/sim.yaml in a namespace of its own (issue 16 item 4 e); the
# 10-minute one: tests/system/soak_test.sh build/bin/harc 600 (docs/deploy.md).
if(TARGET harc_component_walker_arbitration)
  add_test(NAME soak_system COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.sh $<TARGET_FILE:harc> 20
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(soak_system PROPERTIES LABELS system TIMEOUT 120 RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77 PASS_REGULAR_EXPRESSION "soak test: OK")
endif()

# The bridge package installed to a scratch prefix runs from outside the source tree
# (issue 16 item 5; tools/packaging/packaging.cmake).
add_test(NAME install_run_system
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_run_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(install_run_system PROPERTIES LABELS system TIMEOUT 60 RUN_SERIAL TRUE)
