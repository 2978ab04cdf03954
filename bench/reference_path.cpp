#include "reference_path.hpp"

#include "vehsim/worlds/clearance.hpp"
#include "vehsim/worlds/free_space_grid.hpp"

#include <cmath>
#include <limits>
#include <queue>
#include <vector>

namespace vehsim::bench {

namespace {

// The 8 neighbours, then the cell itself (a neighbour of the exact start only).
constexpr int kDx[9] = {1, -1, 0, 0, 1, 1, -1, -1, 0};
constexpr int kDz[9] = {0, 0, 1, -1, 1, -1, 1, -1, 0};

/// Theta* over the raster's free cells; node `start` (one past the last cell) is the exact start.
class ThetaStar {
 public:
  ThetaStar(const World& w, double radius_m, const GroundPoint& start, const GroundPoint& goal, double goal_r,
            double res_m)
      : walls_(w, radius_m),
        grid_(w, walls_, res_m),
        start_(start),
        goal_(goal),
        goal_r_(goal_r),
        n_(static_cast<std::size_t>(grid_.nx()) * grid_.nz()),
        g_(n_ + 1, kInf),
        parent_(n_ + 1, -1) {}

  ReferencePath run() {
    ReferencePath out;
    if (!walls_.point_free(start_)) return out;
    if ((start_ - goal_).norm() <= goal_r_) return {true, 0.0, 0};
    const int s = static_cast<int>(n_);
    g_[s] = 0;
    parent_[s] = s;
    open_.push({h(start_), s});
    while (!open_.empty() && open_.top().first < best_) {
      const int k = open_.top().second;
      const double f = open_.top().first;
      open_.pop();
      if (f > g_[k] + h(pos(k)) + 1e-12) continue;  // stale entry
      ++out.expansions;
      try_goal(k);
      expand(k);
    }
    out.found = best_ < kInf;
    out.length_m = best_;
    return out;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  using Item = std::pair<double, int>;

  GroundPoint pos(int k) const {
    return k == static_cast<int>(n_) ? start_ : grid_.centre(k / grid_.nz(), k % grid_.nz());
  }
  double h(const GroundPoint& p) const { return std::max(0.0, (p - goal_).norm() - goal_r_); }

  /// A straight last piece from k (or its parent) to the nearest point of the goal disc.
  void try_goal(int k) {
    for (const int from : {parent_[k], k}) {
      const GroundPoint p = pos(from);
      const double d = (p - goal_).norm();
      const GroundPoint entry = goal_ + goal_r_ * (p - goal_) / d;
      if (g_[from] + d - goal_r_ < best_ && walls_.segment_free(p, entry)) best_ = g_[from] + d - goal_r_;
    }
  }

  void expand(int k) {
    const GroundPoint pk = pos(k);
    int ix, iz;
    grid_.cell_of(pk, &ix, &iz);
    const int neighbours = k == static_cast<int>(n_) ? 9 : 8;
    for (int m = 0; m < neighbours; ++m) {
      const int jx = ix + kDx[m], jz = iz + kDz[m];
      if (jx < 0 || jz < 0 || jx >= grid_.nx() || jz >= grid_.nz() || !grid_.free(jx, jz)) continue;
      const int j = jx * grid_.nz() + jz;
      const GroundPoint pj = grid_.centre(jx, jz);
      const int p = parent_[k];
      const GroundPoint pp = pos(p);
      // Any angle: straight from k's parent when it sees j, else through k.
      if (walls_.segment_free(pp, pj)) {
        relax(j, p, g_[p] + (pj - pp).norm(), pj);
      } else if (walls_.segment_free(pk, pj)) {
        relax(j, k, g_[k] + (pj - pk).norm(), pj);
      }
    }
  }

  void relax(int j, int parent, double g, const GroundPoint& pj) {
    if (g >= g_[j]) return;
    g_[j] = g;
    parent_[j] = parent;
    open_.push({g + h(pj), j});
  }

  WallClearance walls_;
  FreeSpaceGrid grid_;
  GroundPoint start_, goal_;
  double goal_r_;
  std::size_t n_;
  std::vector<double> g_;
  std::vector<int> parent_;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open_;
  double best_ = kInf;
};

}  // namespace

ReferencePath reference_shortest_path(const World& world, double radius_m, const GroundPoint& start_m,
                                      const GroundPoint& goal_m, double goal_radius_m, double resolution_m) {
  return ThetaStar(world, radius_m, start_m, goal_m, goal_radius_m, resolution_m).run();
}

}  // namespace vehsim::bench
