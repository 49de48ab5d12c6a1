# Skeleton forecaster (issue 6): DDS-free core (Eigen), the DCT-MLP baseline (libtorch), the
# tools (generator, trainer, evaluator, ablation, plot) and the component.
find_package(Torch REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

harc_library(harc_skeleton ALIAS harc::skeleton
  SOURCES src/skeleton.cpp src/sequence_io.cpp src/synthetic.cpp src/synthetic_body.cpp
          src/synthetic_workcell.cpp src/dataset.cpp src/baselines.cpp
          src/pca.cpp src/gmm.cpp src/dtw.cpp src/gmr.cpp src/dct.cpp src/segmentation.cpp
          src/gmm_forecaster.cpp src/evaluation.cpp src/online.cpp src/knn.cpp
          src/guarded_forecaster.cpp src/gesture_forecaster.cpp
  DEPS Eigen3::Eigen)
# -O3 for the dense maths. Not -march=native: Eigen's alignment (and so its allocation ABI)
# depends on the instruction set, and this library's objects are freed by code compiled
# without it (tools, the container) — mixing the two corrupts the heap.
target_compile_options(harc_skeleton PRIVATE -O3)

# libtorch stays inside this library: its headers never reach the core or the component.
harc_library(harc_skeleton_dl ALIAS harc::skeleton_dl
  SOURCES src/dct_mlp.cpp src/forecaster_factory.cpp
  DEPS harc::skeleton PRIVATE_DEPS ${TORCH_LIBRARIES})
# Torch's headers are not -Wshadow/-Wpedantic clean; they are system headers here.
target_include_directories(harc_skeleton_dl SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})

foreach(tool generate train evaluate ablation plot)
  add_executable(skeleton_${tool} tools/${tool}_main.cpp tools/cli.cpp)
  target_link_libraries(skeleton_${tool} PRIVATE harc::skeleton_dl)
  target_compile_options(skeleton_${tool} PRIVATE ${HARC_WARNINGS})
endforeach()
target_link_libraries(skeleton_plot PRIVATE ${OpenCV_LIBS})

harc_test(skeleton_core_test
  SOURCES test/skeleton_test.cpp test/sequence_io_test.cpp test/synthetic_test.cpp test/pca_test.cpp
          test/gmm_test.cpp test/dtw_test.cpp test/gmr_test.cpp test/segmentation_test.cpp
          test/gmm_forecaster_test.cpp test/baselines_test.cpp test/online_test.cpp
  DEPS harc::skeleton)
harc_test(skeleton_dct_mlp_test SOURCES test/dct_mlp_test.cpp DEPS harc::skeleton_dl)

# Message conversions shared with tools/skeleton_player; then the component.
harc_library(harc_skeleton_msg ALIAS harc::skeleton_msg SOURCES src/skeleton_msg.cpp DEPS harc::skeleton harc::msgs harc::runtime)
harc_component(skeleton_forecaster SOURCES src/skeleton_forecaster_component.cpp DEPS harc::skeleton_dl harc::skeleton_msg)
