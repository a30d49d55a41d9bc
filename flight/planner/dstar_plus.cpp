#include "planner/dstar_plus.hpp"

#include <algorithm>
#include <cmath>

#include <octomap/OcTree.h>

#include "planner/path_builder.hpp"

namespace mcq::planner {

DStarPlus::DStarPlus(const Config& config) : DStarPlus(config, nullptr) {}

DStarPlus::DStarPlus(const Config& config, std::shared_ptr<CostMap> layer)
    : config_(config),
      costs_(layer ? std::move(layer) : std::make_shared<CostMap>(config.cost)),
      nodes_(kInitialNodes),
      touched_(1 << 10),
      outside_(1 << 8),
      settled_blocks_(1 << 8),
      fwd_(1 << 14) {
  open_.reserve(std::size_t{1} << 15);
  fwd_open_.reserve(std::size_t{1} << 12);
  const auto& nbs = neighbours26();
  for (std::size_t i = 0; i < 26; ++i) {
    const CellIndex& d = nbs[i].d;
    // packCell is linear in each field while no field leaves [0, 2^21).
    key_delta_[i] = (std::int64_t{d.x} << 42) + (std::int64_t{d.y} << 21) + std::int64_t{d.z};
    edge_half_[i] = 0.5 * costs_->config().resolution_m * nbs[i].length_cells;
  }
}

DStarPlus DStarPlus::forkWithLayerCopy() const {
  DStarPlus d(*this);
  d.costs_ = std::make_shared<CostMap>(*costs_);
  d.open_.reserve(open_.capacity());  // a vector copy keeps only the size
  d.changed_cells_.reserve(changed_cells_.capacity());
  d.fwd_open_.reserve(fwd_open_.capacity());
  return d;
}

bool DStarPlus::fail(PlanResult r, const std::string& reason) {
  stats_.result = r;
  stats_.reason = reason;
  return false;
}

void DStarPlus::syncLayer() {
  // Another user of a shared layer rebuilt it, grew its bound or updated it
  // without telling this planner: the search tree no longer matches the
  // costs, so the next search starts afresh.
  if (costs_->builds() != seen_builds_ || costs_->boundVersion() != seen_bound_ ||
      costs_->version() != seen_version_)
    restart_ = true;
  seen_builds_ = costs_->builds();
  seen_bound_ = costs_->boundVersion();
  seen_version_ = costs_->version();
}

void DStarPlus::ensureCostLayer(const octomap::OcTree& map) {
  if (map_dirty_ || !costs_->built() || costs_->stale(map)) {
    costs_->build(map);
    map_dirty_ = false;
  }
  syncLayer();
}

double DStarPlus::h(const CellIndex& a, const CellIndex& b) const {
  // Admissible and consistent: every cell costs >= 1, so an edge costs at
  // least its length.
  // Shrunk by 1e-9 so that rounding can never make it inconsistent (keys
  // of cells along a shortest path then strictly increase towards the start).
  return gridDistance(a, b) * costs_->resolution() * (1.0 - 1e-9);
}

DStarPlus::Key DStarPlus::calculateKey(const CellIndex& s, const Node& n) const {
  const double m = std::min(n.g, n.rhs);
  return {m + h(start_, s) + km_, m};  // D* Lite CalculateKey
}

void DStarPlus::updateVertex(const CellIndex& s) { updateVertex(s, packCell(s), nodes_.find(packCell(s))); }

void DStarPlus::updateVertex(const CellIndex& s, std::uint64_t sk, Node* n) {
  if (n->g != n->rhs) {
    const Key k = calculateKey(s, *n);
    if (n->open && n->key == k) return;
    n->key = k;
    n->open = true;
    open_.push({k, sk});  // the old entry, if any, is now stale
  } else {
    n->open = false;  // lazy deletion
  }
}

DStarPlus::Node* DStarPlus::nodeAt(const CellIndex& c) {
  auto [n, inserted] = nodes_.insert(packCell(c), Node{});
  if (inserted) n->cost = static_cast<float>(costs_->cost(c));
  return n;
}

double DStarPlus::minSuccessor(const CellIndex& s) {
  const Node* self = nodes_.find(packCell(s));
  const double cs = self ? self->cost : costs_->cost(s);
  if (cs == CostMap::kInf) return CostMap::kInf;
  double best = CostMap::kInf;
  for (const Neighbour& nb : neighbours26()) {
    const CellIndex v = s + nb.d;
    const Node* n = nodes_.find(packCell(v));
    if (n == nullptr || n->g == CostMap::kInf) continue;
    const double c = costs_->edgeCost(s, cs, v, n->cost);
    best = std::min(best, c + n->g);
  }
  return best;
}

bool DStarPlus::topKey(Key& k) {
  while (!open_.empty()) {
    const Entry& e = open_.top();
    Node* n = nodes_.find(e.cell);
    if (n != nullptr && n->open && n->key == e.key) {
      k = e.key;
      top_node_ = n;
      return true;
    }
    open_.pop();
  }
  return false;
}

void DStarPlus::startSearch() {
  if (nodes_.capacity() > 4 * config_.max_nodes)
    nodes_.reset(kInitialNodes);  // give back the memory of an oversized search
  else
    nodes_.clear();
  open_.clear();
  outside_.clear();
  settled_blocks_.clear();
  last_settled_block_ = map_core::kNoKey;
  km_ = 0.0;
  last_ = start_;
  Node* g = nodeAt(goal_);
  g->rhs = 0.0;
  updateVertex(goal_);
  nodeAt(start_);
  restart_ = false;
  stats_.full_search = true;
}

bool DStarPlus::computeShortestPath(double k1_limit, std::size_t min_expansions) {
  at_limit_ = false;
  const std::uint64_t start_key = packCell(start_);
  nodeAt(start_);
  const std::uint64_t goal_key = packCell(goal_);
  // The start node's slot only moves when the table rehashes: look it up
  // again only then (one probe less per expansion).
  const Node* ns = nodes_.find(start_key);
  std::size_t ns_capacity = nodes_.capacity();
  // k_start changes only with g or rhs of the start (start and km are fixed here).
  double ks_g = -1.0, ks_rhs = -1.0;
  Key k_start;
  while (true) {
    Key top;
    const bool have = topKey(top);
    if (nodes_.capacity() != ns_capacity) {
      ns = nodes_.find(start_key);
      ns_capacity = nodes_.capacity();
    }
    if (ns->g != ks_g || ns->rhs != ks_rhs) {
      k_start = calculateKey(start_, *ns);
      ks_g = ns->g;
      ks_rhs = ns->rhs;
    }
    if (!have) return true;  // queue exhausted: g(start) is final (maybe inf)
    // Stop once the start is consistent (rhs == g, not only rhs <= g) and
    // every queued key is strictly above k_start. Ties are expanded too
    // (unlike D* Lite's "<", Koenig & Likhachev 2002): otherwise an underconsistent neighbour with a
    // key equal to k_start keeps a too-low g and the greedy path extraction
    // can cycle. With ties settled, each step of the extraction lands on a
    // consistent cell with strictly lower g.
    if (k_start < top && ns->rhs == ns->g) return true;
    if (top.k1 >= k1_limit && stats_.expanded >= min_expansions) {
      at_limit_ = true;
      return true;
    }
    if (stats_.expanded >= config_.max_expansions) return false;

    const Entry e = open_.top();
    open_.pop();
    const CellIndex u = unpackCell(e.cell);
    Node* nu = top_node_;  // found by topKey(); no insertion since
    const Key k_new = calculateKey(u, *nu);
    if (top < k_new) {  // key outdated by km: reinsert
      nu->key = k_new;
      open_.push({k_new, e.cell});
      continue;
    }
    ++stats_.expanded;
    nu->open = false;
    const double cu = nu->cost;
    if (nu->g > nu->rhs) {  // overconsistent: settle and relax predecessors
      nu->g = nu->rhs;
      const std::uint64_t bk = map_core::blockKey(u);
      if (bk != last_settled_block_) {
        settled_blocks_.insert(bk, 1);
        last_settled_block_ = bk;
      }
      const double gu = nu->g;
      // The hot loop of every search: neighbour keys and edge lengths come
      // from tables (packed-key deltas) instead of pack / edgeCost per edge.
      const auto& nbs = neighbours26();
      for (std::size_t i = 0; i < 26; ++i) {
        const std::uint64_t sk = e.cell + static_cast<std::uint64_t>(key_delta_[i]);
        if (sk == goal_key) continue;
        Node* n = nodes_.find(sk);
        if (n != nullptr) {
          const double cs = n->cost;
          if (cs == CostMap::kInf) continue;
          const double c = edge_half_[i] * (cs + cu) + gu;
          if (c < n->rhs) {
            n->rhs = c;
            updateVertex(u + nbs[i].d, sk, n);
          }
          continue;
        }
        // A cell the search has not reached: its rhs is this edge's.
        const CellIndex s = u + nbs[i].d;
        const double cs = costs_->cost(s);
        if (cs == CostMap::kInf) {  // blocked: rhs stays inf, keep the map small
          if (!costs_->inBound(s)) outside_.insert(sk, 1);  // a bound growth may open it
          continue;
        }
        n = nodes_.insert(sk, Node{}).first;
        n->cost = static_cast<float>(cs);
        n->rhs = edge_half_[i] * (cs + cu) + gu;
        updateVertex(s, sk, n);
      }
    } else {  // underconsistent: raise and re-evaluate dependants
      const double g_old = nu->g;
      nu->g = CostMap::kInf;
      for (const Neighbour& nb : neighbours26()) {
        const CellIndex s = u + nb.d;
        const std::uint64_t sk = packCell(s);
        if (sk == goal_key) continue;
        Node* n = nodes_.find(sk);
        if (n == nullptr) continue;
        const double c = costs_->edgeCost(s, n->cost, u, cu);
        if (n->rhs == c + g_old) {
          n->rhs = minSuccessor(s);
          updateVertex(s);
        }
      }
      if (e.cell != goal_key) nodes_.find(e.cell)->rhs = minSuccessor(u);
      updateVertex(u);
    }
  }
}

bool DStarPlus::plan(const octomap::OcTree& map, const Eigen::Vector3d& start_W,
                     const Eigen::Vector3d& goal_W, Path& out) {
  stats_ = PlanStats{};
  out = Path{};
  ensureCostLayer(map);
  has_goal_ = false;
  CellIndex goal, start;
  if (!costs_->validPoint(goal_W))
    return fail(PlanResult::kGoalInvalid, "goal_W is not finite or outside the map extent");
  if (!costs_->snap(costs_->cellOf(goal_W), config_.snap_radius_m, goal))
    return fail(PlanResult::kGoalInvalid,
                "no free traversable cell within snap radius of the goal");
  goal_ = goal;
  goal_W_ = goal_W;
  goal_snapped_ = goal != costs_->cellOf(goal_W);
  has_goal_ = true;
  restart_ = true;
  return replan(start_W, out);
}

void DStarPlus::updateCells(const octomap::OcTree& map,
                            const std::vector<octomap::OcTreeKey>& changed) {
  if (map_dirty_ || !costs_->built() || costs_->map() != &map) {
    stats_.cells_changed = 0;
    stats_.vertex_updates = 0;
    stats_.change_near_goal = false;
    ensureCostLayer(map);  // different map object: rebuild, search afresh
    return;
  }
  changed_cells_.clear();
  costs_->update(changed, changed_cells_);
  costsChanged(changed_cells_);
}

void DStarPlus::costsChanged(const std::vector<CellIndex>& cells) {
  stats_.cells_changed = cells.size();
  stats_.vertex_updates = 0;
  stats_.change_near_goal = false;
  // Exactly one layer update since this planner last looked, and no
  // rebuild: repair; otherwise search afresh. A bound growth is repaired too
  // (below): the map grows at the frontier with most scans, and a restart
  // each time made every home search a fresh one over the whole tube.
  const bool grown = costs_->boundVersion() != seen_bound_;
  if (costs_->builds() != seen_builds_ || costs_->version() != seen_version_ + 1)
    restart_ = true;
  seen_builds_ = costs_->builds();
  seen_bound_ = costs_->boundVersion();
  seen_version_ = costs_->version();
  if (!has_goal_ || restart_) return;
  // Edge costs changed around each changed cell: re-evaluate rhs of the cell
  // and of its neighbours that the search has reached (a vertex never reached
  // has only inf-g neighbours, so its rhs stays inf). D* Lite main loop.
  touched_.clear();  // one update's cells: bounded by the largest scan
  const std::uint64_t goal_key = packCell(goal_);
  // Relative to the last path's cost: g(start) itself is not brought up to
  // date when forwardRepair() answered.
  const double near_goal_g =
      last_cost_ < CostMap::kInf ? config_.near_goal_fraction * last_cost_ : -1.0;
  auto visit = [&](const CellIndex& s, bool create) {
    const std::uint64_t sk = packCell(s);
    if (sk == goal_key) return;
    Node* n = nodes_.find(sk);
    // Not marked as done before it is evaluated: a changed cell without a
    // node seen first as a neighbour must still get its own evaluation.
    if (n == nullptr && !create) return;
    if (!touched_.insert(sk, 1).second) return;
    const double rhs = minSuccessor(s);
    if (n == nullptr) {
      if (rhs == CostMap::kInf) return;  // no finite successor: stays an inf-rhs non-node
      nodeAt(s);
    }
    n = nodes_.find(sk);
    if (rhs > n->rhs && n->g < near_goal_g) {
      stats_.change_near_goal = true;  // raised close to the goal: search afresh
      restart_ = true;
    }
    n->rhs = rhs;
    updateVertex(s);
    ++stats_.vertex_updates;
  };
  // First refresh the cost copies of every changed cell that has a node, so
  // that rhs evaluations below see new costs on every edge.
  for (const CellIndex& c : cells)
    if (Node* n = nodes_.find(packCell(c))) n->cost = static_cast<float>(costs_->cost(c));
  for (const CellIndex& c : cells) {
    if (restart_) return;  // the tree is dropped anyway
    // The cost of c enters rhs(c) (through successors with finite g) and
    // rhs of each neighbour (through g(c)): with no settled cell around c,
    // every g there is inf and nothing changes.
    if (!nearSettled(c)) continue;
    const Node* n = nodes_.find(packCell(c));
    const bool finite_g = n != nullptr && n->g < CostMap::kInf;
    visit(c, true);
    if (!finite_g) continue;  // edges into c carry g(c) = inf: no neighbour's rhs moves
    for (const Neighbour& nb : neighbours26()) visit(c + nb.d, false);
  }
  if (!grown) return;
  // Bound growth: a cell that was outside the bound cost inf and now has its
  // own cost. Its edges to the tree are new; edges between two cells that
  // were both outside lead to inf-g vertices only and change no rhs. So the
  // vertices to re-evaluate are the recorded outside neighbours of settled
  // vertices that are now inside (their rhs can only fall: no near-goal rule).
  grown_.clear();
  std::size_t still_outside = 0;
  outside_.forEach([&](std::uint64_t k, std::uint8_t& v) {
    if (v == 0) return;
    const CellIndex c = unpackCell(k);
    if (costs_->inBound(c)) {
      grown_.push_back(c);
      v = 0;  // handled (an erase would move entries under the walk)
    } else {
      ++still_outside;
    }
  });
  for (const CellIndex& c : grown_) visit(c, true);
  if (outside_.size() > 4 * still_outside + 1024) {  // drop the handled entries
    std::vector<std::uint64_t> keep;
    keep.reserve(still_outside);
    outside_.forEach([&](std::uint64_t k, std::uint8_t v) {
      if (v) keep.push_back(k);
    });
    outside_.clear();
    for (std::uint64_t k : keep) outside_.insert(k, 1);
  }
}

bool DStarPlus::nearSettled(const CellIndex& c) const {
  // The blocks covering c and its 26 neighbours: one lookup for most cells.
  const int x0 = (c.x - 1) >> 3, x1 = (c.x + 1) >> 3, y0 = (c.y - 1) >> 3, y1 = (c.y + 1) >> 3,
            z0 = (c.z - 1) >> 3, z1 = (c.z + 1) >> 3;
  for (int x = x0; x <= x1; ++x)
    for (int y = y0; y <= y1; ++y)
      for (int z = z0; z <= z1; ++z)
        if (settled_blocks_.find(packCell({x, y, z})) != nullptr) return true;  // block key of (x, y, z)
  return false;
}

bool DStarPlus::replan(const Eigen::Vector3d& start_W, Path& out) {
  out = Path{};
  stats_.expanded = 0;
  stats_.forward_expanded = 0;
  stats_.forward_answered = false;
  stats_.path_cells = 0;
  stats_.full_search = false;
  stats_.result = PlanResult::kOk;
  stats_.reason.clear();
  stats_.goal_snapped = goal_snapped_;
  if (!has_goal_) return fail(PlanResult::kNoGoal, "replan() called before plan()");
  // Unreported map changes, or a shared layer changed by someone else.
  if (map_dirty_ || costs_->stale(*costs_->map())) ensureCostLayer(*costs_->map());
  syncLayer();
  CellIndex s;
  if (!costs_->validPoint(start_W))
    return fail(PlanResult::kStartInvalid, "start_W is not finite or outside the map extent");
  if (!costs_->snap(costs_->cellOf(start_W), config_.snap_radius_m, s))
    return fail(PlanResult::kStartInvalid,
                "no free traversable cell within snap radius of the start");
  stats_.start_snapped = s != costs_->cellOf(start_W);
  // The goal is the free traversable cell nearest goal_W (as for A*): when
  // map changes move that cell, it is a new goal and a new search.
  CellIndex g;
  if (!costs_->snap(costs_->cellOf(goal_W_), config_.snap_radius_m, g))
    return fail(PlanResult::kGoalInvalid,
                "no free traversable cell within snap radius of the goal any more");
  if (g != goal_) {
    goal_ = g;
    restart_ = true;
  }
  goal_snapped_ = g != costs_->cellOf(goal_W_);
  stats_.goal_snapped = goal_snapped_;
  if (restart_) {
    start_ = s;
    startSearch();
  } else {
    km_ += h(last_, s);  // D* Lite: the start moved
    last_ = s;
    start_ = s;
  }
  last_cost_ = CostMap::kInf;
  // A repair: first the loop up to the level where the last search stopped
  // (frontier_k1_): the vertices a change raised or lowered below it, i.e.
  // the cells near the change and those whose way ran through it (the same
  // expansions the loop would begin with), and at least forward_after
  // expansions. Then, if the start is still not settled, the forward search
  // from the start; past its budget the loop goes on as usual. Not while a capped search is being continued: its
  // queue is far from done, and the forward search would spend its budget.
  bool done = true;
  if (!stats_.full_search && !capped_ && config_.forward_budget > 0) {
    done = computeShortestPath(frontier_k1_, config_.forward_after);
    if (done && at_limit_) {
      if (forwardRepair(start_W, out) == 1) {
        last_cost_ = out.cost;
        return true;
      }
      done = computeShortestPath();
    }
  } else {
    done = computeShortestPath();
  }
  capped_ = !done;
  if (done) {
    Key top;
    frontier_k1_ = topKey(top) ? top.k1 : CostMap::kInf;
  }
  if (nodes_.size() > config_.max_nodes) restart_ = true;  // memory bound: fresh next time
  if (!done)
    return fail(PlanResult::kExpansionCap,
                "D*+: expansion cap " + std::to_string(config_.max_expansions) +
                    " reached (the next replan continues the search)");
  if (nodes_.find(packCell(start_))->g == CostMap::kInf)
    return fail(PlanResult::kUnreachable, "D*+: goal unreachable inside the search bound");
  if (!extractPath(start_W, out)) return false;
  last_cost_ = out.cost;
  return true;
}

// The backward search's queue holds every inconsistent vertex, each with a
// key no higher than its current key (D* Lite's km). Let T be the smallest
// queued k1. Then every vertex s with g*(s) + h(start, s) + km < T is
// consistent with g(s) = g*(s) (the cost-to-goal): otherwise follow a
// shortest path, or the chain of rhs-minimising successors, from s to the
// first vertex that is inconsistent; the heuristic's consistency gives it a
// current key below T, yet it is queued. Two consequences:
//   * final: a consistent vertex with g + h(start, .) + km < T has exact g
//     (if g were too low, the rhs chain from it ends at an inconsistent
//     vertex keyed below T);
//   * any other vertex has g* >= T - km - h(start, .), a consistent lower
//     bound (h(start, .) changes by at most an edge's cost along an edge).
// So an A* from the start over non-final cells, with the heuristic
// max(h(., goal), T - km - h(start, .)), each final neighbour x closing a
// path of cost F(x) + g(x), is done (optimal) once its smallest open key is
// no lower than the best such path. The backward state is left as it is
// (still valid: the queue keeps its inconsistent vertices), and the path's
// tail follows g down from the meeting vertex, whose rhs-minimising
// successors are final too. Along the whole tube the cells the backward loop
// would settle are final already; only the cells around a detour next to the
// vehicle are not (bench_dstar case 1).
int DStarPlus::forwardRepair(const Eigen::Vector3d& start_W, Path& out) {
  Key top;
  const double t1 = topKey(top) ? top.k1 : CostMap::kInf;  // empty queue: every g is exact
  const std::uint64_t start_key = packCell(start_), goal_key = packCell(goal_);
  // g of a final vertex, else inf (hs = h(start, vertex)). The consistency
  // test is implied by the key test (an inconsistent vertex is queued with a
  // key >= t1); it is the cheaper one.
  auto finalG = [&](const Node* n, double hs) {
    if (n == nullptr || n->g != n->rhs || n->g == CostMap::kInf) return CostMap::kInf;
    return n->g + hs + km_ < t1 ? n->g : CostMap::kInf;
  };
  const Node* ns = nodes_.find(start_key);
  if (finalG(ns, 0.0) < CostMap::kInf || start_key == goal_key) return 0;  // the loop's exit test holds
  fwd_.clear();
  fwd_open_.clear();
  {
    Fwd fs;
    fs.f = 0.0;
    fs.cost = ns ? ns->cost : static_cast<float>(costs_->cost(start_));
    fwd_.insert(start_key, fs);
  }
  fwd_open_.push({std::max(h(start_, goal_), t1 - km_), 0.0, start_key});
  double best = CostMap::kInf;
  std::uint64_t best_cell = 0, best_parent = 0;
  std::size_t expanded = 0;
  while (!fwd_open_.empty()) {
    const FwdEntry e = fwd_open_.top();
    if (e.key >= best) break;  // no open path can beat the best meeting
    fwd_open_.pop();
    Fwd* fu = fwd_.find(e.cell);
    if (fu->closed || e.f > fu->f) continue;  // stale entry
    fu->closed = true;
    if (++expanded > config_.forward_budget) break;
    const CellIndex u = unpackCell(e.cell);
    const double cu = fu->cost;  // fu is invalidated by the insertions below
    const double fu_f = e.f;
    for (std::size_t i = 0; i < 26; ++i) {
      const std::uint64_t vk = e.cell + static_cast<std::uint64_t>(key_delta_[i]);
      Fwd* fv = fwd_.find(vk);
      if (fv == nullptr) {  // first look at this cell: its cost, and is it a meeting vertex?
        const CellIndex v = u + neighbours26()[i].d;
        const Node* nv = nodes_.find(vk);
        Fwd fn;
        fn.cost = nv ? nv->cost : static_cast<float>(costs_->cost(v));
        if (vk == goal_key)
          fn.g_final = 0.0;
        else if (fn.cost != CostMap::kInf)
          fn.g_final = finalG(nv, h(start_, v));
        fv = fwd_.insert(vk, fn).first;
      }
      if (fv->closed || fv->cost == CostMap::kInf) continue;  // consistent heuristic: F(v) is final
      const double f = fu_f + edge_half_[i] * (cu + fv->cost);
      if (fv->g_final < CostMap::kInf) {  // meets the exact backward values
        if (f + fv->g_final < best) {
          best = f + fv->g_final;
          best_cell = vk;
          best_parent = e.cell;
        }
        continue;
      }
      if (f >= fv->f) continue;
      fv->f = f;
      fv->parent = e.cell;
      const CellIndex v = u + neighbours26()[i].d;
      fwd_open_.push({f + std::max(h(v, goal_), t1 - km_ - h(start_, v)), f, vk});
    }
  }
  stats_.expanded += expanded;
  stats_.forward_expanded = expanded;
  if (expanded > config_.forward_budget || best == CostMap::kInf) return 0;
  // Forward part start .. meeting vertex, then down the g values.
  std::vector<CellIndex> prefix{unpackCell(best_cell)};
  for (std::uint64_t k = best_parent; k != map_core::kNoKey; k = fwd_.find(k)->parent)
    prefix.push_back(unpackCell(k));
  std::reverse(prefix.begin(), prefix.end());
  if (!extractPath(start_W, out, std::move(prefix), best)) return 0;
  stats_.forward_answered = true;
  return 1;
}

bool DStarPlus::extractPath(const Eigen::Vector3d& start_W, Path& out,
                            std::vector<CellIndex> prefix, double cost) {
  std::vector<CellIndex> cells = prefix.empty() ? std::vector<CellIndex>{start_} : std::move(prefix);
  CellIndex s = cells.back();
  const std::size_t max_steps = cells.size() + nodes_.size() + 1;
  while (s != goal_) {
    if (cells.size() > max_steps)
      return fail(PlanResult::kUnreachable, "D*+: path extraction did not reach the goal");
    const double cs = nodes_.find(packCell(s))->cost;  // node costs are current
    double best = CostMap::kInf;
    CellIndex next = s;
    for (const Neighbour& nb : neighbours26()) {
      const CellIndex v = s + nb.d;
      const Node* n = nodes_.find(packCell(v));
      if (n == nullptr || n->g == CostMap::kInf) continue;
      const double c = costs_->edgeCost(s, cs, v, n->cost) + n->g;
      if (c < best) {
        best = c;
        next = v;
      }
    }
    if (best == CostMap::kInf)
      return fail(PlanResult::kUnreachable, "D*+: path extraction hit a dead end");
    s = next;
    cells.push_back(s);
  }
  stats_.path_cells = cells.size();
  out.cost = cost < CostMap::kInf ? cost : nodes_.find(packCell(start_))->g;
  buildWaypoints(*costs_, cells, start_W, goal_W_, stats_.start_snapped, goal_snapped_,
                 config_.simplify, out);
  stats_.result = PlanResult::kOk;
  return true;
}

}  // namespace mcq::planner
