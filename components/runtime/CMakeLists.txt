add_subdirectory(base)
add_subdirectory(security)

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
    src/service_message.cpp
    src/signals.cpp
    src/testing.cpp
    src/type_description.cpp
  DEPS harc::base harc::msgs harc::security fastrtps fastcdr yaml-cpp Threads::Threads ${CMAKE_DL_LIBS})

foreach(t parameters names qos context_options participant executor service logger service_message
    declared_endpoints participant_security)
  harc_test(runtime_${t}_test SOURCES test/${t}_test.cpp DEPS harc::runtime)
endforeach()
