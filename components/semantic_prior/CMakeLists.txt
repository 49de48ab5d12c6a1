# Semantic-prior server (issue 14). This file lists the data side: the DDS-free core
# `harc::semantic_prior` (formats, ground truth, synthetic campus, metrics; OpenCV, libpng)
# and its tools and tests. The libtorch models live in their own library
# `harc_semantic_prior_dl` (files model*, fcn*, vit*, mae*, train*, inference*), below in a
# section of their own.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

# --- data core ---------------------------------------------------------------------------
harc_library(harc_semantic_prior ALIAS harc::semantic_prior
  SOURCES src/classes.cpp
  PRIVATE_DEPS ${OpenCV_LIBS})

harc_test(semantic_prior_data_test
  SOURCES test/classes_test.cpp
  DEPS harc::semantic_prior)

# --- models (harc_semantic_prior_dl) -----------------------------------------------------
