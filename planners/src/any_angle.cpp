#include "vehsim/planners/any_angle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

namespace vehsim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A* over the raster's free cells, 8-connected without cutting corners; node n_ (one past the
/// last cell) is the exact start, linked to the free cells around it that it sees.
class RasterAStar {
 public:
  RasterAStar(const WallClearance& walls, const FreeSpaceGrid& grid, const GroundPoint& start, const GoalDisc& goal)
      : walls_(walls),
        grid_(grid),
        start_(start),
        goal_(goal),
        goal_cells_r_(grid.goal_cells_radius_m(goal.radius_m)),
        n_(static_cast<int>(static_cast<std::size_t>(grid.nx()) * grid.nz())),
        g_(n_ + 1, kInf),
        parent_(n_ + 1, -1) {}

  /// Cell centres from the start to the first cell in the goal disc; empty when there is none.
  Path2 run(long* expansions) {
    g_[n_] = 0;
    open_.push({h(start_), n_});
    while (!open_.empty()) {
      const auto [f, k] = open_.top();
      open_.pop();
      const double to_goal = (pos(k) - goal_.centre_m).norm();
      if (f > g_[k] + h_of(to_goal) + kStaleM) continue;
      ++*expansions;
      if (to_goal <= goal_cells_r_) return chain(k);
      expand(k);
    }
    return {};
  }

 private:
  static constexpr double kStaleM = 1e-9;
  using Item = std::pair<double, int>;

  GroundPoint pos(int k) const { return k == n_ ? start_ : grid_.centre(k / grid_.nz(), k % grid_.nz()); }
  /// The heuristic: the distance to the goal disc, from the distance to its centre.
  double h_of(double to_goal_m) const { return std::max(0.0, to_goal_m - goal_.radius_m); }
  double h(const GroundPoint& p) const { return h_of((p - goal_.centre_m).norm()); }

  Path2 chain(int k) const {
    Path2 path;
    for (int v = k; v >= 0; v = parent_[v]) path.push_back(pos(v));
    std::reverse(path.begin(), path.end());
    return path;
  }

  void expand(int k) {
    const GroundPoint pk = pos(k);
    auto relax = [&](int jx, int jz) {
      const GroundPoint pj = grid_.centre(jx, jz);
      const int j = jx * grid_.nz() + jz;
      const double g = g_[k] + (pj - pk).norm();
      if (g >= g_[j]) return;
      g_[j] = g;
      parent_[j] = k;
      open_.push({g + h(pj), j});
    };
    if (k != n_) return grid_.for_each_step(k / grid_.nz(), k % grid_.nz(), relax);
    // The exact start: its cell's 8 neighbours, then the cell itself, where free and in sight.
    static constexpr int kDx[9] = {1, -1, 0, 0, 1, 1, -1, -1, 0}, kDz[9] = {0, 0, 1, -1, 1, -1, 1, -1, 0};
    int ix, iz;
    if (!grid_.cell_of(start_, &ix, &iz)) return;
    for (int m = 0; m < 9; ++m) {
      const int jx = ix + kDx[m], jz = iz + kDz[m];
      if (jx < 0 || jz < 0 || jx >= grid_.nx() || jz >= grid_.nz() || !grid_.free(jx, jz)) continue;
      if (walls_.segment_free(start_, grid_.centre(jx, jz))) relax(jx, jz);
    }
  }

  const WallClearance& walls_;
  const FreeSpaceGrid& grid_;
  GroundPoint start_;
  GoalDisc goal_;
  double goal_cells_r_;
  int n_;
  std::vector<double> g_;
  std::vector<int> parent_;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open_;
};

/// From each kept vertex, straight on to the farthest later vertex of `chain` it sees (a raster
/// path's vertices are a cell apart, so this scans forward once): only checked pieces remain.
Path2 pull_taut(const Path2& chain, const WallClearance& walls) {
  Path2 out{chain.front()};
  std::size_t i = 0;
  while (i + 1 < chain.size()) {
    std::size_t j = i + 1;
    while (j + 1 < chain.size() && walls.segment_free(chain[i], chain[j + 1])) ++j;
    if (j == i + 1 && !walls.segment_free(chain[i], chain[j])) return {};  // a raster step the disc cannot take
    out.push_back(chain[j]);
    i = j;
  }
  return out;
}

}  // namespace

AnyAnglePath any_angle_path(const WallClearance& walls, const FreeSpaceGrid& grid, const GroundPoint& start_m,
                            const GoalDisc& goal) {
  AnyAnglePath out;
  if (!walls.point_free(start_m)) return out;
  if (goal.contains(start_m)) return {true, {start_m}, 0.0, 0};
  const Path2 chain = RasterAStar(walls, grid, start_m, goal).run(&out.expansions);
  if (chain.size() < 2) return out;
  Path2 path = pull_taut(chain, walls);
  if (path.size() < 2) return out;
  // End where the last piece enters the goal disc.
  const GroundPoint q = path[path.size() - 2];
  path.back() = q + entry_fraction(q, path.back(), goal) * (path.back() - q);
  out.found = true;
  out.path = std::move(path);
  out.length_m = path_length_m(out.path);
  return out;
}

}  // namespace vehsim
