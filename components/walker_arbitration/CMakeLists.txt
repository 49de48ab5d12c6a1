# Walker arbitration (issue 13), first slice: the DDS-free core for maps (map_server format,
# OpenCV) and clothoids (G1 fitting, G2 splines; Eigen). The offline behavioural map, the
# online control law and the component come next (docs/walker_arbitration.md).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

harc_library(harc_walker_arbitration ALIAS harc::walker_arbitration
  SOURCES src/fresnel.cpp src/clothoid.cpp src/clothoid_spline.cpp src/occupancy_map.cpp
          src/map_image.cpp src/maneuver.cpp
          # online control core (items 4-5): odometry, the steering law, the baseline, the
          # reference projection, the exceptions and the controller tying them together
          src/odometry.cpp src/steering_law.cpp src/baseline.cpp src/reference_tracking.cpp
          src/obstacle_detour.cpp src/disengagement.cpp src/semantic_priors.cpp
          src/arbitration_controller.cpp
  PRIVATE_DEPS Eigen3::Eigen ${OpenCV_LIBS})

harc_test(walker_clothoid_test
  SOURCES test/fresnel_test.cpp test/clothoid_test.cpp test/clothoid_spline_test.cpp
  DEPS harc::walker_arbitration)
harc_test(walker_map_test SOURCES test/occupancy_map_test.cpp
  DEPS harc::walker_arbitration ${OpenCV_LIBS})

# Online control core (items 4-5).
harc_test(walker_control_test
  SOURCES test/odometry_test.cpp test/steering_law_test.cpp test/reference_tracking_test.cpp
          test/obstacle_detour_test.cpp test/disengagement_test.cpp
          test/arbitration_controller_test.cpp
  DEPS harc::walker_arbitration harc::walker_can_sim)
harc_benchmark(walker_control_bench SOURCES bench/control_step_bench.cpp
  DEPS harc::walker_arbitration)
harc_benchmark(walker_gain_sweep SOURCES bench/gain_sweep.cpp
  DEPS harc::walker_arbitration harc::walker_can_sim)
harc_benchmark(walker_lane_probe SOURCES bench/lane_probe.cpp
  DEPS harc::walker_arbitration harc::walker_can_sim)
