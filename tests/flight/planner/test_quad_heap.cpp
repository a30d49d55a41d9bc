// The D*+ key queue against the standard library on random operations: the
// 4-ary heap pops what std::priority_queue pops.
#include <gtest/gtest.h>

#include <queue>
#include <random>

#include "planner/quad_heap.hpp"

namespace mcq::planner {
namespace {

struct Less {
  bool operator()(const std::pair<int, int>& a, const std::pair<int, int>& b) const { return a < b; }
};

TEST(PlannerQuadHeap, PopsInOrderLikePriorityQueue) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> key(0, 50), op(0, 2);
  QuadHeap<std::pair<int, int>, Less> heap;
  std::priority_queue<std::pair<int, int>, std::vector<std::pair<int, int>>, std::greater<>> ref;
  for (int i = 0; i < 20000; ++i) {
    if (op(rng) < 2 || ref.empty()) {  // pushes outnumber pops: the heap grows and shrinks
      const std::pair<int, int> x{key(rng), i};
      heap.push(x);
      ref.push(x);
    } else {
      ASSERT_EQ(heap.top(), ref.top()) << "step " << i;
      heap.pop();
      ref.pop();
    }
    ASSERT_EQ(heap.size(), ref.size());
  }
  while (!ref.empty()) {
    ASSERT_EQ(heap.top(), ref.top());
    heap.pop();
    ref.pop();
  }
  EXPECT_TRUE(heap.empty());
}

}  // namespace
}  // namespace mcq::planner
