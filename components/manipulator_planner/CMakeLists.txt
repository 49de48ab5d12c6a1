# Manipulator planner (issue 15), first slice: the DDS-free cell, UR5e and human models and
# the FCL distance checks. No component yet.
find_package(fcl QUIET)
if(NOT fcl_FOUND)
  message(FATAL_ERROR "manipulator_planner needs FCL (Debian: libfcl-dev, in tools/install-deps "
                      "full); or configure the bridge profile (-DHARC_PROFILE=bridge)")
endif()

# OMPL_LIBRARIES also names Boost's development links (libboost-serialization-dev and more),
# which libompl-dev does not install; libompl.so records its Boost dependencies itself.
find_package(ompl QUIET)
find_library(HARC_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS})
if(NOT OMPL_FOUND OR NOT HARC_OMPL_LIBRARY)
  message(FATAL_ERROR "manipulator_planner needs OMPL (Debian: libompl-dev, in tools/install-deps "
                      "full); or configure the bridge profile (-DHARC_PROFILE=bridge)")
endif()

harc_library(harc_manipulator_planner ALIAS harc::manipulator_planner
  SOURCES src/geometry.cpp src/ur5e_kinematics.cpp src/arm_model.cpp src/cell.cpp
          src/human_model.cpp src/collision.cpp src/motion_planner.cpp
          # Planner core (item 3): roadmap, its cache, the timeline, SIPP, the thesis mode.
          src/motion_bound.cpp src/edge_profile.cpp src/human_timeline.cpp
          src/trajectory_check.cpp src/roadmap.cpp src/roadmap_cache.cpp
          src/planning_graph.cpp src/sipp_planner.cpp src/replan_policy.cpp
          src/thesis_planner.cpp
  DEPS Eigen3::Eigen harc::skeleton PRIVATE_DEPS fcl ${HARC_OMPL_LIBRARY})
target_include_directories(harc_manipulator_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

# Issue 15 items 3-5: the reactive layer (ISO/TS 15066 speed and separation monitoring), the
# trajectory executor, the baselines (OMPL RRTConnect) and the control loop the component and
# planner_scenario share.
harc_library(harc_manipulator_control ALIAS harc::manipulator_control
  SOURCES src/speed_separation.cpp src/trajectory_executor.cpp src/time_parameterization.cpp
          src/baseline_planners.cpp src/planner_loop.cpp src/planner_factory.cpp
          src/retreat.cpp
  DEPS harc::manipulator_planner PRIVATE_DEPS ${HARC_OMPL_LIBRARY})
target_include_directories(harc_manipulator_control SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

harc_test(manipulator_control_test
  SOURCES test/speed_separation_test.cpp test/baseline_planners_test.cpp
          test/planner_loop_test.cpp test/trajectory_executor_test.cpp
          test/retreat_test.cpp
  DEPS harc::manipulator_control)
if(TARGET manipulator_control_test)
  target_compile_definitions(manipulator_control_test PRIVATE
    HARC_CELL_DIR="${CMAKE_SOURCE_DIR}/deploy/cells")
endif()

# Message conversions (the only code that knows both the core and the topics), then the
# component.
harc_library(harc_manipulator_msg ALIAS harc::manipulator_msg SOURCES src/planner_msg.cpp
  DEPS harc::manipulator_control harc::msgs harc::runtime)
harc_component(manipulator_planner SOURCES src/manipulator_planner_component.cpp
  DEPS harc::manipulator_msg)
harc_test(manipulator_msg_test SOURCES test/planner_msg_test.cpp DEPS harc::manipulator_msg)
if(TARGET manipulator_msg_test)
  target_compile_definitions(manipulator_msg_test PRIVATE
    HARC_CELL_DIR="${CMAKE_SOURCE_DIR}/deploy/cells")
endif()

# planner_scenario: the closed loop on simulated time (skeleton generator + GMM forecaster +
# PlannerLoop + UrDriver + UrControllerSim in one process).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(planner_scenario tools/planner_scenario_main.cpp tools/scenario.cpp)
target_link_libraries(planner_scenario PRIVATE harc::manipulator_control harc::skeleton
  harc::ur_driver harc::ur_sim_core ${OpenCV_LIBS})
target_compile_options(planner_scenario PRIVATE ${HARC_WARNINGS})
if(HARC_BUILD_TESTS)
  # Exit 2 on bad arguments or files (no episode runs).
  foreach(bad "--episodes;0;--seed;1;--planner;stop_and_go" "--episodes;1;--seed;1;--planner;nope"
              "--episodes;1;--seed;1" "--episodes;2x;--seed;1;--planner;stop_and_go"
              "--episodes;1;--seed;1;--planner;stop_and_go;--cell;/nonexistent.yaml"
              "--episodes;1;--seed;1;--planner;stop_and_go;--bogus")
    string(MAKE_C_IDENTIFIER "${bad}" id)
    add_test(NAME planner_scenario_bad_args.${id}
      COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 2" $<TARGET_FILE:planner_scenario> ${bad})
    set_tests_properties(planner_scenario_bad_args.${id} PROPERTIES LABELS unit TIMEOUT 20)
  endforeach()
endif()

harc_test(manipulator_planner_test
  SOURCES test/kinematics_test.cpp test/cell_test.cpp test/human_model_test.cpp
          test/collision_test.cpp test/planner_test.cpp
          test/roadmap_cache_test.cpp test/replan_test.cpp
  DEPS harc::manipulator_planner harc::ur_sim_core)
if(TARGET manipulator_planner_test)
  target_compile_definitions(manipulator_planner_test PRIVATE
    HARC_CELL_DIR="${CMAKE_SOURCE_DIR}/deploy/cells")
endif()

harc_benchmark(manipulator_planner_bench SOURCES bench/geometry_bench.cpp
  DEPS harc::manipulator_planner benchmark::benchmark)
if(TARGET manipulator_planner_bench)
  target_compile_definitions(manipulator_planner_bench PRIVATE
    HARC_CELL_DIR="${CMAKE_SOURCE_DIR}/deploy/cells")
endif()

# Replanning latency on the thesis cell (SIPP and the thesis mode); the roadmap is cached in
# the build tree.
harc_benchmark(manipulator_replan_bench SOURCES bench/replan_bench.cpp
  DEPS harc::manipulator_planner harc::skeleton benchmark::benchmark)
if(TARGET manipulator_replan_bench)
  target_compile_definitions(manipulator_replan_bench PRIVATE
    HARC_CELL_DIR="${CMAKE_SOURCE_DIR}/deploy/cells"
    HARC_CACHE_DIR="${CMAKE_BINARY_DIR}/planner-cache")
endif()

harc_fuzzer(manipulator_cell_fuzz SOURCES fuzz/cell_fuzz.cpp DEPS harc::manipulator_planner
  CORPUS ../../deploy/cells ARGS -max_len=8192)
