# Semantic priors, the models (issue 14 items 3 and 5): the FCN baseline, semapp2 and
# MAE-semapp2 (libtorch), their trainer and whole-map inference; included from this folder's
# CMakeLists.txt. libtorch stays inside harc_semantic_prior_dl: its headers never reach the core,
# the component or the tests.
find_package(Torch REQUIRED)

harc_library(harc_semantic_prior_dl ALIAS harc::semantic_prior_dl
  SOURCES src/model.cpp src/train.cpp src/inference.cpp
  DEPS harc::semantic_prior PRIVATE_DEPS ${TORCH_LIBRARIES})
# Torch's headers are not -Wshadow/-Wpedantic clean; they are system headers here.
target_include_directories(harc_semantic_prior_dl SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})

harc_test(semantic_models_test
  SOURCES test/model_test.cpp test/train_test.cpp test/inference_test.cpp
  DEPS harc::semantic_prior_dl TIMEOUT 60)
