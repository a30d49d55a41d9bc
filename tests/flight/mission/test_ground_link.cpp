// The ground-link watch on a fake time sequence: a 200 Hz step clock, the
// flight's status every 0.5 s, and a ground that echoes each status after a
// delay, or stops, or comes back.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "mission/ground_link.hpp"

namespace mcq::mission {
namespace {

using Change = GroundLinkWatch::Change;

struct Seen {
  double t_s;
  Change change;
};

// Steps the watch from t0 to t1 at 200 Hz; the ground echoes the status of
// every half second `delay_s` later while `ground_up(t)` says so.
template <class Up>
std::vector<Seen> fly(GroundLinkWatch& w, double t0, double t1, double delay_s, Up ground_up,
                      std::vector<double>* homes = nullptr) {
  std::vector<Seen> seen;
  for (long k = static_cast<long>(t0 * 200 + 0.5); k <= static_cast<long>(t1 * 200 + 0.5); ++k) {
    const double t = static_cast<double>(k) / 200.0;
    const double echoed = t - delay_s;  // the status at echoed's half second reaches the ground now
    if (ground_up(t) && echoed >= 0.0 && k % 10 == 0) {
      const double status_t = static_cast<double>(static_cast<long>(echoed * 2.0)) / 2.0;
      w.onHeartbeat(status_t);
    }
    const auto u = w.update(t);
    if (u.change != Change::None) seen.push_back({t, u.change});
    if (u.turn_home && homes) homes->push_back(t);
  }
  return seen;
}

TEST(GroundLink, ConfigIsChecked) {
  GroundLinkConfig c;
  c.lost_after_s = 0.0;
  EXPECT_THROW(GroundLinkWatch{c}, std::invalid_argument);
  c.lost_after_s = 5.0;
  c.home_after_s = -1.0;
  EXPECT_THROW(GroundLinkWatch{c}, std::invalid_argument);
}

TEST(GroundLink, NothingIsJudgedBeforeTheStart) {
  GroundLinkWatch w;
  w.onHeartbeat(0.0);
  EXPECT_FALSE(w.armed());
  EXPECT_FALSE(w.lossDue(100.0));
  EXPECT_EQ(w.update(100.0).change, Change::None);
}

TEST(GroundLink, ALiveGroundIsNeverLost) {
  GroundLinkWatch w;
  w.onHeartbeat(0.0);
  w.missionStarted(0.0);
  EXPECT_TRUE(w.armed());
  const auto seen = fly(w, 0.0, 120.0, 0.8, [](double) { return true; });
  EXPECT_TRUE(seen.empty());
  EXPECT_FALSE(w.lost());
}

TEST(GroundLink, LossIsDeclaredLostAfterSecondsAfterTheLastEchoedStatus) {
  GroundLinkConfig c;
  c.lost_after_s = 5.0;
  GroundLinkWatch w(c);
  w.onHeartbeat(0.0);
  w.missionStarted(0.0);
  // The ground stops at 20 s; its last heartbeat (at 19.95... 20.0) echoed the status of 19.0 (0.8 s delay).
  const auto seen = fly(w, 0.0, 60.0, 0.8, [](double t) { return t < 20.0; });
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].change, Change::Lost);
  EXPECT_NEAR(seen[0].t_s, 19.0 + 5.0 + 0.005, 1e-9);  // the first step past 5 s after the proof
  EXPECT_NEAR(w.proof_s(), 19.0, 1e-12);
  EXPECT_TRUE(w.lost());
  EXPECT_EQ(w.losses(), 1u);
}

TEST(GroundLink, ReconnectionIsAnEventAndTheSameSequenceGivesTheSameEvents) {
  const auto run = [] {
    GroundLinkWatch w;
    w.onHeartbeat(0.0);
    w.missionStarted(0.0);
    return fly(w, 0.0, 90.0, 0.3, [](double t) { return t < 30.0 || t >= 50.0; });
  };
  const auto a = run();
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].change, Change::Lost);
  EXPECT_EQ(a[1].change, Change::Restored);
  EXPECT_NEAR(a[1].t_s, 50.0, 1e-9);  // the first heartbeat back echoes the status of 49.5
  const auto b = run();
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t_s, b[i].t_s);
    EXPECT_EQ(a[i].change, b[i].change);
  }
}

TEST(GroundLink, AStaleHeartbeatDoesNotRestoreTheLink) {
  GroundLinkWatch w;
  w.onHeartbeat(0.0);
  w.missionStarted(0.0);
  w.onHeartbeat(10.0);
  EXPECT_TRUE(w.lossDue(15.01));
  EXPECT_EQ(w.update(15.01).change, Change::Lost);
  w.onHeartbeat(9.5);  // an old echo: the ground still has not heard the flight since 10 s
  EXPECT_EQ(w.update(16.0).change, Change::None);
  EXPECT_TRUE(w.lost());
  w.onHeartbeat(15.5);
  EXPECT_EQ(w.update(16.0).change, Change::Restored);
}

TEST(GroundLink, HomeAfterSecondsOfLossOnceAndNotIfItComesBackBefore) {
  GroundLinkConfig c;
  c.lost_after_s = 5.0;
  c.home_on_loss = true;
  c.home_after_s = 10.0;
  {
    GroundLinkWatch w(c);
    w.onHeartbeat(0.0);
    w.missionStarted(0.0);
    std::vector<double> homes;
    fly(w, 0.0, 100.0, 0.5, [](double t) { return t < 20.0; }, &homes);
    ASSERT_EQ(homes.size(), 1u);
    EXPECT_NEAR(homes[0], w.lostAt_s() + 10.0, 1e-9);
  }
  {
    GroundLinkWatch w(c);
    w.onHeartbeat(0.0);
    w.missionStarted(0.0);
    std::vector<double> homes;
    // Back 8 s after the loss, within the 10 s.
    const auto seen = fly(w, 0.0, 100.0, 0.5, [](double t) { return t < 20.0 || t > 33.0; }, &homes);
    EXPECT_EQ(seen.size(), 2u);
    EXPECT_TRUE(homes.empty());
  }
  {
    GroundLinkConfig keep = c;
    keep.home_on_loss = false;  // keep exploring
    GroundLinkWatch w(keep);
    w.onHeartbeat(0.0);
    w.missionStarted(0.0);
    std::vector<double> homes;
    fly(w, 0.0, 100.0, 0.5, [](double t) { return t < 20.0; }, &homes);
    EXPECT_TRUE(homes.empty());
    EXPECT_TRUE(w.lost());
  }
}

TEST(GroundLink, NeverHeardIsNotWatchedUntilTheFirstHeartbeat) {
  GroundLinkWatch w;
  w.missionStarted(0.0);
  EXPECT_FALSE(w.armed());
  EXPECT_EQ(w.update(100.0).change, Change::None);
  w.onHeartbeat(99.5);
  EXPECT_TRUE(w.armed());
  EXPECT_EQ(w.update(100.0).change, Change::None);
  EXPECT_EQ(w.update(104.6).change, Change::Lost);
}

TEST(GroundLink, NothingAfterTheMissionsEnd) {
  GroundLinkWatch w;
  w.onHeartbeat(0.0);
  w.missionStarted(0.0);
  w.missionEnded();
  EXPECT_FALSE(w.lossDue(60.0));
  EXPECT_EQ(w.update(60.0).change, Change::None);
}

}  // namespace
}  // namespace mcq::mission
