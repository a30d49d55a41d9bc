#include "app/foxglove_server.hpp"

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#define ASIO_STANDALONE
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace mcq::ground::app {

namespace fg = ground::foxglove;
using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;

struct FoxgloveServer::Impl {
  FoxgloveServerConfig config;
  std::vector<fg::Channel> channels;
  std::vector<std::uint32_t> channel_ids;
  WsServer ws;
  std::thread thread;
  int port = 0;
  std::string session_id;

  // Touched on the server's thread only.
  std::map<Hdl, fg::Subscriptions, std::owner_less<Hdl>> clients;
  struct Latest {
    std::uint64_t t_ns = 0;
    std::shared_ptr<const std::string> payload;
  };
  std::map<std::uint32_t, Latest> latest;

  // Read from any thread.
  mutable std::mutex count_mutex;
  std::map<std::uint32_t, int> subscribers;  // channel -> subscriptions
  std::atomic<std::size_t> n_clients{0};
  std::atomic<std::uint64_t> dropped{0};

  void sendText(const Hdl& h, const std::string& text) {
    websocketpp::lib::error_code ec;
    ws.send(h, text, websocketpp::frame::opcode::text, ec);
  }
  void sendData(const Hdl& h, std::uint32_t sub_id, const Latest& m) {
    websocketpp::lib::error_code ec;
    auto con = ws.get_con_from_hdl(h, ec);
    if (ec || !con) return;
    if (con->get_buffered_amount() > config.max_buffered_bytes) {
      ++dropped;
      return;
    }
    con->send(fg::messageData(sub_id, m.t_ns, *m.payload), websocketpp::frame::opcode::binary);
  }
  void countSubscribers(std::uint32_t channel, int delta) {
    std::lock_guard<std::mutex> lock(count_mutex);
    subscribers[channel] += delta;
  }

  void onOpen(Hdl h) {
    clients.emplace(h, fg::Subscriptions{});
    n_clients = clients.size();
    sendText(h, fg::serverInfo(config.name, session_id));
    sendText(h, fg::advertise(channels));
  }
  void onClose(Hdl h) {
    const auto it = clients.find(h);
    if (it == clients.end()) return;
    for (const auto id : channel_ids)
      if (it->second.idFor(id)) countSubscribers(id, -1);
    clients.erase(it);
    n_clients = clients.size();
  }
  void onMessage(Hdl h, WsServer::message_ptr msg) {
    const auto it = clients.find(h);
    if (it == clients.end()) return;
    if (msg->get_opcode() != websocketpp::frame::opcode::text) {
      sendText(h, fg::status(fg::StatusLevel::Error, "binary messages are not accepted: this server has no clientPublish"));
      return;
    }
    fg::ClientMessage m;
    try {
      m = fg::parseClientMessage(msg->get_payload());
    } catch (const fg::ProtocolError& e) {
      sendText(h, fg::status(fg::StatusLevel::Error, e.what()));
      return;
    }
    auto& subs = it->second;
    switch (m.op) {
      case fg::ClientMessage::Op::Subscribe:
        for (const auto& s : m.subscriptions) {
          if (auto why = subs.add(s, channel_ids)) {
            sendText(h, fg::status(fg::StatusLevel::Error, *why));
            continue;
          }
          countSubscribers(s.channel_id, +1);
          if (const auto l = latest.find(s.channel_id); l != latest.end()) sendData(h, s.id, l->second);
        }
        break;
      case fg::ClientMessage::Op::Unsubscribe:
        for (const auto id : m.subscription_ids) {
          std::uint32_t channel = 0;
          bool found = false;
          for (const auto c : channel_ids)
            if (subs.idFor(c) == id) {
              channel = c;
              found = true;
            }
          if (auto why = subs.remove(id)) {
            sendText(h, fg::status(fg::StatusLevel::Warning, *why));
            continue;
          }
          if (found) countSubscribers(channel, -1);
        }
        break;
      case fg::ClientMessage::Op::Other:
        sendText(h, fg::status(fg::StatusLevel::Warning, "op \"" + m.op_name + "\" is not supported by this server"));
        break;
    }
  }
  void deliver(std::uint32_t channel, Latest m) {
    for (auto& [h, subs] : clients)
      if (const auto id = subs.idFor(channel)) sendData(h, *id, m);
    latest[channel] = std::move(m);
  }
};

FoxgloveServer::FoxgloveServer(const FoxgloveServerConfig& config, std::vector<fg::Channel> channels)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.config = config;
  s.channels = std::move(channels);
  for (const auto& c : s.channels) s.channel_ids.push_back(c.id);
  s.session_id = std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                    std::chrono::system_clock::now().time_since_epoch())
                                    .count());
  s.ws.clear_access_channels(websocketpp::log::alevel::all);
  s.ws.clear_error_channels(websocketpp::log::elevel::all);
  s.ws.init_asio();
  s.ws.set_reuse_addr(true);
  // A client must offer the protocol's subprotocol; others are refused.
  s.ws.set_validate_handler([&s](Hdl h) {
    auto con = s.ws.get_con_from_hdl(h);
    for (const auto& p : con->get_requested_subprotocols())
      if (p == fg::kSubprotocol) {
        con->select_subprotocol(p);
        return true;
      }
    return false;
  });
  s.ws.set_open_handler([&s](Hdl h) { s.onOpen(h); });
  s.ws.set_close_handler([&s](Hdl h) { s.onClose(h); });
  s.ws.set_fail_handler([&s](Hdl h) { s.onClose(h); });
  s.ws.set_message_handler([&s](Hdl h, WsServer::message_ptr m) { s.onMessage(h, m); });

  const std::string where = config.host + ":" + std::to_string(config.port);
  asio::error_code ec;
  const auto address = asio::ip::make_address(config.host, ec);
  if (ec) throw BadAddress("view: --host " + config.host + " is not an IP address (" + ec.message() + ")");
  if (config.port < 0 || config.port > 65535)
    throw BadAddress("view: --port " + std::to_string(config.port) + " is not in 0..65535");
  s.ws.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(config.port)), ec);
  if (ec) throw std::runtime_error("view: cannot listen on " + where + ": " + ec.message());
  s.ws.start_accept(ec);
  if (ec) throw std::runtime_error("view: cannot accept on " + where + ": " + ec.message());
  s.port = s.ws.get_local_endpoint(ec).port();
  s.thread = std::thread([&s] {
    try {
      s.ws.run();
    } catch (const std::exception&) {
      // A failed connection ends only that connection; run() returning ends the server.
    }
  });
}

FoxgloveServer::~FoxgloveServer() {
  Impl& s = *impl_;
  asio::post(s.ws.get_io_service(), [&s] {
    websocketpp::lib::error_code ec;
    s.ws.stop_listening(ec);
    for (auto& [h, subs] : s.clients) s.ws.close(h, websocketpp::close::status::going_away, "view stopped", ec);
  });
  // Give the close handshakes a moment, then stop whatever is left.
  for (int i = 0; i < 20 && s.n_clients.load() > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  s.ws.stop();
  if (s.thread.joinable()) s.thread.join();
}

int FoxgloveServer::port() const { return impl_->port; }

void FoxgloveServer::publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, std::string payload) {
  Impl& s = *impl_;
  Impl::Latest m{timestamp_ns, std::make_shared<const std::string>(std::move(payload))};
  asio::post(s.ws.get_io_service(), [&s, channel_id, m = std::move(m)]() mutable { s.deliver(channel_id, std::move(m)); });
}

bool FoxgloveServer::subscribed(std::uint32_t channel_id) const {
  std::lock_guard<std::mutex> lock(impl_->count_mutex);
  const auto it = impl_->subscribers.find(channel_id);
  return it != impl_->subscribers.end() && it->second > 0;
}

std::size_t FoxgloveServer::clients() const { return impl_->n_clients.load(); }
std::uint64_t FoxgloveServer::dropped() const { return impl_->dropped.load(); }

}  // namespace mcq::ground::app
