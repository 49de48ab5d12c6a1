# Walker CAN simulator: a DDS-free core (CANopen slaves, CiA 402 drives, encoders, steering
# dynamics, fault injection) and the walker_can_sim component on the user-space bus.
harc_library(harc_walker_can_sim ALIAS harc::walker_can_sim
  SOURCES
    src/object_dictionary.cpp
    src/canopen_slave.cpp
    src/drive_sim.cpp
    src/steering_dynamics.cpp
    src/walker_sim.cpp
  DEPS harc::can_transport)

harc_test(walker_can_sim_slave_test SOURCES test/canopen_slave_test.cpp DEPS harc::walker_can_sim)
harc_test(walker_can_sim_dynamics_test SOURCES test/steering_dynamics_test.cpp DEPS harc::walker_can_sim)

harc_component(walker_can_sim
  SOURCES src/walker_can_sim_component.cpp
  DEPS harc::walker_can_sim)

# The walker in the world and its simulated user (issue 13 item 6, docs/walker_sim.md): the
# pose on a map, contacts and clearance, the user's own grid route, pure pursuit and hands.
# Full profile only: the map reader is walker_arbitration's (OpenCV). Without it the
# component is the CAN simulator alone (its `map` parameter is then absent).
if(HARC_PROFILE STREQUAL "full")
  harc_library(harc_walker_world_sim ALIAS harc::walker_world_sim
    SOURCES
      src/walker_world.cpp
      src/user_route.cpp
      src/simulated_user.cpp
      src/walker_world_sim.cpp
    DEPS harc::walker_can_sim harc::walker_arbitration)
  target_link_libraries(harc_component_walker_can_sim PUBLIC harc::walker_world_sim)
  target_compile_definitions(harc_component_walker_can_sim PRIVATE HARC_WALKER_SIM_WORLD=1)

  add_executable(walker_user_walk src/walker_user_walk_main.cpp)
  target_link_libraries(walker_user_walk PRIVATE harc::walker_world_sim)
  target_compile_options(walker_user_walk PRIVATE ${HARC_WARNINGS})

  harc_test(walker_world_sim_test
    SOURCES test/walker_world_test.cpp test/user_route_test.cpp test/simulated_user_test.cpp
    DEPS harc::walker_world_sim)
  # The user under a guidance torque through the bridge's CANopen master (its DDS-free core).
  harc_test(walker_guided_user_test SOURCES test/guided_user_test.cpp
    DEPS harc::walker_world_sim harc::canopen)
  harc_test(walker_world_component_test SOURCES test/walker_world_component_test.cpp
    DEPS harc::runtime LABELS integration COMPONENTS walker_can_sim)
endif()
