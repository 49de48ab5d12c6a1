# harc::base — what every core, tool and the runtime share, without DDS: the exception
# hierarchy and check macros, $HARC_* integers, time, the strict YAML reader, bounded file
# input, diagnostics, rate limits, the tools' main wrapper, real-time scheduling of a process.
# Shared, so that one copy of each exception's typeinfo serves the process and its plugins.
harc_library(harc_base SHARED ALIAS harc::base
  SOURCES
    src/data_path.cpp
    src/diagnostics.cpp
    src/env.cpp
    src/error.cpp
    src/file.cpp
    src/rate_limit.cpp
    src/realtime.cpp
    src/tool_main.cpp
    src/yaml.cpp
  DEPS yaml-cpp)

harc_test(base_data_path_test SOURCES test/data_path_test.cpp DEPS harc::base)
harc_test(base_env_test SOURCES test/env_test.cpp DEPS harc::base)
harc_test(base_error_test SOURCES test/error_test.cpp DEPS harc::base)
harc_test(base_yaml_test SOURCES test/yaml_test.cpp DEPS harc::base)
harc_test(base_time_test SOURCES test/time_test.cpp DEPS harc::base)
harc_test(base_diagnostics_test SOURCES test/diagnostics_test.cpp DEPS harc::base)
harc_test(base_rate_limit_test SOURCES test/rate_limit_test.cpp DEPS harc::base)
harc_test(base_tool_main_test SOURCES test/tool_main_test.cpp DEPS harc::base)
harc_test(base_realtime_test SOURCES test/realtime_test.cpp DEPS harc::base)
