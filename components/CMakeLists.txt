add_subdirectory(runtime)
add_subdirectory(demo)
# Components with algorithm dependencies (Eigen, libtorch, OpenCV) belong to the full profile.
if(HARC_PROFILE STREQUAL "full")
  add_subdirectory(skeleton_forecaster)
  add_subdirectory(walker_arbitration)
  add_subdirectory(manipulator_planner)
  add_subdirectory(semantic_prior)
  # Boost.Beast (WebSocket) and nlohmann-json: full profile only.
  add_subdirectory(foxglove_bridge)
endif()
