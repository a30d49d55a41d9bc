// Mutated copies of a valid plan: each must parse or throw PlanError with at
// least one issue naming a field -- never another exception, never a crash.
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "plan/plan_yaml.hpp"

namespace mcq::ground {
namespace {

std::string mutate(std::string s, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> op(0, 3), byte(0, 255), count(1, 4);
  const int n = count(rng);
  for (int k = 0; k < n && !s.empty(); ++k) {
    std::uniform_int_distribution<std::size_t> pos(0, s.size() - 1);
    const std::size_t i = pos(rng);
    switch (op(rng)) {
      case 0: s[i] = static_cast<char>(byte(rng)); break;                 // flip a byte
      case 1: s.erase(i, 1 + i % 7); break;                               // delete a run
      case 2: s.insert(i, 1, "[]{}:,-&*!|>'\"#%@ \n\t"[i % 21]); break;   // YAML punctuation
      default: s.insert(i, s.substr(pos(rng), 1 + i % 13)); break;        // duplicate a piece
    }
  }
  return s;
}

void mutationsOf(const std::string& plan_file, std::uint64_t seed);

TEST(PlanMutations, NeverCrashOnlyPlanError) { mutationsOf("default.yaml", 12345); }

// The trajectory plan: pieces, shapes and their numbers mutated the same way.
TEST(PlanMutations, TrajectoryPlanNeverCrashOnlyPlanError) { mutationsOf("control-test.yaml", 54321); }

void mutationsOf(const std::string& plan_file, std::uint64_t seed) {
  std::ifstream f(std::string(MCQ_SOURCE_DIR) + "/ground/plans/" + plan_file);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string base = ss.str();
  ASSERT_FALSE(base.empty());
  std::mt19937_64 rng(seed);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 1500; ++i) {
    const std::string text = mutate(base, rng);
    try {
      parsePlanYaml(text);
      ++accepted;
    } catch (const PlanError& e) {
      ++rejected;
      ASSERT_FALSE(e.issues().empty());
      for (const auto& issue : e.issues()) ASSERT_FALSE(issue.field.empty()) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "non-PlanError exception " << e.what() << " for:\n" << text;
    }
  }
  // Both outcomes occur (comments absorb some mutations); the counts are
  // deterministic for the seed but not asserted exactly.
  EXPECT_GT(rejected, 100);
  EXPECT_GT(accepted, 10);
}

}  // namespace
}  // namespace mcq::ground
