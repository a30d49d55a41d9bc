# ground/foxglove: the Foxglove WebSocket protocol's messages and the JSON
# encoding of Foxglove's well-known schemas (docs/foxglove.md), no DDS and no
# sockets: the server (websocketpp) and the DDS wiring are in ground/app.
mcq_library(mcq_foxglove SOURCES protocol.cpp scene.cpp PUBLIC_LIBS nlohmann_json::nlohmann_json)
