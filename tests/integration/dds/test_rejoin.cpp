// Node::rejoin (dds/node.hpp): a node that leaves the domain and joins it
// again keeps its Writer and Reader objects, matches its peers again with
// DDS-Security on, gets the latched sample again and carries new ones both
// ways; RejoinWatch says when a peer has been missing long enough.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "../test_domain.hpp"
#include "dds/node.hpp"
#include "mcq_missionPubSubTypes.h"

namespace {

namespace mdds = mcq::dds;
namespace msg = mcq::msg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Takes statuses until one with `seq` arrives or `timeout` passes.
bool receive(mdds::Node& node, mdds::Reader<msg::MissionStatus>& r, std::uint32_t seq, std::chrono::seconds timeout) {
  const auto end = Clock::now() + timeout;
  msg::MissionStatus s;
  while (Clock::now() < end) {
    while (r.take(s))
      if (s.seq() == seq) return true;
    node.wait(50ms);
  }
  return false;
}

bool matchedWithin(mdds::Reader<msg::MissionStatus>& r, std::chrono::seconds timeout) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (r.matched() > 0) return true;
    std::this_thread::yield();
  }
  return false;
}

msg::MissionStatus status(std::uint32_t seq) {
  msg::MissionStatus s;
  s.seq(seq);
  s.plan_id("rejoin-test");
  return s;
}

}  // namespace

TEST(Rejoin, AReaderThatRejoinsMatchesAgainAndGetsTheLatchedAndNewSamples) {
  const int domain = mcq::testing::reserveTestDomain(150, 232);
  mdds::Node flight("test-rejoin-flight", domain, mdds::topology::Process::Flight);
  mdds::Node ground("test-rejoin-ground", domain, mdds::topology::Process::Ground);
  auto w = flight.writer(mdds::topics::kStatus);
  auto r = ground.reader(mdds::topics::kStatus);
  ASSERT_TRUE(matchedWithin(r, 30s));
  auto s1 = status(1);
  w.write(s1);
  ASSERT_TRUE(receive(ground, r, 1, 30s));

  ground.rejoin();
  EXPECT_EQ(ground.rejoins(), 1);
  ASSERT_TRUE(matchedWithin(r, 30s)) << "the same Reader object matches the writer again";
  // mcq.status is transient local: the new participant's reader gets the
  // status written before it joined again.
  EXPECT_TRUE(receive(ground, r, 1, 30s));
  auto s2 = status(2);
  w.write(s2);
  EXPECT_TRUE(receive(ground, r, 2, 30s));
}

TEST(Rejoin, AWriterThatRejoinsIsHeardAgain) {
  const int domain = mcq::testing::reserveTestDomain(150, 232);
  mdds::Node flight("test-rejoin-flight", domain, mdds::topology::Process::Flight);
  mdds::Node ground("test-rejoin-ground", domain, mdds::topology::Process::Ground);
  auto w = flight.writer(mdds::topics::kStatus);
  auto r = ground.reader(mdds::topics::kStatus);
  ASSERT_TRUE(matchedWithin(r, 30s));

  flight.rejoin();
  flight.rejoin();
  EXPECT_EQ(flight.rejoins(), 2);
  const auto end = Clock::now() + 30s;
  while (w.matched() == 0 && Clock::now() < end) std::this_thread::yield();
  ASSERT_GT(w.matched(), 0) << "the same Writer object matches the reader again";
  auto s3 = status(3);
  w.write(s3);
  EXPECT_TRUE(receive(ground, r, 3, 30s));
}

TEST(RejoinWatch, DueOnlyAfterThePeerHasBeenMissingThatLongAndThenNotAgainAtOnce) {
  const auto t0 = Clock::now();
  mdds::RejoinWatch watch(10s, t0);
  EXPECT_FALSE(watch.due(false, t0 + 9s));
  EXPECT_TRUE(watch.due(false, t0 + 10s));
  EXPECT_FALSE(watch.due(false, t0 + 15s)) << "at most once per 10 s";
  EXPECT_TRUE(watch.due(false, t0 + 20s));
  EXPECT_FALSE(watch.due(true, t0 + 25s));
  EXPECT_FALSE(watch.due(false, t0 + 34s)) << "a match restarts the count";
  EXPECT_TRUE(watch.due(false, t0 + 35s));
}
