# Benchmarks: JSON output, results in docs/benchmarks.md.
# Cyclone DDS (tests/system/cyclone's idlc types) is the bench's fifth implementation (#18).
# thread_wakeups: per-thread context switches from /proc (pubsub_bench --threads).
harc_test(bench_thread_wakeups_test SOURCES thread_wakeups_test.cpp thread_wakeups.cpp
  DEPS harc::base)
if(HARC_ZMQ AND TARGET harc_cyclone_system_types)
  harc_benchmark(pubsub_bench SOURCES pubsub_bench.cpp thread_wakeups.cpp
    DEPS harc::runtime PkgConfig::ZMQ harc_cyclone_system_types)
elseif(HARC_ZMQ)
  message(WARNING "pubsub_bench needs Cyclone DDS (cyclonedds-dev, cyclonedds-tools): not built")
endif()
# DDS torque command -> CAN frame through can_bridge, p50/p99 at 100 Hz and 1 kHz; bridge RSS.
# With HARC_ZMQ also through the ZeroMQ facade.
set(can_bench_components walker_can_sim can_bridge)
if(HARC_ZMQ)
  list(APPEND can_bench_components can_zmq_facade)
endif()
harc_benchmark(can_bridge_bench SOURCES can_bridge_bench.cpp DEPS harc::runtime harc::can_transport
  COMPONENTS ${can_bench_components})
if(HARC_ZMQ AND TARGET can_bridge_bench)
  target_link_libraries(can_bridge_bench PRIVATE PkgConfig::ZMQ)
  target_compile_definitions(can_bridge_bench PRIVATE HARC_BENCH_ZMQ)
endif()
# UR: RTDE packet received -> DDS sample delivered at 500 Hz; codec micro-benchmark.
harc_benchmark(ur_bridge_bench SOURCES ur_bridge_bench.cpp
  DEPS harc::runtime harc::msgs harc::ur_io harc::ur_sim_core COMPONENTS ur_bridge)
harc_benchmark(ur_codec_bench SOURCES ur_codec_bench.cpp DEPS harc::ur_protocol benchmark::benchmark)
# Skeleton forecaster latency (issue 6), every method side by side.
if(TARGET harc::skeleton_dl)
  harc_benchmark(skeleton_forecast_bench SOURCES skeleton_forecast_bench.cpp DEPS harc::skeleton_dl)
  if(TARGET skeleton_forecast_bench)
    target_compile_definitions(skeleton_forecast_bench PRIVATE
      HARC_SKELETON_MODEL_DIR="${CMAKE_SOURCE_DIR}/components/skeleton_forecaster/models")
  endif()
endif()
# /semantic/priors across two processes, cached and uncached (issue 14), 256 and 512 maps.
if(TARGET harc_component_semantic_prior)
  harc_benchmark(semantic_priors_bench SOURCES semantic_priors_bench.cpp
    DEPS harc::runtime harc::semantic_prior_msg COMPONENTS semantic_prior)
  if(TARGET semantic_priors_bench)
    target_compile_definitions(semantic_priors_bench PRIVATE
      HARC_SEMANTIC_MAP_DIR="${CMAKE_SOURCE_DIR}/components/semantic_prior/maps")
  endif()
endif()
# foxglove_bridge (issue 17): DDS publish → WebSocket client, 1 kHz JointState and 256 KiB at
# 10 Hz; latency p50/p99, loss and the bridge's CPU.
if(TARGET harc_component_foxglove_bridge)
  harc_benchmark(foxglove_bridge_bench SOURCES foxglove_bridge_bench.cpp
    DEPS harc::runtime harc::msgs harc::foxglove_core COMPONENTS foxglove_bridge)
endif()
