#include "vehsim/planners/rrt_star.hpp"

// nanoflann 1.4's dynamic index leaves a bounding box unset until its first build; GCC's
// optimiser flags that inside the header.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>
#pragma GCC diagnostic pop
#else
#include <nanoflann.hpp>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace vehsim {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Uniform double in [0, 1) from the top 53 bits: identical on every platform, unlike
/// std::uniform_real_distribution.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

struct Node {
  GroundPoint p;
  int parent = -1;
  double cost_m = 0;
  std::vector<int> children;
};

struct Cloud {
  const std::vector<Node>* nodes;
  std::size_t kdtree_get_point_count() const { return nodes->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return (*nodes)[i].p[static_cast<int>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 2, std::size_t>;

constexpr int kInformedTries = 1000;  // rejection-sampling attempts before taking a uniform sample

class Sampler {
 public:
  Sampler(const DiscPlanningProblem& pb, std::uint64_t seed) : pb_(pb), rng_(seed) {}

  GroundPoint uniform() {
    const Box2& b = pb_.sample_bounds;
    return {b.min_m.x() + uniform01(rng_) * (b.max_m.x() - b.min_m.x()),
            b.min_m.y() + uniform01(rng_) * (b.max_m.y() - b.min_m.y())};
  }

  GroundPoint in_goal() {
    const double r = pb_.goal.radius_m * std::sqrt(uniform01(rng_));
    const double a = 2 * M_PI * uniform01(rng_);
    return pb_.goal.centre_m + r * GroundPoint(std::cos(a), std::sin(a));
  }

  /// Uniform over {x : |x - s| + max(0, |x - g| - R) < c_best}, inside the bounds.
  GroundPoint informed(double c_best) {
    const GroundPoint s = pb_.start_m, g = pb_.goal.centre_m;
    const double R = pb_.goal.radius_m;
    const double c = c_best + R, c_min = (g - s).norm();
    const double a = c / 2, b = std::sqrt(std::max(0.0, c * c - c_min * c_min)) / 2;
    const Box2& bb = pb_.sample_bounds;
    const double bounds_area = (bb.max_m - bb.min_m).prod();
    const bool use_ellipse = M_PI * a * b < bounds_area;
    const GroundPoint axis = c_min > 0 ? GroundPoint((g - s) / c_min) : GroundPoint(1, 0);
    GroundPoint x = uniform();
    for (int tries = 0; tries < kInformedTries; ++tries) {
      if (use_ellipse) {
        double u, v;
        do {
          u = 2 * uniform01(rng_) - 1;
          v = 2 * uniform01(rng_) - 1;
        } while (u * u + v * v > 1);
        const GroundPoint local(a * u, b * v);
        x = 0.5 * (s + g) +
            GroundPoint(axis.x() * local.x() - axis.y() * local.y(), axis.y() * local.x() + axis.x() * local.y());
        if (x.x() < bb.min_m.x() || x.x() > bb.max_m.x() || x.y() < bb.min_m.y() || x.y() > bb.max_m.y()) continue;
      } else {
        x = uniform();
      }
      const double h = (x - s).norm() + std::max(0.0, (x - g).norm() - R);
      if (h < c_best) return x;
    }
    return x;
  }

  double coin() { return uniform01(rng_); }

 private:
  const DiscPlanningProblem& pb_;
  std::mt19937_64 rng_;
};

void propagate_cost(std::vector<Node>& nodes, int root) {
  std::vector<int> stack{root};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    for (int c : nodes[n].children) {
      nodes[c].cost_m = nodes[n].cost_m + (nodes[c].p - nodes[n].p).norm();
      stack.push_back(c);
    }
  }
}

}  // namespace

namespace {

constexpr int kGoalProbeSamples = 2000;  // goal-region samples tried before declaring it blocked
constexpr std::size_t kKdLeafSize = 16;  // nanoflann leaf size
constexpr std::size_t kKdMaxPoints = 1u << 22;
constexpr long kClockCheckEvery = 64;        // iterations between wall-clock checks
constexpr double kCostTieM = 1e-12;          // a rewire or a new best must gain more than this
constexpr double kSameNodeM = 1e-9;          // a sample this close to the tree adds nothing
constexpr std::size_t kInitialNodes = 4096;  // nodes reserved without an iteration cap

/// One run of informed RRT*: the tree, the sampler and the best solution so far.
class Search {
 public:
  Search(const DiscPlanningProblem& pb, const RrtStarParams& params, const Termination& stop,
         const std::function<void(double, double)>& on_improve)
      : pb_(pb),
        cc_(*pb.clearance),
        prm_(params),
        stop_(stop),
        on_improve_(on_improve),
        sampler_(pb, params.seed),
        cloud_{&nodes_},
        tree_(2, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(kKdLeafSize), kKdMaxPoints) {}

  PlannerResult run() {
    PlannerResult res;
    if (!cc_.point_free(pb_.start_m)) {
      res.status = PlannerStatus::kInvalidStart;
      return res;
    }
    if (!goal_has_free_state()) {
      res.status = PlannerStatus::kInvalidGoal;
      return res;
    }
    grow(res);
    res.tree_size = static_cast<long>(nodes_.size());
    if (best_goal_ < 0) {
      res.status = PlannerStatus::kBudgetSpent;
      res.solve_time_s = seconds_since(t0_);
      return res;
    }
    res.status = PlannerStatus::kExactSolution;
    res.path = best_path();
    res.path_length_m = path_length_m(res.path);
    res.solve_time_s = seconds_since(t0_);
    return res;
  }

 private:
  /// A goal region with no free state: probe it before spending the budget.
  bool goal_has_free_state() {
    bool any = cc_.point_free(pb_.goal.centre_m);
    for (int k = 0; k < kGoalProbeSamples && !any; ++k) any = cc_.point_free(sampler_.in_goal());
    return any;
  }

  bool budget_spent(long it) const {
    if (stop_.max_iterations > 0 && it >= stop_.max_iterations) return true;
    if (stop_.iterations_after_solution > 0 && solved_at_ >= 0 && it - solved_at_ >= stop_.iterations_after_solution)
      return true;
    return stop_.max_time_s > 0 && (it % kClockCheckEvery) == 0 && seconds_since(t0_) >= stop_.max_time_s;
  }

  /// The iterations: sample, steer, connect through the cheapest free neighbour, rewire.
  void grow(PlannerResult& res) {
    nodes_.reserve(stop_.max_iterations > 0 ? static_cast<std::size_t>(stop_.max_iterations) + 1 : kInitialNodes);
    nodes_.push_back({pb_.start_m, -1, 0.0, {}});
    tree_.addPoints(0, 0);
    if (pb_.goal.contains(pb_.start_m)) goal_nodes_.push_back(0);
    long it = 0;
    if (!pb_.guide.empty()) add_guide(res);
    for (; !budget_spent(it); ++it) {
      GroundPoint x_new;
      if (!steer(sample(), x_new)) continue;
      const std::size_t found = neighbours(x_new);
      const int parent = choose_parent(x_new, found);
      if (parent < 0) continue;
      const int id = static_cast<int>(nodes_.size());
      nodes_.push_back({x_new, parent, parent_cost_, {}});
      nodes_[parent].children.push_back(id);
      tree_.addPoints(id, id);
      const bool rewired = rewire(id, parent, found);
      update_best(id, rewired, it, res);
    }
    res.iterations = it;
  }

  /// The guide's points as a chain from the start, at most max_edge_m apart; ignored unless every
  /// piece is free.
  void add_guide(PlannerResult& res) {
    const Path2& g = pb_.guide;
    for (std::size_t k = 1; k < g.size(); ++k)
      if (!cc_.segment_free(g[k - 1], g[k])) return;
    int last = 0;
    for (std::size_t k = 1; k < g.size(); ++k) {
      const GroundPoint from = nodes_[last].p;
      const double len = (g[k] - from).norm();
      const int pieces = std::max(1, static_cast<int>(std::ceil(len / prm_.max_edge_m)));
      for (int m = 1; m <= pieces; ++m) {
        const GroundPoint q = from + (g[k] - from) * (static_cast<double>(m) / pieces);
        if ((q - nodes_[last].p).norm() < kSameNodeM) continue;
        const int id = static_cast<int>(nodes_.size());
        nodes_.push_back({q, last, nodes_[last].cost_m + (q - nodes_[last].p).norm(), {}});
        nodes_[last].children.push_back(id);
        tree_.addPoints(id, id);
        last = id;
        update_best(id, false, 0, res);
      }
    }
  }

  GroundPoint sample() {
    if (sampler_.coin() < prm_.goal_bias) return sampler_.in_goal();
    if (prm_.informed && best_goal_ >= 0) return sampler_.informed(best_cost_);
    return sampler_.uniform();
  }

  /// The new state: toward `x_rand` from its nearest node, at most max_edge_m away, free.
  bool steer(const GroundPoint& x_rand, GroundPoint& x_new) {
    std::size_t near_idx = 0;
    double near_d2 = 0;
    nanoflann::KNNResultSet<double, std::size_t> rs(1);
    rs.init(&near_idx, &near_d2);
    tree_.findNeighbors(rs, x_rand.data(), nanoflann::SearchParams());
    x_new = x_rand;
    const double d_near = std::sqrt(near_d2);
    if (d_near > prm_.max_edge_m)
      x_new = nodes_[near_idx].p + (x_rand - nodes_[near_idx].p) * (prm_.max_edge_m / d_near);
    return d_near >= kSameNodeM && cc_.point_free(x_new);
  }

  /// k-nearest neighbours of x_new with the k = k_rrt log n schedule; returns how many.
  std::size_t neighbours(const GroundPoint& x_new) {
    const std::size_t n = nodes_.size();
    const std::size_t k = std::min<std::size_t>(
        n, static_cast<std::size_t>(std::ceil(prm_.k_rrt * std::log(static_cast<double>(n) + 1))));
    knn_idx_.assign(k, 0);
    knn_d2_.assign(k, 0);
    nanoflann::KNNResultSet<double, std::size_t> rs(k);
    rs.init(knn_idx_.data(), knn_d2_.data());
    tree_.findNeighbors(rs, x_new.data(), nanoflann::SearchParams());
    return rs.size();
  }

  /// Cheapest cost-to-come first, motions checked lazily; remembers which edges were checked.
  int choose_parent(const GroundPoint& x_new, std::size_t found) {
    order_.resize(found);
    std::iota(order_.begin(), order_.end(), 0);
    via_.resize(found);
    for (std::size_t m = 0; m < found; ++m) via_[m] = nodes_[knn_idx_[m]].cost_m + std::sqrt(knn_d2_[m]);
    std::sort(order_.begin(), order_.end(),
              [&](int a, int b) { return via_[a] < via_[b] || (via_[a] == via_[b] && knn_idx_[a] < knn_idx_[b]); });
    free_edge_.assign(found, -1);  // -1 unknown, 0 blocked, 1 free
    for (int m : order_) {
      const bool ok = cc_.segment_free(nodes_[knn_idx_[m]].p, x_new);
      free_edge_[m] = ok;
      if (ok) {
        parent_cost_ = via_[m];
        return static_cast<int>(knn_idx_[m]);
      }
    }
    return -1;
  }

  /// Reconnects the neighbours through the new node where that is cheaper; returns whether any was.
  bool rewire(int id, int parent, std::size_t found) {
    bool rewired = false;
    for (std::size_t m = 0; m < found; ++m) {
      const int nb = static_cast<int>(knn_idx_[m]);
      if (nb == parent) continue;
      const double c = parent_cost_ + std::sqrt(knn_d2_[m]);
      if (c >= nodes_[nb].cost_m - kCostTieM) continue;
      if (free_edge_[m] == 0) continue;
      if (free_edge_[m] < 0 && !cc_.segment_free(nodes_[id].p, nodes_[nb].p)) continue;
      auto& siblings = nodes_[nodes_[nb].parent].children;
      siblings.erase(std::find(siblings.begin(), siblings.end(), nb));
      nodes_[nb].parent = id;
      nodes_[nb].cost_m = c;
      nodes_[id].children.push_back(nb);
      propagate_cost(nodes_, nb);
      rewired = true;
    }
    return rewired;
  }

  /// Cost to where node n's edge first enters the goal disc.
  double entry_cost(int n) const {
    const Node& node = nodes_[n];
    if (node.parent < 0 || pb_.goal.contains(nodes_[node.parent].p)) return node.cost_m;
    const Node& par = nodes_[node.parent];
    return par.cost_m + entry_fraction(par.p, node.p, pb_.goal) * (node.p - par.p).norm();
  }

  void update_best(int id, bool rewired, long it, PlannerResult& res) {
    const bool new_goal = pb_.goal.contains(nodes_[id].p);
    if (new_goal) goal_nodes_.push_back(id);
    if (!new_goal && !(rewired && !goal_nodes_.empty())) return;
    for (int gnode : goal_nodes_) {
      const double c = entry_cost(gnode);
      if (c >= best_cost_ - kCostTieM) continue;
      best_cost_ = c;
      best_goal_ = gnode;
      if (res.first_solution_s < 0) {
        res.first_solution_s = seconds_since(t0_);
        solved_at_ = it;
      }
      if (on_improve_) on_improve_(seconds_since(t0_), c);
    }
  }

  /// The best goal node's branch, cut where it enters the goal disc, then shortened.
  Path2 best_path() {
    // Rewiring may have lowered any goal node's cost since the last scan.
    for (int gnode : goal_nodes_)
      if (entry_cost(gnode) < best_cost_) best_cost_ = entry_cost(gnode), best_goal_ = gnode;
    Path2 path;
    for (int v = best_goal_; v >= 0; v = nodes_[v].parent) path.push_back(nodes_[v].p);
    std::reverse(path.begin(), path.end());
    if (path.size() >= 2 && !pb_.goal.contains(path[path.size() - 2])) {
      const GroundPoint q = path[path.size() - 2];
      path.back() = q + entry_fraction(q, path.back(), pb_.goal) * (path.back() - q);
    }
    if (prm_.simplify) path = shorten_path(path, cc_, pb_.goal);
    return path;
  }

  const DiscPlanningProblem& pb_;
  const WallClearance& cc_;
  const RrtStarParams& prm_;
  const Termination& stop_;
  const std::function<void(double, double)>& on_improve_;
  const Clock::time_point t0_ = Clock::now();
  Sampler sampler_;
  std::vector<Node> nodes_;
  Cloud cloud_;
  KdTree tree_;
  std::vector<int> goal_nodes_;
  int best_goal_ = -1;
  double best_cost_ = std::numeric_limits<double>::infinity();
  long solved_at_ = -1;
  double parent_cost_ = 0;
  std::vector<std::size_t> knn_idx_;
  std::vector<double> knn_d2_, via_;
  std::vector<int> order_;
  std::vector<std::int8_t> free_edge_;
};

}  // namespace

PlannerResult InformedRrtStar::solve(const DiscPlanningProblem& pb, const Termination& stop,
                                     const std::function<void(double, double)>& on_improve) const {
  return Search(pb, params_, stop, on_improve).run();
}

namespace {

/// Splits every segment into pieces of at most `spacing_m`.
Path2 resample_polyline(const Path2& path, double spacing_m) {
  Path2 out{path.front()};
  for (std::size_t k = 1; k < path.size(); ++k) {
    const GroundPoint a = path[k - 1], b = path[k];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing_m)));
    for (int m = 1; m <= n; ++m) out.push_back(a + (b - a) * (static_cast<double>(m) / n));
  }
  return out;
}

/// Keeps a vertex only where the straight line from the last kept one stops being free.
Path2 greedy_shortcut(const Path2& path, const WallClearance& cc) {
  if (path.size() <= 2) return path;
  Path2 out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = i + 1;
    while (j + 1 < path.size() && cc.segment_free(path[i], path[j + 1])) ++j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

}  // namespace

/// The path up to where it first enters the goal disc (the whole path if it never does).
Path2 truncate_at_goal(const Path2& input, const GoalDisc& goal) {
  Path2 path;
  for (std::size_t k = 0; k < input.size(); ++k) {
    if (goal.contains(input[k])) {
      if (k == 0) return {input[0]};
      path.push_back(input[k - 1] + entry_fraction(input[k - 1], input[k], goal) * (input[k] - input[k - 1]));
      return path;
    }
    if (k > 0) {
      // A segment can cross the disc with both ends outside it.
      const GroundPoint q = input[k - 1], d = input[k] - q, f = q - goal.centre_m;
      const double a = d.squaredNorm(), b = 2 * f.dot(d), c = f.squaredNorm() - goal.radius_m * goal.radius_m;
      const double disc = b * b - 4 * a * c;
      if (a > 0 && disc >= 0) {
        const double t = (-b - std::sqrt(disc)) / (2 * a);
        if (t >= 0 && t <= 1) {
          path.push_back(q + t * d);
          return path;
        }
      }
    }
    path.push_back(input[k]);
  }
  return path;
}

namespace {

constexpr double kPullSpacingsM[] = {4.0, 2.0, 1.0};  // vertex spacings of the elastic pull, coarse first
constexpr double kMinPullShare = 0.1;                 // a vertex moves at least this share of the way, or not at all
constexpr double kSettledM = 1e-6;                    // a vertex this close to its neighbours' midpoint stays

/// Moves `q` toward `target` by the largest of 1, 1/2, 1/4, ... (down to kMinPullShare) for which
/// `ok` holds; false when none does.
template <class Ok>
bool pull(GroundPoint& q, const GroundPoint& target, Ok&& ok) {
  for (double alpha = 1.0; alpha > kMinPullShare; alpha *= 0.5) {
    const GroundPoint c = q + alpha * (target - q);
    if (ok(c)) {
      q = c;
      return true;
    }
  }
  return false;
}

/// The elastic pull at one vertex spacing. A vertex's move depends only on itself and its two
/// neighbours, so a vertex is retried only once one of the three has moved since its last try:
/// the same path as retrying every vertex on every pass, without the tests that cannot change.
class ElasticPull {
 public:
  ElasticPull(Path2& path, const WallClearance& cc, const GoalDisc& goal)
      : path_(path), cc_(cc), goal_(goal), moved_at_(path.size(), 0), tried_at_(path.size(), -1) {}

  /// One pass: each vertex toward the midpoint of its neighbours, as far as stays free, then the
  /// end onto the goal boundary nearest the previous vertex. False when nothing could move.
  bool pass() {
    const long before = moves_;
    for (std::size_t k = 1; k + 1 < path_.size(); ++k) {
      if (!due(k)) continue;
      const GroundPoint mid = 0.5 * (path_[k - 1] + path_[k + 1]);
      if ((mid - path_[k]).squaredNorm() < kSettledM * kSettledM) continue;  // on a straight stretch already
      if (pull(path_[k], mid, [&](const GroundPoint& q) {
            return cc_.segment_free(path_[k - 1], q) && cc_.segment_free(q, path_[k + 1]);
          }))
        moved(k);
    }
    pull_end();
    return moves_ != before;
  }

 private:
  /// Whether vertex k or a neighbour moved since k was last tried; marks k as tried now.
  bool due(std::size_t k) {
    const long last = std::max({moved_at_[k - 1], moved_at_[k], k + 1 < path_.size() ? moved_at_[k + 1] : 0L});
    if (last <= tried_at_[k]) return false;
    tried_at_[k] = moves_;
    return true;
  }
  void moved(std::size_t k) { moved_at_[k] = ++moves_; }

  void pull_end() {
    const std::size_t k = path_.size() - 1;
    if (k == 0 || !due(k)) return;
    const GroundPoint prev = path_[k - 1];
    const GroundPoint off = prev - goal_.centre_m;
    if (off.norm() > goal_.radius_m &&
        pull(path_[k], goal_.centre_m + off * (goal_.radius_m / off.norm()),
             [&](const GroundPoint& q) { return goal_.contains(q) && cc_.segment_free(prev, q); }))
      moved(k);
  }

  Path2& path_;
  const WallClearance& cc_;
  const GoalDisc& goal_;
  std::vector<long> moved_at_;  // the move count when each vertex last moved (0: never)
  std::vector<long> tried_at_;  // the move count when each vertex was last tried (-1: never)
  long moves_ = 0;
};

}  // namespace

Path2 shorten_path(const Path2& input, const WallClearance& cc, const GoalDisc& goal, int passes) {
  Path2 path = greedy_shortcut(truncate_at_goal(input, goal), cc);
  // Elastic pull at shrinking vertex spacing, so corners wrap tightly around the inflated walls.
  constexpr int kSpacings = static_cast<int>(std::size(kPullSpacingsM));
  for (const double spacing_m : kPullSpacingsM) {
    if (path.size() < 2) break;
    path = resample_polyline(path, spacing_m);
    ElasticPull elastic(path, cc, goal);
    int pass = 0;
    while (pass++ < passes / kSpacings && elastic.pass()) {
    }
    path = greedy_shortcut(truncate_at_goal(path, goal), cc);
  }
  return path;
}

}  // namespace vehsim
