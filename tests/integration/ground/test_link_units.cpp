// The DDS-free and root-free pieces of a run with link conditions
// (docs/ground-link.md): the delay line's schedule, the names and command
// lines of the ground's namespace, what a run needs before it starts, the
// transports chosen from the environment, and the summary's symbolic domain.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/delay_line.hpp"
#include "app/link_namespace.hpp"
#include "app/scenario_runner.hpp"
#include "dds/transport_env.hpp"

namespace mcq::ground::app {
namespace {

std::string joined(const Argv& a) {
  std::string s;
  for (const auto& x : a) s += (s.empty() ? "" : " ") + x;
  return s;
}

TEST(DelayLine, HoldsEveryPacketForTheDelayAndLetsThemGoInOrder) {
  DelayLine line({5.0, 0.0, 1});
  EXPECT_FALSE(line.due(100.0));
  EXPECT_TRUE(line.arrived(1, 10.0));
  EXPECT_TRUE(line.arrived(2, 10.5));
  EXPECT_TRUE(line.arrived(7, 12.0));  // ids need not be consecutive
  EXPECT_DOUBLE_EQ(line.nextDue_s(), 15.0);
  EXPECT_FALSE(line.due(14.999));
  ASSERT_TRUE(line.due(15.0));
  EXPECT_EQ(line.held(), 2u);
  // Two due at once (2 at 15.5 s, 7 at 17 s): one batch verdict up to the newer id.
  const auto both = line.due(17.0);
  ASSERT_TRUE(both);
  EXPECT_EQ(*both, 7u);
  EXPECT_EQ(line.held(), 0u);
  EXPECT_TRUE(std::isinf(line.nextDue_s()));
  EXPECT_EQ(line.stats().packets, 3u);
  EXPECT_EQ(line.stats().released, 3u);
  EXPECT_EQ(line.stats().dropped, 0u);
  EXPECT_EQ(line.stats().most_held, 3u);
}

TEST(DelayLine, BatchesEveryPacketDueUpToTheNewest) {
  DelayLine line({1.0, 0.0, 1});
  for (std::uint32_t i = 1; i <= 10; ++i) line.arrived(i, 0.1 * i);
  const auto id = line.due(1.55);  // packets 1..5 came by 0.5 s
  ASSERT_TRUE(id);
  EXPECT_EQ(*id, 5u);
  EXPECT_EQ(line.held(), 5u);
}

TEST(DelayLine, DropsAboutTheLossFractionAndTheSameForASeed) {
  DelayLine a({0.0, 0.05, 42}), b({0.0, 0.05, 42});
  std::uint64_t same = 0;
  constexpr std::uint32_t n = 200000;
  for (std::uint32_t i = 1; i <= n; ++i) same += a.arrived(i, 0.0) == b.arrived(i, 0.0) ? 1 : 0;
  EXPECT_EQ(same, n);
  const double f = static_cast<double>(a.stats().dropped) / n;
  EXPECT_NEAR(f, 0.05, 0.003) << a.stats().dropped;
  DelayLine none({0.0, 0.0, 42});
  for (std::uint32_t i = 1; i <= 1000; ++i) EXPECT_TRUE(none.arrived(i, 0.0));
  EXPECT_THROW(DelayLine({-1.0, 0.0, 1}), std::invalid_argument);
  EXPECT_THROW(DelayLine({1.0, 1.5, 1}), std::invalid_argument);
}

TEST(LinkNamespace, NamesAndAddressesComeFromTheDomain) {
  const auto n = LinkNames::forDomain(77);
  EXPECT_EQ(n.netns, "mcq-g77");
  EXPECT_EQ(n.vehicle_if, "mcq-vr77");
  EXPECT_EQ(n.ground_if, "mcq-vg77");
  EXPECT_EQ(n.vehicle_ip, "10.231.77.1");
  EXPECT_EQ(n.ground_ip, "10.231.77.2");
  // An interface name has at most 15 characters.
  EXPECT_LE(LinkNames::forDomain(232).vehicle_if.size(), 15u);
  EXPECT_THROW(LinkNames::forDomain(233), std::invalid_argument);
  EXPECT_THROW(LinkNames::forDomain(-1), std::invalid_argument);
}

TEST(LinkNamespace, SetupMakesTheNamespaceThePairAndTheMulticastRoute) {
  const auto n = LinkNames::forDomain(5);
  std::vector<std::string> lines;
  for (const auto& c : linkSetupCommands(n, "/sbin/ip")) lines.push_back(joined(c));
  auto has = [&](const std::string& l) { return std::find(lines.begin(), lines.end(), l) != lines.end(); };
  EXPECT_TRUE(has("/sbin/ip netns add mcq-g5"));
  EXPECT_TRUE(has("/sbin/ip link add mcq-vr5 type veth peer name mcq-vg5 netns mcq-g5"));
  EXPECT_TRUE(has("/sbin/ip addr add 10.231.5.1/30 dev mcq-vr5"));
  EXPECT_TRUE(has("/sbin/ip -n mcq-g5 addr add 10.231.5.2/30 dev mcq-vg5"));
  EXPECT_TRUE(has("/sbin/ip link set mcq-vr5 mtu 65535 up"));
  EXPECT_TRUE(has("/sbin/ip -n mcq-g5 link set mcq-vg5 mtu 65535 up"));
  EXPECT_TRUE(has("/sbin/ip -n mcq-g5 route add 224.0.0.0/4 dev mcq-vg5"));
  EXPECT_EQ(joined(linkSetupCommands(n, "/sbin/ip").front()), "/sbin/ip netns add mcq-g5");  // first of all
  const auto down = linkTeardownCommands(n, "/sbin/ip");
  ASSERT_EQ(down.size(), 2u);
  EXPECT_EQ(joined(down[0]), "/sbin/ip link del mcq-vr5");
  EXPECT_EQ(joined(down[1]), "/sbin/ip netns del mcq-g5");
}

TEST(LinkNamespace, NetemDelaysAndDropsOnBothEnds) {
  const auto n = LinkNames::forDomain(5);
  const auto c = netemCommands(n, {5.0, 0.05}, "/sbin/ip", "/sbin/tc");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(joined(c[0]), "/sbin/tc qdisc add dev mcq-vr5 root netem delay 5000ms loss 5% limit 200000");
  EXPECT_EQ(joined(c[1]),
            "/sbin/ip netns exec mcq-g5 /sbin/tc qdisc add dev mcq-vg5 root netem delay 5000ms loss 5% limit 200000");
  EXPECT_NE(joined(netemCommands(n, {0.25, 0.0}, "ip", "tc")[0]).find("delay 250ms loss 0%"), std::string::npos);
}

TEST(LinkNamespace, TheDelayLineQueuesBothDirectionsAtTheGroundEnd) {
  const auto n = LinkNames::forDomain(9);
  const auto rules = delayLineRules(n, "/sbin/ip", "/sbin/iptables");
  ASSERT_EQ(rules.size(), 2u);
  EXPECT_EQ(joined(rules[0]),
            "/sbin/ip netns exec mcq-g9 /sbin/iptables -w -A OUTPUT -o mcq-vg9 -j NFQUEUE --queue-num 0");
  EXPECT_EQ(joined(rules[1]),
            "/sbin/ip netns exec mcq-g9 /sbin/iptables -w -A INPUT -i mcq-vg9 -j NFQUEUE --queue-num 0");
  EXPECT_EQ(joined(delayLineCommand(n, {5.0, 0.05}, 3, "/sbin/ip", "/b/mcq_link_delay")),
            "/sbin/ip netns exec mcq-g9 /b/mcq_link_delay --queue 0 --delay-s 5 --loss 0.05 --seed 3");
}

TEST(LinkNamespace, AProcessInsideRunsUnderIpNetnsExecWithItsEnvironment) {
  const SpawnSpec spec{"/b/mcq_ground", {"record", "--out", "/r"}, "/r/logs/ground.log", {{"MCQ_DDS_UDP_ONLY", "1"}}};
  const SpawnSpec in = insideNamespace(spec, LinkNames::forDomain(3), "/sbin/ip");
  EXPECT_EQ(in.exe, "/sbin/ip");
  EXPECT_EQ(joined(in.args), "netns exec mcq-g3 /b/mcq_ground record --out /r");
  EXPECT_EQ(in.log_path, spec.log_path);
  EXPECT_EQ(in.env, spec.env);
}

TEST(LinkNamespace, WhatARunNeedsIsNamed) {
  LinkTools all{"/sbin/ip", "/sbin/tc", "/sbin/iptables", "/b/mcq_link_delay"};
  EXPECT_EQ(linkPrerequisiteProblem(0, all), "");
  EXPECT_NE(linkPrerequisiteProblem(1000, all).find("only root"), std::string::npos);
  EXPECT_NE(linkPrerequisiteProblem(1000, all).find("uid 1000"), std::string::npos);
  LinkTools no_ip = all;
  no_ip.ip.clear();
  EXPECT_NE(linkPrerequisiteProblem(0, no_ip).find("iproute2"), std::string::npos);
  LinkTools no_tc = all;
  no_tc.tc.clear();
  EXPECT_EQ(linkPrerequisiteProblem(0, no_tc), "");  // the delay line does without tc
  no_tc.iptables.clear();
  EXPECT_NE(linkPrerequisiteProblem(0, no_tc).find("neither `tc`"), std::string::npos);
}

class TransportEnv : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("MCQ_DDS_HOST_ONLY");
    ::unsetenv("MCQ_DDS_UDP_ONLY");
  }
  void TearDown() override { SetUp(); }
};

TEST_F(TransportEnv, OneProfileForEachChoiceAndBothRefused) {
  EXPECT_EQ(dds::transportsFromEnv().profile, "mcq.participant");
  ::setenv("MCQ_DDS_UDP_ONLY", "1", 1);
  EXPECT_EQ(dds::transportsFromEnv().profile, "mcq.participant.udp_only");
  EXPECT_EQ(dds::transportsText("mcq.participant.udp_only"), "UDPv4 (MCQ_DDS_UDP_ONLY=1)");
  ::setenv("MCQ_DDS_HOST_ONLY", "1", 1);
  auto both = dds::transportsFromEnv();
  EXPECT_TRUE(both.profile.empty());
  EXPECT_NE(both.error.find("exclude each other"), std::string::npos);
  ::setenv("MCQ_DDS_UDP_ONLY", "0", 1);
  EXPECT_EQ(dds::transportsFromEnv().profile, "mcq.participant.host_only");
  ::setenv("MCQ_DDS_UDP_ONLY", "yes", 1);
  EXPECT_NE(dds::transportsFromEnv().error.find("MCQ_DDS_UDP_ONLY must be 0 or 1, got 'yes'"), std::string::npos);
}

TEST(ScenarioRunner, TheGroundsNamespaceIsSymbolicInTheSummaryAndItsLinkInMachineTxt) {
  RunSummary s;
  s.domain = 77;
  s.layout = RunLayout::at("/r");
  s.steps = {{"record", "MCQ_DOMAIN=77 /sbin/ip netns exec mcq-g77 mcq_ground record", 0}};
  s.ground_link = "ground_link_packets_to_ground: 12 (3400 bytes)\n";
  const auto text = formatSummary(s);
  EXPECT_NE(text.find("command_record: MCQ_DOMAIN=$DOMAIN /sbin/ip netns exec mcq-g$DOMAIN mcq_ground record\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("ground_link_packets"), std::string::npos) << text;
  const auto machine = formatMachine(s);
  EXPECT_NE(machine.find("ground_link_packets_to_ground: 12 (3400 bytes)\n"), std::string::npos) << machine;
  EXPECT_NE(machine.find("the ground processes: UDPv4 (MCQ_DDS_UDP_ONLY=1)"), std::string::npos) << machine;
}

}  // namespace
}  // namespace mcq::ground::app
