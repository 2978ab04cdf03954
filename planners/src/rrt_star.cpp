#include "vehsim/planners/rrt_star.hpp"

// nanoflann 1.4's dynamic index leaves a bounding box unset until its first build; GCC's
// optimiser flags that inside the header.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>
#pragma GCC diagnostic pop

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

/// Smallest t in [0, 1] where segment q + t (n - q) meets the goal circle, from outside.
double entry_fraction(const GroundPoint& q, const GroundPoint& n, const GoalDisc& goal) {
  const GroundPoint d = n - q, f = q - goal.centre_m;
  const double a = d.squaredNorm(), b = 2 * f.dot(d), c = f.squaredNorm() - goal.radius_m * goal.radius_m;
  if (c <= 0 || a == 0) return 0.0;
  const double disc = std::max(0.0, b * b - 4 * a * c);
  return std::clamp((-b - std::sqrt(disc)) / (2 * a), 0.0, 1.0);
}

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
    for (int tries = 0; tries < 1000; ++tries) {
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

PlannerResult InformedRrtStar::solve(const DiscPlanningProblem& pb, const Termination& stop,
                                     const std::function<void(double, double)>& on_improve) const {
  const auto t0 = Clock::now();
  PlannerResult res;
  const WallClearance& cc = *pb.clearance;
  if (!cc.point_free(pb.start_m)) {
    res.status = PlannerStatus::kInvalidStart;
    return res;
  }
  Sampler sampler(pb, params_.seed);
  // A goal region with no free state: probe it before spending the budget.
  {
    bool any = cc.point_free(pb.goal.centre_m);
    for (int k = 0; k < 2000 && !any; ++k) any = cc.point_free(sampler.in_goal());
    if (!any) {
      res.status = PlannerStatus::kInvalidGoal;
      return res;
    }
  }

  std::vector<Node> nodes;
  nodes.reserve(stop.max_iterations > 0 ? static_cast<std::size_t>(stop.max_iterations) + 1 : 4096);
  nodes.push_back({pb.start_m, -1, 0.0, {}});
  Cloud cloud{&nodes};
  KdTree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16), 1u << 22);
  tree.addPoints(0, 0);

  std::vector<int> goal_nodes;
  if (pb.goal.contains(pb.start_m)) goal_nodes.push_back(0);
  int best_goal = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  auto entry_cost = [&](int n) {
    const Node& node = nodes[n];
    if (node.parent < 0 || pb.goal.contains(nodes[node.parent].p)) return node.cost_m;
    const Node& par = nodes[node.parent];
    return par.cost_m + entry_fraction(par.p, node.p, pb.goal) * (node.p - par.p).norm();
  };

  std::vector<std::size_t> knn_idx;
  std::vector<double> knn_d2;
  std::vector<int> order;
  long it = 0;
  long solved_at = -1;
  for (;; ++it) {
    if (stop.max_iterations > 0 && it >= stop.max_iterations) break;
    if (stop.iterations_after_solution > 0 && solved_at >= 0 && it - solved_at >= stop.iterations_after_solution) break;
    if (stop.max_time_s > 0 && (it & 63) == 0 && seconds_since(t0) >= stop.max_time_s) break;

    GroundPoint x_rand;
    if (sampler.coin() < params_.goal_bias)
      x_rand = sampler.in_goal();
    else if (params_.informed && best_goal >= 0)
      x_rand = sampler.informed(best_cost);
    else
      x_rand = sampler.uniform();

    // Nearest node and steering.
    std::size_t near_idx = 0;
    double near_d2 = 0;
    {
      nanoflann::KNNResultSet<double, std::size_t> rs(1);
      rs.init(&near_idx, &near_d2);
      tree.findNeighbors(rs, x_rand.data(), nanoflann::SearchParams());
    }
    GroundPoint x_new = x_rand;
    const double d_near = std::sqrt(near_d2);
    if (d_near > params_.max_edge_m)
      x_new = nodes[near_idx].p + (x_rand - nodes[near_idx].p) * (params_.max_edge_m / d_near);
    if (d_near < 1e-9 || !cc.point_free(x_new)) continue;

    // Neighbourhood: k-nearest with the log n schedule.
    const std::size_t n = nodes.size();
    const std::size_t k = std::min<std::size_t>(
        n, static_cast<std::size_t>(std::ceil(params_.k_rrt * std::log(static_cast<double>(n) + 1))));
    knn_idx.assign(k, 0);
    knn_d2.assign(k, 0);
    nanoflann::KNNResultSet<double, std::size_t> rs(k);
    rs.init(knn_idx.data(), knn_d2.data());
    tree.findNeighbors(rs, x_new.data(), nanoflann::SearchParams());
    const std::size_t found = rs.size();

    // Choose the parent: cheapest cost-to-come first, check motions lazily.
    order.resize(found);
    std::iota(order.begin(), order.end(), 0);
    std::vector<double> via(found);
    for (std::size_t m = 0; m < found; ++m) via[m] = nodes[knn_idx[m]].cost_m + std::sqrt(knn_d2[m]);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return via[a] < via[b] || (via[a] == via[b] && knn_idx[a] < knn_idx[b]); });
    int parent = -1;
    double parent_cost = 0;
    std::vector<std::int8_t> free_edge(found, -1);  // -1 unknown, 0 blocked, 1 free
    for (int m : order) {
      const bool ok = cc.segment_free(nodes[knn_idx[m]].p, x_new);
      free_edge[m] = ok;
      if (ok) {
        parent = static_cast<int>(knn_idx[m]);
        parent_cost = via[m];
        break;
      }
    }
    if (parent < 0) continue;

    const int id = static_cast<int>(nodes.size());
    nodes.push_back({x_new, parent, parent_cost, {}});
    nodes[parent].children.push_back(id);
    tree.addPoints(id, id);

    // Rewire the neighbourhood through the new node.
    bool rewired = false;
    for (std::size_t m = 0; m < found; ++m) {
      const int nb = static_cast<int>(knn_idx[m]);
      if (nb == parent) continue;
      const double c = parent_cost + std::sqrt(knn_d2[m]);
      if (c >= nodes[nb].cost_m - 1e-12) continue;
      if (free_edge[m] == 0) continue;
      if (free_edge[m] < 0 && !cc.segment_free(x_new, nodes[nb].p)) continue;
      auto& siblings = nodes[nodes[nb].parent].children;
      siblings.erase(std::find(siblings.begin(), siblings.end(), nb));
      nodes[nb].parent = id;
      nodes[nb].cost_m = c;
      nodes[id].children.push_back(nb);
      propagate_cost(nodes, nb);
      rewired = true;
    }

    const bool new_goal = pb.goal.contains(x_new);
    if (new_goal) goal_nodes.push_back(id);
    if (new_goal || (rewired && !goal_nodes.empty())) {
      for (int gnode : goal_nodes) {
        const double c = entry_cost(gnode);
        if (c < best_cost - 1e-12) {
          best_cost = c;
          best_goal = gnode;
          if (res.first_solution_s < 0) {
            res.first_solution_s = seconds_since(t0);
            solved_at = it;
          }
          if (on_improve) on_improve(seconds_since(t0), c);
        }
      }
    }
  }
  res.iterations = it;
  res.tree_size = static_cast<long>(nodes.size());
  if (best_goal < 0) {
    res.status = PlannerStatus::kBudgetSpent;
    res.solve_time_s = seconds_since(t0);
    return res;
  }
  // Rewiring may have lowered any goal node's cost since the last scan.
  for (int gnode : goal_nodes)
    if (entry_cost(gnode) < best_cost) best_cost = entry_cost(gnode), best_goal = gnode;

  Path2 path;
  for (int v = best_goal; v >= 0; v = nodes[v].parent) path.push_back(nodes[v].p);
  std::reverse(path.begin(), path.end());
  if (path.size() >= 2 && !pb.goal.contains(path[path.size() - 2])) {
    const GroundPoint q = path[path.size() - 2];
    path.back() = q + entry_fraction(q, path.back(), pb.goal) * (path.back() - q);
  }
  if (params_.simplify) path = shorten_path(path, cc, pb.goal);
  res.status = PlannerStatus::kExactSolution;
  res.path = std::move(path);
  res.path_length_m = path_length_m(res.path);
  res.solve_time_s = seconds_since(t0);
  return res;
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

Path2 shorten_path(const Path2& input, const WallClearance& cc, const GoalDisc& goal, int passes) {
  Path2 path = greedy_shortcut(truncate_at_goal(input, goal), cc);
  // Elastic pull at shrinking vertex spacing: each vertex moves toward the midpoint of its
  // neighbours as far as stays free, so corners wrap tightly around the inflated walls.
  for (const double spacing_m : {4.0, 2.0, 1.0}) {
    if (path.size() < 2) break;
    path = resample_polyline(path, spacing_m);
    for (int pass = 0; pass < passes / 3; ++pass) {
      for (std::size_t k = 1; k + 1 < path.size(); ++k) {
        const GroundPoint target = 0.5 * (path[k - 1] + path[k + 1]);
        for (double alpha = 1.0; alpha > 0.1; alpha *= 0.5) {
          const GroundPoint q = path[k] + alpha * (target - path[k]);
          if (cc.segment_free(path[k - 1], q) && cc.segment_free(q, path[k + 1])) {
            path[k] = q;
            break;
          }
        }
      }
      // Slide the end onto the goal boundary nearest the previous vertex.
      const GroundPoint prev = path[path.size() - 2];
      const GroundPoint off = prev - goal.centre_m;
      if (off.norm() > goal.radius_m) {
        const GroundPoint target = goal.centre_m + off * (goal.radius_m / off.norm());
        for (double alpha = 1.0; alpha > 0.1; alpha *= 0.5) {
          const GroundPoint q = path.back() + alpha * (target - path.back());
          if (goal.contains(q) && cc.segment_free(prev, q)) {
            path.back() = q;
            break;
          }
        }
      }
    }
    path = greedy_shortcut(truncate_at_goal(path, goal), cc);
  }
  return path;
}

}  // namespace vehsim
