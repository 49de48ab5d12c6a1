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
          src/random.cpp src/campus.cpp
          src/grid_planner.cpp src/crowd_sim.cpp src/dataset.cpp
  PRIVATE_DEPS ${OpenCV_LIBS} PNG::PNG)

add_executable(semantic_campus_generate tools/campus_generate_main.cpp)
target_link_libraries(semantic_campus_generate PRIVATE harc::semantic_prior)
target_compile_options(semantic_campus_generate PRIVATE ${HARC_WARNINGS})

harc_test(semantic_prior_data_test
  SOURCES test/classes_test.cpp
  DEPS harc::semantic_prior)

# --- models (harc_semantic_prior_dl) -----------------------------------------------------
include(models.cmake)
