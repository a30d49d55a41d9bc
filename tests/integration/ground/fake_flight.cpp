#include "fake_flight.hpp"

#include "mcq_commonPubSubTypes.h"
#include "mcq_missionPubSubTypes.h"
#include "mcq_simPubSubTypes.h"

#include "app/convert.hpp"
#include "dds/node.hpp"
#include "dds/topics.hpp"
#include "mission/supervisor.hpp"

namespace mcq::testing {

using namespace mcq::dds;

struct FakeFlight::Impl {
  explicit Impl(int domain)
      : node("fake_flight", domain, topology::Process::Flight),
        sim_node("fake_flight_sim", domain, topology::Process::Sim),
        plans(node.reader(topics::kPlan)),
        commands(node.reader(topics::kCommand)),
        map_requests(node.reader(topics::kMapRequest)),
        plan_acks(node.writer(topics::kPlanAck)),
        command_acks(node.writer(topics::kCommandAck)),
        chunks(node.writer(topics::kMapChunk)),
        status(node.writer(topics::kStatus)),
        flight_events(node.writer(topics::kFlightEvent)),
        sim_events(sim_node.writer(topics::kSimEvent)),
        battery(sim_node.writer(topics::kBattery)) {}
  // The flight's topics as the flight, the simulator's as the simulator: the
  // permissions give each identity only its own.
  Node node;
  Node sim_node;
  Reader<msg::MissionPlan> plans;
  Reader<msg::MissionCommand> commands;
  Reader<msg::MapRequest> map_requests;
  Writer<msg::PlanAck> plan_acks;
  Writer<msg::CommandAck> command_acks;
  Writer<msg::MapChunk> chunks;
  Writer<msg::MissionStatus> status;
  Writer<msg::Event> flight_events;
  Writer<msg::Event> sim_events;
  Writer<msg::BatteryState> battery;
  std::mutex write_mutex;  // the test thread and the loop both write
  mission::MissionSupervisor supervisor;
};

FakeFlight::FakeFlight(int domain_id, FakeFlightConfig config)
    : impl_(std::make_unique<Impl>(domain_id)), config_(std::move(config)) {
  thread_ = std::thread([this] { loop(); });
}

FakeFlight::~FakeFlight() {
  stop_.store(true);
  impl_->node.wake();
  thread_.join();
}

namespace {
// Like the real flight should: reply only once the reply writer has matched
// the requester's reader (bounded), else a volatile reply is lost.
template <typename W>
void awaitReader(const W& writer, const fdds::SampleInfo& info) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!writer.lastMatchIsSenderOf(info) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
}
}  // namespace

void FakeFlight::loop() {
  msg::MissionPlan plan;
  msg::MissionCommand cmd;
  msg::MapRequest req;
  fdds::SampleInfo info;
  while (!stop_.load()) {
    impl_->node.wait(std::chrono::milliseconds(100));
    while (impl_->plans.take(plan)) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        plans_.push_back(dds::planFromMsg(plan));
      }
      msg::PlanAck ack;
      ack.plan_id(plan.plan_id());
      ack.version(plan.version());
      if (config_.use_supervisor) {
        const auto d = impl_->supervisor.offerPlan(dds::planFromMsg(plan), 0.0);
        ack.accepted(d.accepted);
        ack.reason(d.reason);
      } else {
        ack.accepted(config_.accept_plans);
        ack.reason(config_.accept_plans ? "accepted" : config_.plan_reject_reason);
      }
      std::lock_guard<std::mutex> lock(impl_->write_mutex);
      impl_->plan_acks.write(ack);
    }
    while (impl_->commands.take(cmd, info)) {
      const auto known = dds::commandFromMsg(cmd.kind());
      if (!known) continue;  // not a command of the dictionary: no flight stack would take it
      const auto kind = *known;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        commands_.push_back({kind, cmd.command_id(), cmd.issuer(), cmd.sequence_number(), cmd.expires_t_ns(), cmd.plan_id(),
                             cmd.plan_version()});
      }
      if (!config_.answer_commands) continue;
      msg::CommandAck ack;
      ack.command_id(cmd.command_id());
      ack.issuer(cmd.issuer());
      ack.kind(cmd.kind());
      const auto r = config_.reject.find(kind);
      ack.accepted(r == config_.reject.end());
      ack.reason(r == config_.reject.end() ? "" : r->second);
      awaitReader(impl_->command_acks, info);
      std::lock_guard<std::mutex> lock(impl_->write_mutex);
      impl_->command_acks.write(ack);
    }
    while (impl_->map_requests.take(req, info)) {
      awaitReader(impl_->chunks, info);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++map_requests_;
      }
      const auto& bytes = config_.map_bytes;
      const std::size_t n = std::max<std::size_t>(
          1, (bytes.size() + config_.map_chunk_bytes - 1) / config_.map_chunk_bytes);
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = config_.map_reverse_order ? n - 1 - k : k;
        msg::MapChunk c;
        c.request_id(req.request_id());
        c.issuer(req.issuer());
        c.index(static_cast<std::uint32_t>(i));
        c.count(static_cast<std::uint32_t>(n));
        c.resolution_m(0.2);
        const std::size_t a = i * config_.map_chunk_bytes;
        const std::size_t b = std::min(bytes.size(), a + config_.map_chunk_bytes);
        if (a < b) c.data().assign(bytes.begin() + static_cast<std::ptrdiff_t>(a),
                                   bytes.begin() + static_cast<std::ptrdiff_t>(b));
        std::lock_guard<std::mutex> lock(impl_->write_mutex);
        impl_->chunks.write(c);
      }
    }
  }
}

void FakeFlight::publishStatus(const ground::app::StatusSample& s) {
  auto m = ground::app::toMsg(s);
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  impl_->status.write(m);
}

namespace {
msg::Event makeEvent(double t_s, std::uint32_t seq, const char* source, const std::string& code,
                     const std::string& text) {
  msg::Event e;
  e.stamp(dds::stampNs(static_cast<std::int64_t>(t_s * 1e9)));
  e.seq(seq);
  e.source(source);
  e.severity(msg::SEVERITY_WARNING);
  e.code(code);
  e.text(text);
  return e;
}
}  // namespace

void FakeFlight::publishFlightEvent(double t_s, std::uint32_t seq, const std::string& code,
                                    const std::string& text) {
  auto e = makeEvent(t_s, seq, "flight", code, text);
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  impl_->flight_events.write(e);
}

void FakeFlight::publishSimEvent(double t_s, std::uint32_t seq, const std::string& code,
                                 const std::string& text) {
  auto e = makeEvent(t_s, seq, "sim", code, text);
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  impl_->sim_events.write(e);
}

void FakeFlight::publishBattery(double t_s, double soc, double used_J, double capacity_J, double power_W) {
  msg::BatteryState b;
  b.stamp(dds::stampNs(static_cast<std::int64_t>(t_s * 1e9)));
  b.soc(soc);
  b.energy_used_J(used_J);
  b.capacity_J(capacity_J);
  b.power_W(power_W);
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  impl_->battery.write(b);
}

bool FakeFlight::statusMatched() const { return impl_->status.matched() > 0; }

bool FakeFlight::telemetryMatched() const {
  return impl_->status.matched() > 0 && impl_->flight_events.matched() > 0 &&
         impl_->sim_events.matched() > 0 && impl_->battery.matched() > 0;
}

std::vector<mission::MissionPlan> FakeFlight::plans() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return plans_;
}

std::vector<ReceivedCommand> FakeFlight::commands() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return commands_;
}

int FakeFlight::mapRequests() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return map_requests_;
}

}  // namespace mcq::testing
