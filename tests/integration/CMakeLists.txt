# Several components in one process over real DDS.
harc_test(runtime_integration_test SOURCES runtime_integration_test.cpp
  DEPS harc::runtime LABELS integration COMPONENTS demo_talker demo_listener)
# can_bridge + walker_can_sim on simulated time over the user-space CAN bus.
harc_test(can_bridge_integration_test SOURCES can_bridge_test.cpp
  DEPS harc::runtime harc::canopen LABELS integration COMPONENTS walker_can_sim can_bridge TIMEOUT 300)
if(HARC_ZMQ)
  harc_test(can_zmq_facade_integration_test SOURCES can_zmq_facade_test.cpp
    DEPS harc::runtime harc::canopen PkgConfig::ZMQ LABELS integration
    COMPONENTS walker_can_sim can_bridge can_zmq_facade TIMEOUT 300)
endif()
# ur_bridge + ur_sim over loopback TCP.
harc_test(ur_bridge_integration_test SOURCES ur_bridge_test.cpp
  DEPS harc::runtime harc::msgs harc::ur_io harc::ur_sim_core COMPONENTS ur_sim ur_bridge
  LABELS integration TIMEOUT 180)
# skeleton_player + skeleton_forecaster (issue 6).
if(TARGET harc_component_skeleton_forecaster)
  harc_test(skeleton_forecast_integration_test SOURCES skeleton_forecast_integration_test.cpp
    DEPS harc::runtime harc::msgs LABELS integration COMPONENTS skeleton_player skeleton_forecaster
    TIMEOUT 180)
endif()
# skeleton_player + skeleton_forecaster + manipulator_planner + ur_bridge + ur_sim (issue 15).
if(TARGET harc_component_manipulator_planner)
  harc_test(manipulator_planner_integration_test SOURCES manipulator_planner_integration_test.cpp
    DEPS harc::runtime harc::msgs harc::manipulator_msg harc::ur_io LABELS integration
    COMPONENTS skeleton_player skeleton_forecaster manipulator_planner ur_sim ur_bridge
    TIMEOUT 120)
  target_compile_definitions(manipulator_planner_integration_test PRIVATE
    HARC_CELL_DIR="${CMAKE_SOURCE_DIR}/deploy/cells")
endif()
# walker_arbitration: the closed loop over can_bridge and walker_can_sim, and its stale-input
# rule (issue 13 item 7).
if(TARGET harc_component_walker_arbitration)
  harc_test(walker_arbitration_integration_test SOURCES walker_arbitration_test.cpp
    DEPS harc::runtime harc::msgs harc::can_transport LABELS integration
    COMPONENTS walker_can_sim can_bridge walker_arbitration TIMEOUT 120)
endif()
