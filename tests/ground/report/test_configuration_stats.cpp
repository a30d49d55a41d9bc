// Statistics of a configuration's runs over seeds (report/configuration_stats.hpp).
#include <cmath>

#include <gtest/gtest.h>

#include "report/configuration_stats.hpp"

namespace mcq::ground {
namespace {

CsvTable table() {
  return parseCsv(
      "label,explored_final_m3,energy_per_m3_J,repositions,source\n"
      "a__s1,100,10,n/a,x.csv\n"
      "b__s1,400,,1,y.csv\n"
      "a__s2,200,30,2,x.csv\n"
      "a__s3,600,nan,4,x.csv\n");
}

TEST(ConfigurationStats, MeanSampleStdMinMaxOverEachConfigurationsRuns) {
  const auto s = configurationStats(table(), {"a", "b", "a", "a"});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].configuration, "a") << "in order of first appearance";
  EXPECT_EQ(s[0].runs, (std::vector<std::string>{"a__s1", "a__s2", "a__s3"}));
  ASSERT_EQ(s[0].figures.size(), 3u) << "label and source are not figures";
  const auto& vol = s[0].figures[0];
  EXPECT_EQ(vol.name, "explored_final_m3");
  EXPECT_EQ(vol.n, 3u);
  EXPECT_DOUBLE_EQ(vol.mean, 300.0);
  EXPECT_DOUBLE_EQ(vol.stddev, std::sqrt((200.0 * 200 + 100.0 * 100 + 300.0 * 300) / 2.0)) << "n - 1";
  EXPECT_DOUBLE_EQ(vol.min, 100.0);
  EXPECT_DOUBLE_EQ(vol.max, 600.0);
  const auto& energy = s[0].figures[1];
  EXPECT_EQ(energy.n, 2u) << "nan does not count";
  EXPECT_DOUBLE_EQ(energy.mean, 20.0);
  EXPECT_EQ(s[0].figures[2].n, 2u) << "n/a does not count";
  // One run: no spread; a figure no run has: nan.
  EXPECT_DOUBLE_EQ(s[1].figures[0].stddev, 0.0);
  EXPECT_EQ(s[1].figures[1].n, 0u);
  EXPECT_TRUE(std::isnan(s[1].figures[1].mean));
  EXPECT_TRUE(groupsRuns(s));
  EXPECT_FALSE(groupsRuns(configurationStats(table(), {"1", "2", "3", "4"})));
}

TEST(ConfigurationStats, TablesCarryEveryFigure) {
  const auto s = configurationStats(table(), {"a", "b", "a", "a"});
  const std::string csv = configurationsCsv(s);
  const auto back = parseCsv(csv);
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(back.header[0], "configuration");
  EXPECT_EQ(back.rows[0][*back.column("runs")], "3");
  EXPECT_EQ(back.rows[0][*back.column("explored_final_m3_mean")], "300");
  EXPECT_EQ(back.rows[0][*back.column("energy_per_m3_J_n")], "2");
  EXPECT_EQ(back.rows[1][*back.column("energy_per_m3_J_mean")], "nan");
  const std::string md = configurationsMarkdown(s);
  EXPECT_NE(md.find("| a | 3 | 300 ± 265 |"), std::string::npos) << md;
  EXPECT_NE(md.find("n/a"), std::string::npos) << md;
}

TEST(ConfigurationStats, RefusesAMismatchedLabelling) {
  EXPECT_THROW(configurationStats(table(), {"a"}), std::invalid_argument);
}

}  // namespace
}  // namespace mcq::ground
