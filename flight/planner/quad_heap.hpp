#pragma once
// Min-heap with four children per node: half the depth of a binary heap, and
// the four children of a node share a cache line or two. The D*+ queue pops
// and pushes once or more per expansion; with std::priority_queue these were
// ~30 % of a worst-case repair (callgrind, bench_dstar case 1).
#include <cstddef>
#include <utility>
#include <vector>

namespace mcq::planner {

// Less(a, b): a has priority over b.
template <typename T, typename Less>
class QuadHeap {
 public:
  bool empty() const { return v_.empty(); }
  std::size_t size() const { return v_.size(); }
  std::size_t capacity() const { return v_.capacity(); }
  const T& top() const { return v_.front(); }
  void clear() { v_.clear(); }
  void reserve(std::size_t n) { v_.reserve(n); }

  void push(const T& x) {
    std::size_t i = v_.size();
    v_.push_back(x);
    while (i > 0) {
      const std::size_t p = (i - 1) / 4;
      if (!less_(x, v_[p])) break;
      v_[i] = v_[p];
      i = p;
    }
    v_[i] = x;
  }

  void pop() {
    const T x = v_.back();
    v_.pop_back();
    const std::size_t n = v_.size();
    if (n == 0) return;
    std::size_t i = 0;
    while (true) {
      const std::size_t c0 = 4 * i + 1;
      if (c0 >= n) break;
      std::size_t best = c0;
      const std::size_t end = c0 + 4 < n ? c0 + 4 : n;
      for (std::size_t c = c0 + 1; c < end; ++c)
        if (less_(v_[c], v_[best])) best = c;
      if (!less_(v_[best], x)) break;
      v_[i] = v_[best];
      i = best;
    }
    v_[i] = x;
  }

 private:
  std::vector<T> v_;
  Less less_;
};

}  // namespace mcq::planner
