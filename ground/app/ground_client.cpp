#include "app/ground_client.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>

#include "mcq_missionPubSubTypes.h"

#include "app/convert.hpp"
#include "app/dds_wait.hpp"
#include "dds/node.hpp"
#include "dds/topics.hpp"

namespace mcq::ground::app {

namespace {

std::string secondsText(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// "10.02": the time an answer took, as the outcome names it.
std::string roundTripText(Clock::time_point sent) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", secondsSince(sent));
  return buf;
}

std::int64_t wallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::string defaultIssuer() { return "ground-" + std::to_string(::getpid()); }

std::uint32_t nextCommandId() {
  static std::atomic<std::uint32_t> counter{0};
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  std::uint32_t id = static_cast<std::uint32_t>(us) + counter.fetch_add(1);
  return id == 0 ? 1 : id;
}

std::uint64_t nextCommandSequence() {
  static std::mutex m;
  static std::uint64_t last = 0;
  std::lock_guard<std::mutex> lock(m);
  const auto us = static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                                 std::chrono::system_clock::now().time_since_epoch())
                                                 .count());
  last = std::max(last + 1, us);
  return last;
}

GroundClient::GroundClient(const Config& config) : config_(config) {
  if (config_.issuer.empty()) config_.issuer = defaultIssuer();
  node_ = std::make_unique<dds::Node>(config_.issuer, config_.domain_id, dds::topology::Process::Ground);
}

GroundClient::~GroundClient() = default;

bool GroundClient::awaitSendAfter() {
  if (config_.send_after_file.empty()) return true;
  // Discovery goes on meanwhile (Fast DDS's own threads); this only waits.
  while (::access(config_.send_after_file.c_str(), F_OK) != 0) {
    if (config_.stop && config_.stop->load()) return false;
    node_->wait(std::chrono::milliseconds(50));
  }
  return true;
}

Outcome GroundClient::upload(const mission::MissionPlan& plan, double timeout_s) {
  auto writer = node_->writer(dds::topics::kPlan);
  auto acks = node_->reader(dds::topics::kPlanAck);
  const auto deadline = deadlineAfter(timeout_s);

  // Transient-local: written once, delivered to every flight stack that
  // matches while this writer lives -- so it lives until the ack arrives.
  const std::int64_t written_ns = wallNs();
  msg::MissionPlan m = dds::planToMsg(plan, written_ns);
  if (!writer.write(m)) return {kExitFailed, "could not publish the plan (DDS write failed)"};
  // No flight stack matched by half the timeout: join the domain again once
  // (dds::Node::rejoin: a pair Fast DDS left unmatched), and write the plan
  // again from the new writer. Not over a delayed link (--link-delay), where
  // discovery itself takes many round trips.
  const auto rejoin_at = deadlineAfter(timeout_s / 2.0);
  bool rejoined = false;

  // The ack topic is latched too: an ack of an earlier upload of the same
  // (plan_id, version) may arrive first, and may not fit this upload (same
  // id and version, other content: the flight rejects it). Prefer an ack
  // written after this upload (source timestamp, same-host clocks); fall
  // back to an older one only at the deadline (clocks may disagree).
  msg::PlanAck ack;
  eprosima::fastdds::dds::SampleInfo info;
  std::optional<msg::PlanAck> fresh, stale;
  waitUntil(*node_, deadline, [&] {
    if (!rejoined && config_.link_delay_s == 0.0 && writer.matched() == 0 && Clock::now() >= rejoin_at) {
      rejoined = true;
      node_->rejoin();
      writer.write(m);
    }
    while (acks.take(ack, info)) {
      if (ack.plan_id() != plan.plan_id || ack.version() != plan.version) continue;
      const auto& ts = info.source_timestamp;
      const std::int64_t ack_ns = static_cast<std::int64_t>(ts.seconds()) * 1000000000LL + ts.nanosec();
      if (ack_ns >= written_ns)
        fresh = ack;
      else
        stale = ack;
    }
    return fresh.has_value();
  });
  const std::string what = "plan '" + plan.plan_id + "' version " + std::to_string(plan.version);
  if (!fresh && !stale) {
    const bool seen = writer.matched() > 0;
    return {kExitNoAnswer, "no flight stack answered within " + secondsText(timeout_s) + " s" +
                               (seen ? " (a flight stack was discovered but sent no plan ack)"
                                     : " (none discovered)")};
  }
  const msg::PlanAck& a = fresh ? *fresh : *stale;
  const std::string note = fresh ? "" : " (the flight's answer to an earlier upload of this plan)";
  // Let the reliable protocol finish acknowledging before the writer goes.
  writer.raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
  if (a.accepted())
    return {kExitOk, what + " accepted" +
                         (a.reason().empty() || a.reason() == "accepted" ? "" : " (flight: " + a.reason() + ")") + note};
  return {kExitRejected, what + " rejected: " + a.reason() + note};
}

Outcome GroundClient::command(mission::CommandKind kind, double timeout_s, const mission::PlanRef& plan) {
  if (kind == mission::CommandKind::Start && plan.plan_id.empty())
    return {kExitRejected, "a start must name the plan it starts (plan id and version)"};
  auto writer = node_->writer(dds::topics::kCommand);
  auto acks = node_->reader(dds::topics::kCommandAck);
  auto status = node_->reader(dds::topics::kStatus);
  const std::string name = mission::toString(kind);
  if (!awaitSendAfter()) return {kExitNoAnswer, "command '" + name + "' not sent: stopped before " + config_.send_after_file};
  const auto deadline = deadlineAfter(timeout_s);
  const std::string no_ack = "command '" + name + "' not acknowledged within " +
                             secondsText(timeout_s) + " s";

  // Commands are volatile (a restarted flight must not replay them): send
  // only once the flight's command reader and its ack writer are matched.
  const auto rejoin_at = deadlineAfter(timeout_s / 2.0);
  bool rejoined = false;
  if (!waitUntil(*node_, deadline, [&] {
        if (writer.matched() > 0 && acks.matched() > 0) return true;
        // As in upload(): join the domain again once (not over a delayed
        // link, where discovery itself takes many round trips).
        if (!rejoined && config_.link_delay_s == 0.0 && Clock::now() >= rejoin_at) {
          rejoined = true;
          node_->rejoin();
        }
        return false;
      }))
    return {kExitNoAnswer, no_ack + " (no flight stack discovered)"};

  // The flight's mission time, from its newest status (transient local: a
  // flight that publishes any has it here soon after the match).
  std::int64_t mission_ns = 0;
  bool have_status = false;
  msg::MissionStatus st;
  // A status is written at 2 Hz of mission time; over a delayed link the
  // first one after the match takes a round trip more.
  const auto status_deadline =
      std::min(deadline, deadlineAfter(1.0 + 2.0 * config_.link_delay_s));
  waitUntil(*node_, status_deadline, [&] {
    while (status.take(st)) {
      mission_ns = std::max<std::int64_t>(mission_ns, st.stamp().t_ns());
      have_status = true;
    }
    return have_status;
  });
  while (status.take(st)) mission_ns = std::max<std::int64_t>(mission_ns, st.stamp().t_ns());

  msg::MissionCommand cmd;
  cmd.stamp(stampNs(wallNs()));
  cmd.command_id(nextCommandId());
  cmd.issuer(config_.issuer);
  cmd.kind(dds::commandToMsg(kind));
  cmd.sequence_number(nextCommandSequence());
  cmd.expires_t_ns(mission_ns + static_cast<std::int64_t>(config_.command_valid_for_s * 1e9));
  if (kind == mission::CommandKind::Start) {
    cmd.plan_id(plan.plan_id);
    cmd.plan_version(plan.version);
  }
  const auto sent = Clock::now();
  if (!writer.write(cmd)) return {kExitFailed, "could not publish the command (DDS write failed)"};

  msg::CommandAck ack;
  bool got = false;
  waitUntil(*node_, deadline, [&] {
    while (acks.take(ack)) {
      if (ack.command_id() == cmd.command_id() && ack.issuer() == cmd.issuer()) {
        got = true;
        return true;
      }
    }
    return false;
  });
  if (!got) return {kExitNoAnswer, no_ack};
  // The time from the write to the ack: the link's round trip and the
  // flight's answer (docs/ground-link.md measures the delay with it).
  const std::string rtt = "; ack " + roundTripText(sent) + " s after sending";
  if (ack.accepted())
    return {kExitOk, "command '" + name + "' accepted" + (ack.reason().empty() ? "" : " (flight: " + ack.reason() + ")") + rtt};
  return {kExitRejected, "command '" + name + "' rejected: " + ack.reason() + rtt};
}

MapResult GroundClient::fetchMap(double timeout_s) {
  MapResult result;
  auto writer = node_->writer(dds::topics::kMapRequest);
  auto chunks = node_->reader(dds::topics::kMapChunk);
  if (!awaitSendAfter()) {
    result.outcome = {kExitNoAnswer, "map not asked for: stopped before " + config_.send_after_file};
    return result;
  }
  const auto deadline = deadlineAfter(timeout_s);
  const std::string late = "no complete map within " + secondsText(timeout_s) + " s";

  if (!waitUntil(*node_, deadline, [&] { return writer.matched() > 0 && chunks.matched() > 0; })) {
    result.outcome = {kExitNoAnswer, late + " (no flight stack discovered)"};
    return result;
  }
  msg::MapRequest req;
  req.stamp(stampNs(wallNs()));
  req.request_id(nextCommandId());
  req.issuer(config_.issuer);
  if (!writer.write(req)) {
    result.outcome = {kExitFailed, "could not publish the map request (DDS write failed)"};
    return result;
  }

  MapAssembler assembler(req.request_id(), req.issuer());
  msg::MapChunk chunk;
  bool failed = false;
  // Chunks are volatile: a flight that replies before it has matched our
  // chunk reader loses them. Asking again (same request id) is idempotent:
  // the assembler ignores chunks it already has.
  // Over a delayed link the first chunk cannot come before a round trip.
  const auto kResendEvery = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(4.0 + 2.0 * config_.link_delay_s));
  const auto sent = Clock::now();
  auto next_resend = Clock::now() + kResendEvery;
  waitUntil(*node_, deadline, [&] {
    if (Clock::now() >= next_resend && !assembler.complete()) {
      writer.write(req);
      next_resend = Clock::now() + kResendEvery;
    }
    while (chunks.take(chunk)) {
      const auto st = assembler.add(viewOf(chunk));
      if (st == MapAssembler::Status::Error) failed = true;
      if (st == MapAssembler::Status::Complete || failed) return true;
    }
    return false;
  });
  result.chunks = assembler.received();
  if (failed) {
    result.outcome = {kExitFailed, "map transfer failed: " + assembler.error()};
  } else if (!assembler.complete()) {
    result.outcome = {kExitNoAnswer, late + " (" + std::to_string(assembler.received()) + " of " +
                                         (assembler.count() ? std::to_string(assembler.count()) : "?") +
                                         " chunks received)"};
  } else {
    result.bytes = assembler.bytes();
    result.resolution_m = assembler.resolution_m();
    result.outcome = {kExitOk, "map received: " + std::to_string(result.bytes.size()) + " bytes in " +
                                   std::to_string(result.chunks) + " chunks, " + roundTripText(sent) +
                                   " s after the request"};
  }
  return result;
}

}  // namespace mcq::ground::app
