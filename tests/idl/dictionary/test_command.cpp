#include <gtest/gtest.h>

#include "mission/command.hpp"

namespace mcq::mission {
namespace {

TEST(Commands, RoundTripNames) {
  for (int i = 0; i <= static_cast<int>(CommandKind::Abort); ++i) {
    const auto k = static_cast<CommandKind>(i);
    ASSERT_EQ(parseCommandKind(toString(k)), k);
  }
  EXPECT_EQ(parseCommandKind("ABORT"), CommandKind::Abort);
  EXPECT_EQ(parseCommandKind("Home"), CommandKind::Home);
  EXPECT_FALSE(parseCommandKind("explode").has_value());
  EXPECT_FALSE(parseCommandKind("").has_value());
  EXPECT_FALSE(parseCommandKind("star").has_value());
}

TEST(Phases, RoundTripNamesAndAirborne) {
  for (int i = 0; i <= static_cast<int>(Phase::Failsafe); ++i) {
    const auto p = static_cast<Phase>(i);
    ASSERT_EQ(parsePhase(toString(p)), p);
  }
  EXPECT_STREQ(toString(Phase::Reposition), "reposition");
  EXPECT_FALSE(parsePhase("flying").has_value());
  EXPECT_FALSE(isAirborne(Phase::Idle));
  EXPECT_FALSE(isAirborne(Phase::Landed));
  EXPECT_TRUE(isAirborne(Phase::Explore));
  EXPECT_TRUE(isAirborne(Phase::Failsafe));
}

}  // namespace
}  // namespace mcq::mission
