# What `harc topic|node|param|bag` know about a running system: the discovery graph cache
# and QoS explanations (DDS-free), and the DDS shell (session, dynamic types, printers).
harc_library(harc_introspection_core ALIAS harc::introspection_core
  SOURCES src/graph.cpp src/cli_args.cpp src/topic_stats.cpp)
harc_test(graph_test SOURCES test/graph_test.cpp DEPS harc::introspection_core)
harc_test(topic_stats_test SOURCES test/topic_stats_test.cpp DEPS harc::introspection_core)

harc_library(harc_introspection_codec ALIAS harc::introspection_codec
  SOURCES src/value.cpp src/cdr_codec.cpp
  DEPS yaml-cpp)
harc_test(cdr_codec_test SOURCES test/cdr_codec_test.cpp DEPS harc::introspection_codec)

harc_library(harc_introspection ALIAS harc::introspection
  SOURCES src/dds_types.cpp src/session.cpp src/type_lookup.cpp src/cli_support.cpp
          src/service_call.cpp
  DEPS harc::introspection_core harc::introspection_codec harc::runtime harc::msgs fastrtps)
harc_test(dds_types_test SOURCES test/dds_types_test.cpp DEPS harc::introspection)
harc_test(session_test SOURCES test/session_test.cpp DEPS harc::introspection)
harc_test(service_call_test SOURCES test/service_call_test.cpp DEPS harc::introspection)
