#pragma once
// A Foxglove WebSocket server (subprotocol foxglove.websocket.v1) on
// websocketpp and standalone asio: serverInfo and the advertised channels to
// each client that connects, its subscribe / unsubscribe, and the channels'
// messages as binary Message Data frames to the subscribers. No DDS: the
// view (viewer.cpp) publishes encoded JSON into it. The protocol's messages
// themselves are ground/foxglove/protocol.hpp (unit-tested apart).
//
// The newest message of every channel is kept and sent at once to a new
// subscription, so that a client that connects late (or a low-rate channel:
// map, frontiers, status) draws without waiting. A client whose socket backs
// up beyond max_buffered_bytes misses messages rather than growing memory.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "foxglove/protocol.hpp"

namespace mcq::ground::app {

struct FoxgloveServerConfig {
  std::string host = "127.0.0.1";  // the address to listen on
  int port = 8765;                 // 0: any free port (port() says which)
  std::string name = "mcq_ground view";
  std::size_t max_buffered_bytes = std::size_t{32} << 20;
};

// The address given is not one (a host that is not an IP address, a port
// out of range): bad input, not a runtime failure.
class BadAddress : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class FoxgloveServer {
 public:
  // Listens at once; throws BadAddress for an address that is not one, and
  // std::runtime_error naming the address when it cannot listen on it.
  FoxgloveServer(const FoxgloveServerConfig& config, std::vector<ground::foxglove::Channel> channels);
  // Closes every connection and stops.
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  int port() const;
  // Thread-safe. `payload` is the channel's encoded message (JSON text).
  void publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, std::string payload);
  // Thread-safe: whether any client holds a subscription of the channel (the
  // view skips encoding large messages nobody asked for).
  bool subscribed(std::uint32_t channel_id) const;
  std::size_t clients() const;
  // Messages not sent because a client's socket was backed up.
  std::uint64_t dropped() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mcq::ground::app
