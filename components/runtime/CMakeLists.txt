add_subdirectory(base)

# The framework every component links: context, component base, pub/sub, services, timers,
# clocks, parameters, executor, registry, container.
harc_library(harc_runtime SHARED ALIAS harc::runtime
  SOURCES
    src/clock.cpp
    src/component.cpp
    src/container.cpp
    src/context.cpp
    src/participant.cpp
    src/dds_time.cpp
    src/endpoints.cpp
    src/executor.cpp
    src/logger.cpp
    src/msg_time.cpp
    src/names.cpp
    src/parameters.cpp
    src/plugin_loader.cpp
    src/qos.cpp
    src/registry.cpp
    src/service_endpoints.cpp
    src/signals.cpp
    src/testing.cpp
  DEPS harc::base harc::msgs fastrtps fastcdr yaml-cpp Threads::Threads ${CMAKE_DL_LIBS})

harc_test(runtime_parameters_test SOURCES test/parameters_test.cpp DEPS harc::runtime)
harc_test(runtime_names_test SOURCES test/names_test.cpp DEPS harc::runtime)
harc_test(runtime_qos_test SOURCES test/qos_test.cpp DEPS harc::runtime)
harc_test(runtime_context_options_test SOURCES test/context_options_test.cpp DEPS harc::runtime)
harc_test(runtime_participant_test SOURCES test/participant_test.cpp DEPS harc::runtime)
harc_test(runtime_executor_test SOURCES test/executor_test.cpp DEPS harc::runtime)
harc_test(runtime_service_test SOURCES test/service_test.cpp DEPS harc::runtime)
