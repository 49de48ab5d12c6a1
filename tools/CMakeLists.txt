# The `harc` command line (launch, bag and introspection libraries first), simulators and
# players (each a component the container runs).
add_subdirectory(launch)
add_subdirectory(bag)
add_subdirectory(introspection)
add_subdirectory(cli)
add_subdirectory(ros2_msgs)
add_subdirectory(sim/walker_can)
add_subdirectory(sim/ur)
if(HARC_PROFILE STREQUAL "full")
  add_subdirectory(skeleton_player)
endif()
