# harc_msgs for ROS 2 workspaces (docs/ros2_interop.md): generated from idl/ at build time into
# build/ros2_msgs/harc_msgs by the generator of the registry's .msg text (idl/ros2_interfaces.py).
file(GLOB ros2_msgs_idl CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/*.idl)
set(ros2_msgs_out ${CMAKE_BINARY_DIR}/ros2_msgs)
set(ros2_msgs_samples ${CMAKE_CURRENT_BINARY_DIR}/harc_msgs_samples.cpp)
add_custom_command(
  OUTPUT ${ros2_msgs_out}/harc_msgs/package.xml ${ros2_msgs_samples}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/generate_package.py
          --idl-dir ${PROJECT_SOURCE_DIR}/idl --out ${ros2_msgs_out} --samples-cpp ${ros2_msgs_samples}
  DEPENDS ${ros2_msgs_idl} ${CMAKE_CURRENT_SOURCE_DIR}/generate_package.py
          ${PROJECT_SOURCE_DIR}/idl/ros2_interfaces.py
  COMMENT "ROS 2 package harc_msgs from idl/"
  VERBATIM)
add_custom_target(harc_ros2_msgs_package ALL DEPENDS ${ros2_msgs_out}/harc_msgs/package.xml)

if(NOT HARC_BUILD_TESTS)
  return()
endif()
# The IDL -> .msg/.idl mapping itself, constants and refusals included (no build needed).
add_test(NAME ros2_interfaces_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/ros2_interfaces_test.py)
set_tests_properties(ros2_interfaces_test PROPERTIES LABELS unit TIMEOUT 30)
# Byte-for-byte: every idl/ type serialised by harc (fastddsgen CDR) and by Foxglove's
# MessageWriter from the generated .msg text, decoded by MessageReader (.msg and .idl forms).
add_executable(harc_msgs_cdr_samples test/cdr_samples_main.cpp ${ros2_msgs_samples})
target_include_directories(harc_msgs_cdr_samples PRIVATE test)
target_link_libraries(harc_msgs_cdr_samples PRIVATE harc::msgs)
target_compile_options(harc_msgs_cdr_samples PRIVATE ${HARC_WARNINGS})
add_dependencies(harc_msgs_cdr_samples harc_ros2_msgs_package)
add_test(NAME ros2_msgs_crosscheck
  COMMAND sh -c "'$<TARGET_FILE:harc_msgs_cdr_samples>' > '${CMAKE_CURRENT_BINARY_DIR}/samples.jsonl' && node '${CMAKE_CURRENT_SOURCE_DIR}/test/ros2_msgs_crosscheck.mjs' '${ros2_msgs_out}/harc_msgs' '${CMAKE_CURRENT_BINARY_DIR}/samples.jsonl'")
set_tests_properties(ros2_msgs_crosscheck PROPERTIES
  FIXTURES_REQUIRED mcap_core LABELS system TIMEOUT 60
  ENVIRONMENT "MCAP_NODE_MODULES=${CMAKE_BINARY_DIR}/npm/node_modules"
  PASS_REGULAR_EXPRESSION "ros2_msgs cross-check: OK")
