# Semantic priors, the models (issue 14 items 3 and 5): the FCN baseline, semapp2 and
# MAE-semapp2 (libtorch), their trainer and whole-map inference; included from this folder's
# CMakeLists.txt. libtorch stays inside harc_semantic_prior_dl: its headers never reach the core,
# the component or the tests.
find_package(Torch REQUIRED)

harc_library(harc_semantic_prior_dl ALIAS harc::semantic_prior_dl
  SOURCES src/model.cpp src/train.cpp src/inference.cpp src/inference_worker.cpp
          src/inference_process.cpp
  DEPS harc::semantic_prior PRIVATE_DEPS ${TORCH_LIBRARIES})
# Torch's headers are not -Wshadow/-Wpedantic clean; they are system headers here.
target_include_directories(harc_semantic_prior_dl SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})

harc_test(semantic_models_test
  SOURCES test/model_test.cpp test/train_test.cpp test/inference_test.cpp
          test/shipped_model_regression_test.cpp
  DEPS harc::semantic_prior_dl TIMEOUT 60)
if(TARGET semantic_models_test)
  target_compile_definitions(semantic_models_test PRIVATE
    HARC_SEMANTIC_PRIOR_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

# The tools: trainer, whole-map prediction and held-out evaluation (the shipped model in models/ by default).
add_executable(semantic_prior_train tools/train_main.cpp)
add_executable(semantic_prior_predict tools/inference_predict_main.cpp)
add_executable(semantic_prior_evaluate tools/inference_evaluate_main.cpp)
foreach(tool semantic_prior_train semantic_prior_predict semantic_prior_evaluate)
  target_link_libraries(${tool} PRIVATE harc::semantic_prior_dl harc::introspection_core)
  target_compile_options(${tool} PRIVATE ${HARC_WARNINGS})
endforeach()

# Whole-map inference latency, 256 x 256 and 512 x 512 (docs/benchmarks.md).
harc_benchmark(semantic_prior_inference_bench SOURCES test/inference_bench.cpp
  DEPS harc::semantic_prior_dl)
if(TARGET semantic_prior_inference_bench)
  target_compile_definitions(semantic_prior_inference_bench PRIVATE
    HARC_SEMANTIC_PRIOR_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")
endif()

# The server component (item 6): inference on a worker thread, results cached by map content.
harc_component(semantic_prior SOURCES src/semantic_prior_component.cpp
  DEPS harc::semantic_prior_dl harc::semantic_prior_msg)
harc_test(semantic_inference_worker_test SOURCES test/inference_worker_test.cpp
  DEPS harc::semantic_prior_dl TIMEOUT 60)
# map publisher -> semantic_prior -> priors, in one process over real DDS (issue 14 tests).
harc_test(semantic_prior_integration_test SOURCES test/semantic_prior_integration_test.cpp
  DEPS harc::semantic_prior_dl harc::semantic_prior_msg harc::runtime LABELS integration
  COMPONENTS semantic_map_publisher semantic_prior TIMEOUT 120)
if(TARGET semantic_prior_integration_test)
  target_compile_definitions(semantic_prior_integration_test PRIVATE
    HARC_SEMANTIC_PRIOR_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")
endif()
