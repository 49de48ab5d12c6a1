# Semantic-prior server (issue 14). This file lists the data side: the DDS-free core
# `harc::semantic_prior` (formats, ground truth, synthetic campus, metrics; OpenCV, libpng)
# and its tools and tests. The libtorch models live in their own library
# `harc_semantic_prior_dl` (files model*, fcn*, vit*, mae*, train*, inference*), below in a
# section of their own.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PNG REQUIRED)

# --- data core ---------------------------------------------------------------------------
harc_library(harc_semantic_prior ALIAS harc::semantic_prior
  SOURCES src/classes.cpp src/grid.cpp src/npy.cpp src/index_png.cpp src/semantic_map.cpp
          src/heatmap.cpp src/sdd.cpp src/ground_truth.cpp src/metrics.cpp src/evaluation.cpp
          src/random.cpp src/campus.cpp src/prior_cache.cpp
          src/grid_planner.cpp src/crowd_sim.cpp src/dataset.cpp src/class_baseline.cpp
  PRIVATE_DEPS ${OpenCV_LIBS} PNG::PNG)

foreach(tool campus_generate ground_truth baseline_evaluate)
  add_executable(semantic_${tool} tools/${tool}_main.cpp)
  target_link_libraries(semantic_${tool} PRIVATE harc::semantic_prior)
  target_compile_options(semantic_${tool} PRIVATE ${HARC_WARNINGS})
endforeach()

harc_test(semantic_prior_data_test
  SOURCES test/classes_test.cpp test/npy_test.cpp test/semantic_map_test.cpp test/sdd_test.cpp
          test/ground_truth_test.cpp test/metrics_test.cpp test/dataset_test.cpp
          test/class_baseline_test.cpp test/palette_png_test.cpp
  DEPS harc::semantic_prior ${OpenCV_LIBS} PNG::PNG)
harc_test(semantic_campus_test SOURCES test/campus_test.cpp DEPS harc::semantic_prior)
if(HARC_BUILD_TESTS)
  add_test(NAME semantic_prior_tools
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test/tools_test.sh
            $<TARGET_FILE:semantic_campus_generate> $<TARGET_FILE:semantic_ground_truth>)
  set_tests_properties(semantic_prior_tools PROPERTIES LABELS unit TIMEOUT 120)
endif()
harc_fuzzer(semantic_formats_fuzz SOURCES fuzz/formats_fuzz.cpp DEPS harc::semantic_prior
  CORPUS fuzz/corpus ARGS -max_len=65536)
harc_benchmark(semantic_prior_data_bench SOURCES bench/data_bench.cpp
  DEPS harc::semantic_prior ${OpenCV_LIBS} benchmark::benchmark)

# --- the DDS side (item 6): message conversions, the map publisher ------------------------
harc_library(harc_semantic_prior_msg ALIAS harc::semantic_prior_msg
  SOURCES src/semantic_msg.cpp DEPS harc::semantic_prior harc::msgs harc::runtime)
harc_test(semantic_prior_msg_test SOURCES test/semantic_msg_test.cpp test/prior_cache_test.cpp
  DEPS harc::semantic_prior_msg)
harc_component(semantic_map_publisher SOURCES src/semantic_map_publisher_component.cpp
  DEPS harc::semantic_prior_msg)

# --- models (harc_semantic_prior_dl) -----------------------------------------------------
include(models.cmake)
