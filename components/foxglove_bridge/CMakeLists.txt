# foxglove_bridge: the live system for Foxglove / Lichtblick over the Foxglove WebSocket
# protocol. The core (protocol codec, send queue, ids, parameter values, the Boost.Beast
# WebSocket server) has no DDS; the component is the DDS shell around it.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

harc_library(harc_foxglove_core ALIAS harc::foxglove_core
  SOURCES src/protocol.cpp src/send_queue.cpp src/stable_ids.cpp src/parameter_json.cpp
          src/websocket_server.cpp
  DEPS nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
harc_test(foxglove_protocol_test SOURCES test/protocol_test.cpp DEPS harc::foxglove_core)
harc_test(foxglove_send_queue_test SOURCES test/send_queue_test.cpp DEPS harc::foxglove_core)
harc_test(foxglove_websocket_server_test SOURCES test/websocket_server_test.cpp
  DEPS harc::foxglove_core)

harc_component(foxglove_bridge SOURCES src/foxglove_bridge_component.cpp
  DEPS harc::foxglove_core harc::introspection harc::msgs)
