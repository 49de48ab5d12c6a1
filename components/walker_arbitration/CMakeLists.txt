# Walker arbitration (issue 13): the DDS-free core — maps (map_server format, OpenCV),
# clothoids (G1 fitting, G2 splines; Eigen), the roadmap and reference paths (OMPL), the
# behavioural map's data, grid and nets (Eigen forward pass) — the libtorch trainer in its own
# library, and the offline CLI walker_behaviour_map (docs/walker_arbitration.md).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(ompl REQUIRED)
# libompl alone: omplConfig's OMPL_LIBRARIES also names the Boost .so development links,
# which Debian ships in packages OMPL's own runtime does not need (libompl16 pulls the .so.N).
find_library(HARC_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
find_package(Torch REQUIRED)

harc_library(harc_walker_arbitration ALIAS harc::walker_arbitration
  SOURCES src/fresnel.cpp src/clothoid.cpp src/clothoid_spline.cpp src/occupancy_map.cpp
          src/map_image.cpp src/maneuver.cpp src/roadmap.cpp src/path_dataset.cpp
          src/behaviour_grid_io.cpp src/maneuver_nets.cpp src/behaviour_map_render.cpp
          # online control core (items 4-5): odometry, the steering law, the baseline, the
          # reference projection, the exceptions and the controller tying them together
          src/odometry.cpp src/steering_law.cpp src/baseline.cpp src/reference_tracking.cpp
          src/obstacle_detour.cpp src/disengagement.cpp src/semantic_priors.cpp
          src/arbitration_controller.cpp src/confidence.cpp src/clearance_guard.cpp
  PRIVATE_DEPS Eigen3::Eigen ${OpenCV_LIBS} ${HARC_OMPL_LIBRARY})
# OMPL's headers (and the Boost ones they pull in) stay inside roadmap.cpp.
target_include_directories(harc_walker_arbitration SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

# The offline behavioural map's trainer (libtorch): its headers never reach the core or the
# controller, which run the trained nets in Eigen (maneuver_nets.hpp).
harc_library(harc_walker_arbitration_dl ALIAS harc::walker_arbitration_dl
  SOURCES src/maneuver_training.cpp
  DEPS harc::walker_arbitration PRIVATE_DEPS ${TORCH_LIBRARIES})
target_include_directories(harc_walker_arbitration_dl SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})

add_executable(walker_behaviour_map tools/walker_behaviour_map_main.cpp)
target_link_libraries(walker_behaviour_map PRIVATE harc::walker_arbitration_dl
  harc::introspection_core ${HARC_OMPL_LIBRARY})
target_include_directories(walker_behaviour_map SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_compile_options(walker_behaviour_map PRIVATE ${HARC_WARNINGS})

harc_test(walker_clothoid_test
  SOURCES test/fresnel_test.cpp test/clothoid_test.cpp test/clothoid_spline_test.cpp
  DEPS harc::walker_arbitration)
harc_test(walker_map_test SOURCES test/occupancy_map_test.cpp
  DEPS harc::walker_arbitration ${OpenCV_LIBS})

harc_test(walker_offline_test
  SOURCES test/maneuver_test.cpp test/roadmap_test.cpp test/path_dataset_test.cpp
          test/behaviour_grid_io_test.cpp test/maneuver_nets_test.cpp
  DEPS harc::walker_arbitration)
harc_test(walker_training_test SOURCES test/maneuver_training_test.cpp
  DEPS harc::walker_arbitration_dl)
if(TARGET walker_offline_test)
  # The command line: bad arguments and files exit 2.
  foreach(bad "--map" "--map;/nonexistent.yaml;--out;x" "--bogus;1" "--out;x"
              "--map;${CMAKE_SOURCE_DIR}/deploy/maps/crossing_corridors.yaml;--out;x;--paths;-3")
    string(MAKE_C_IDENTIFIER "${bad}" id)
    add_test(NAME walker_behaviour_map_bad_args.${id}
      COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:walker_behaviour_map> ${bad})
    set_tests_properties(walker_behaviour_map_bad_args.${id} PROPERTIES LABELS unit TIMEOUT 30)
  endforeach()
endif()

harc_benchmark(walker_classifier_bench SOURCES bench/classifier_bench.cpp
  DEPS harc::walker_arbitration)
if(TARGET walker_classifier_bench)
  target_compile_definitions(walker_classifier_bench PRIVATE
    HARC_BEHAVIOUR_DIR="${CMAKE_SOURCE_DIR}/deploy/maps/behaviour")
endif()

# Online control core (items 4-5).
harc_test(walker_control_test
  SOURCES test/odometry_test.cpp test/steering_law_test.cpp test/reference_tracking_test.cpp
          test/obstacle_detour_test.cpp test/disengagement_test.cpp
          test/arbitration_controller_test.cpp test/confidence_test.cpp
          test/clearance_guard_test.cpp
  DEPS harc::walker_arbitration harc::walker_can_sim)
harc_benchmark(walker_control_bench SOURCES bench/control_step_bench.cpp
  DEPS harc::walker_arbitration)
if(TARGET walker_control_bench)
  target_compile_definitions(walker_control_bench PRIVATE
    HARC_BEHAVIOUR_DIR="${CMAKE_SOURCE_DIR}/deploy/maps/behaviour")
endif()
harc_benchmark(walker_gain_sweep SOURCES bench/gain_sweep.cpp
  DEPS harc::walker_arbitration harc::walker_can_sim)
harc_benchmark(walker_lane_probe SOURCES bench/lane_probe.cpp
  DEPS harc::walker_arbitration harc::walker_can_sim)
if(HARC_PROFILE STREQUAL "full")  # harc::walker_world_sim (tools/sim/walker_can) is full-only
  # The guided walk without DDS, for tuning on seeds >= 1000 (bench/loop_probe.cpp).
  harc_benchmark(walker_loop_probe SOURCES bench/loop_probe.cpp
    DEPS harc::walker_arbitration harc::walker_world_sim harc::canopen)
  if(TARGET walker_loop_probe)
    target_compile_definitions(walker_loop_probe PRIVATE
      HARC_BEHAVIOUR_DIR="${CMAKE_SOURCE_DIR}/deploy/maps/behaviour")
  endif()
endif()

# The component (issue 13 item 7): message conversions in their own library (tested), then
# the thin DDS shell around ArbitrationController.
harc_library(harc_walker_arbitration_msg ALIAS harc::walker_arbitration_msg
  SOURCES src/arbitration_msg.cpp DEPS harc::walker_arbitration harc::msgs harc::runtime)
harc_test(walker_arbitration_msg_test SOURCES test/arbitration_msg_test.cpp
  DEPS harc::walker_arbitration_msg)
harc_component(walker_arbitration SOURCES src/walker_arbitration_component.cpp
  DEPS harc::walker_arbitration_msg)
# The loop of goals the simulated deployment sends the walker around (deploy/sim.yaml).
harc_library(harc_walker_goal_sequencer ALIAS harc::walker_goal_sequencer
  SOURCES src/goal_sequencer.cpp DEPS harc::walker_arbitration)
harc_test(walker_goal_sequencer_test SOURCES test/goal_sequencer_test.cpp
  DEPS harc::walker_goal_sequencer)
harc_component(walker_goal_sequencer SOURCES src/walker_goal_sequencer_component.cpp
  DEPS harc::walker_goal_sequencer harc::msgs)

# walker_scenario (issue 13 item 8): one guided walk on simulated time, as deployed.
harc_library(harc_walker_scenario ALIAS harc::walker_scenario
  SOURCES src/scenario_metrics.cpp DEPS harc::walker_arbitration)
harc_test(walker_scenario_metrics_test SOURCES test/scenario_metrics_test.cpp
  DEPS harc::walker_scenario)
add_executable(walker_scenario tools/walker_scenario_main.cpp tools/scenario_plot.cpp)
target_link_libraries(walker_scenario PRIVATE harc::walker_scenario harc::runtime harc::msgs
  ${OpenCV_LIBS})
target_compile_options(walker_scenario PRIVATE ${HARC_WARNINGS})
harc_link_components(walker_scenario walker_can_sim can_bridge walker_arbitration)
if(HARC_BUILD_TESTS)
  # Bad arguments and files exit 2.
  set(n 0)
  foreach(bad "--map" "--bogus;1"
              "--map;/nonexistent.yaml;--start;1,1,0;--goal;2,2,0;--user;compliant;--controller;map;--seed;1"
              "--map;${CMAKE_SOURCE_DIR}/deploy/maps/crossing_corridors.yaml;--start;1,1;--goal;2,2,0;--user;compliant;--controller;map;--seed;1"
              "--map;${CMAKE_SOURCE_DIR}/deploy/maps/crossing_corridors.yaml;--start;1,1,0;--goal;2,2,0;--user;lazy;--controller;map;--seed;1"
              "--map;${CMAKE_SOURCE_DIR}/deploy/maps/crossing_corridors.yaml;--start;1,1,0;--goal;2,2,0;--user;compliant;--controller;map;--seed;-4"
              "--map;${CMAKE_SOURCE_DIR}/deploy/maps/crossing_corridors.yaml;--start;1,1,0;--goal;2,2,0;--user;compliant;--controller;map;--seed;1;--pace;0"
              "--map;${CMAKE_SOURCE_DIR}/deploy/maps/crossing_corridors.yaml;--start;1,1,0;--goal;2,2,0;--user;compliant;--controller;map;--seed;1;--set;nonsense")
    math(EXPR n "${n} + 1")
    set(id case${n})
    add_test(NAME walker_scenario_bad_args.${id}
      COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:walker_scenario> ${bad})
    set_tests_properties(walker_scenario_bad_args.${id} PROPERTIES LABELS unit TIMEOUT 30)
  endforeach()
endif()
