#pragma once
// Cell-by-cell comparison of two occupancy trees of the same resolution.
#include <cstddef>
#include <cstdint>

#include <octomap/OcTree.h>

namespace mcq::mapping::testing {

struct TreeAgreement {
  std::uint64_t known_either = 0;  ///< cells known in at least one tree
  std::uint64_t same_state = 0;    ///< known in both with equal occupancy
  std::uint64_t only_a = 0, only_b = 0, differ = 0;
  double fraction() const {
    return known_either ? static_cast<double>(same_state) / static_cast<double>(known_either)
                        : 1.0;
  }
};

namespace detail {
// Walks a's leaves (pruned leaves weighted by the cells they stand for) and looks
// each up in b at the same depth.
inline void walk(const octomap::OcTree& a, const octomap::OcTree& b, bool a_first,
                 TreeAgreement& out) {
  const unsigned max_depth = a.getTreeDepth();
  for (auto it = a.begin_leafs(), end = a.end_leafs(); it != end; ++it) {
    const std::uint64_t cells = 1ull << (3u * (max_depth - it.getDepth()));
    const octomap::OcTreeNode* nb = b.search(it.getKey(), it.getDepth());
    if (nb == nullptr) {
      (a_first ? out.only_a : out.only_b) += cells;
      out.known_either += cells;
      continue;
    }
    if (!a_first) continue;  // counted from a's side already
    out.known_either += cells;
    if (a.isNodeOccupied(*it) == b.isNodeOccupied(nb))
      out.same_state += cells;
    else
      out.differ += cells;
  }
}
}  // namespace detail

/// Agreement of known cells. A coarse leaf in b covering a fine leaf of a counts
/// with b's value (the state a query at that cell would return).
inline TreeAgreement compareTrees(const octomap::OcTree& a, const octomap::OcTree& b) {
  TreeAgreement r;
  detail::walk(a, b, true, r);
  detail::walk(b, a, false, r);
  return r;
}

}  // namespace mcq::mapping::testing
