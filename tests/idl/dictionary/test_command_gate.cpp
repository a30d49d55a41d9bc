// The flight's command gate: replays, stale commands and a start that does
// not name the accepted plan are refused and counted; the rest is admitted.
#include <gtest/gtest.h>

#include "mission/command_gate.hpp"

namespace mcq::mission {
namespace {

CommandEnvelope cmd(CommandKind k, std::uint64_t seq, std::int64_t expires_ns, const std::string& issuer = "ground") {
  CommandEnvelope c;
  c.kind = k;
  c.issuer = issuer;
  c.sequence = seq;
  c.expires_t_ns = expires_ns;
  if (k == CommandKind::Start) {
    c.plan_id = "p";
    c.plan_version = 2;
  }
  return c;
}
const PlanRef kPlan{"p", 2};
constexpr std::int64_t kS = 1000000000LL;

TEST(CommandGate, AdmitsIncreasingSequencesBeforeTheirExpiry) {
  CommandGate g;
  EXPECT_FALSE(g.admit(cmd(CommandKind::Start, 10, 30 * kS), 0, kPlan));
  EXPECT_FALSE(g.admit(cmd(CommandKind::Pause, 11, 40 * kS), 12 * kS, kPlan));
  EXPECT_FALSE(g.admit(cmd(CommandKind::Resume, 500, 40 * kS), 40 * kS, kPlan));  // at the expiry: still valid
  EXPECT_EQ(g.refused(), 0u);
}

TEST(CommandGate, AReplayIsRefusedAndCounted) {
  CommandGate g;
  ASSERT_FALSE(g.admit(cmd(CommandKind::Pause, 7, 30 * kS), kS, kPlan));
  const auto same = g.admit(cmd(CommandKind::Pause, 7, 30 * kS), 2 * kS, kPlan);
  ASSERT_TRUE(same);
  EXPECT_NE(same->find("replay: sequence 7 of ground is not above its last, 7"), std::string::npos) << *same;
  EXPECT_TRUE(g.admit(cmd(CommandKind::Land, 3, 30 * kS), 2 * kS, kPlan));  // older
  EXPECT_EQ(g.replays(), 2u);
  EXPECT_EQ(g.refused(), 2u);
  // Sequences are per issuer.
  EXPECT_FALSE(g.admit(cmd(CommandKind::Pause, 3, 30 * kS, "ground-2"), 2 * kS, kPlan));
}

TEST(CommandGate, AStaleCommandIsRefusedAndDoesNotUseUpItsSequence) {
  CommandGate g;
  const auto why = g.admit(cmd(CommandKind::Land, 5, 10 * kS), 11 * kS, kPlan);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("stale: expired at mission time 10.000 s, now 11.000 s"), std::string::npos) << *why;
  EXPECT_EQ(g.stale(), 1u);
  EXPECT_FALSE(g.admit(cmd(CommandKind::Land, 5, 20 * kS), 11 * kS, kPlan));
}

TEST(CommandGate, AStartMustNameTheAcceptedPlan) {
  CommandGate g;
  auto c = cmd(CommandKind::Start, 1, 30 * kS);
  c.plan_version = 1;
  auto why = g.admit(c, 0, kPlan);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, "start names plan 'p' v1, the accepted plan is 'p' v2");
  c.sequence = 2;
  why = g.admit(c, 0, PlanRef{});
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, "start names plan 'p' v1, the accepted plan is none");
  c.plan_id.clear();
  c.sequence = 3;
  EXPECT_EQ(g.admit(c, 0, kPlan).value_or(""), "start names no plan");
  EXPECT_EQ(g.refused(), 3u);
  EXPECT_EQ(g.replays() + g.stale(), 0u);
}

TEST(CommandGate, ACommandWithoutSequenceExpiryOrIssuerIsRefused) {
  CommandGate g;
  EXPECT_TRUE(g.admit(cmd(CommandKind::Pause, 0, 30 * kS), 0, kPlan));
  EXPECT_TRUE(g.admit(cmd(CommandKind::Pause, 1, 0), 0, kPlan));
  EXPECT_TRUE(g.admit(cmd(CommandKind::Pause, 1, 30 * kS, ""), 0, kPlan));
  EXPECT_EQ(g.refused(), 3u);
}

TEST(CommandGate, IssuersAreBounded) {
  CommandGate g;
  for (std::size_t i = 0; i < CommandGate::kMaxIssuers; ++i)
    ASSERT_FALSE(g.admit(cmd(CommandKind::Pause, 1, 30 * kS, "g" + std::to_string(i)), 0, kPlan));
  EXPECT_TRUE(g.admit(cmd(CommandKind::Pause, 1, 30 * kS, "one-more"), 0, kPlan));
  EXPECT_FALSE(g.admit(cmd(CommandKind::Pause, 2, 30 * kS, "g0"), 0, kPlan));
}

}  // namespace
}  // namespace mcq::mission
