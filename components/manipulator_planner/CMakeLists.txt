# Manipulator planner (issue 15), first slice: the DDS-free cell, UR5e and human models and
# the FCL distance checks. No component yet.
find_package(fcl QUIET)
if(NOT fcl_FOUND)
  message(FATAL_ERROR "manipulator_planner needs FCL (Debian: libfcl-dev, in tools/install-deps "
                      "full); or configure the bridge profile (-DHARC_PROFILE=bridge)")
endif()

harc_library(harc_manipulator_planner ALIAS harc::manipulator_planner
  SOURCES src/geometry.cpp src/ur5e_kinematics.cpp src/arm_model.cpp src/cell.cpp
          src/human_model.cpp src/collision.cpp src/motion_planner.cpp
  DEPS Eigen3::Eigen harc::skeleton PRIVATE_DEPS fcl)

# Issue 15 items 3-5: the reactive layer (ISO/TS 15066 speed and separation monitoring), the
# trajectory executor, the baselines (OMPL RRTConnect) and the control loop the component and
# planner_scenario share.
# libompl only: OMPL_LIBRARIES also lists Boost's unversioned .so files, which Debian ships in
# -dev packages OMPL itself does not need at link time (libompl.so carries its own DT_NEEDED).
find_package(ompl QUIET)
find_library(HARC_OMPL_LIBRARY NAMES ompl)
if(NOT HARC_OMPL_LIBRARY OR NOT OMPL_INCLUDE_DIRS)
  message(FATAL_ERROR "manipulator_planner needs OMPL (Debian: libompl-dev, in tools/install-deps full)")
endif()
harc_library(harc_manipulator_control ALIAS harc::manipulator_control
  SOURCES src/speed_separation.cpp src/trajectory_executor.cpp src/time_parameterization.cpp
          src/baseline_planners.cpp src/planner_loop.cpp
  DEPS harc::manipulator_planner PRIVATE_DEPS ${HARC_OMPL_LIBRARY})
target_include_directories(harc_manipulator_control SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

harc_test(manipulator_control_test
  SOURCES test/speed_separation_test.cpp test/baseline_planners_test.cpp
          test/planner_loop_test.cpp
  DEPS harc::manipulator_control)
if(TARGET manipulator_control_test)
  target_compile_definitions(manipulator_control_test PRIVATE
    HARC_CELL_DIR="${CMAKE_SOURCE_DIR}/deploy/cells")
endif()

harc_test(manipulator_planner_test
  SOURCES test/kinematics_test.cpp test/cell_test.cpp test/human_model_test.cpp
          test/collision_test.cpp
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

harc_fuzzer(manipulator_cell_fuzz SOURCES fuzz/cell_fuzz.cpp DEPS harc::manipulator_planner
  CORPUS ../../deploy/cells ARGS -max_len=8192)
