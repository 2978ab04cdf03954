#include "vehsim/worlds/free_space_grid.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace vehsim {

FreeSpaceGrid::FreeSpaceGrid(const World& world, const WallClearance& clearance, double resolution_m)
    : FreeSpaceGrid(world, clearance, resolution_m, clearance.bounds()) {}

FreeSpaceGrid::FreeSpaceGrid(const World& world, const WallClearance& clearance, double resolution_m,
                             const Box2& region)
    : x0_m_(region.min_m.x()), z0_m_(region.min_m.y()), res_m_(resolution_m) {
  nx_ = std::max(1, static_cast<int>(std::floor((region.max_m.x() - region.min_m.x()) / res_m_)));
  nz_ = std::max(1, static_cast<int>(std::floor((region.max_m.y() - region.min_m.y()) / res_m_)));
  free_.assign(static_cast<std::size_t>(nx_) * nz_, 0);
  const double r = clearance.radius_m();
  const Box2& bounds = clearance.bounds();
  for (int ix = 0; ix < nx_; ++ix)
    for (int iz = 0; iz < nz_; ++iz) {
      const GroundPoint c = centre(ix, iz);
      free_[index(ix, iz)] = c.x() >= bounds.min_m.x() + r && c.x() <= bounds.max_m.x() - r &&
                             c.y() >= bounds.min_m.y() + r && c.y() <= bounds.max_m.y() - r;
    }
  // Stamp each wall's inflated footprint instead of querying every cell.
  for (const Box2& b : world.walls) {
    const int i0 = std::max(0, static_cast<int>(std::floor((b.min_m.x() - r - x0_m_) / res_m_)));
    const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((b.max_m.x() + r - x0_m_) / res_m_)));
    const int j0 = std::max(0, static_cast<int>(std::floor((b.min_m.y() - r - z0_m_) / res_m_)));
    const int j1 = std::min(nz_ - 1, static_cast<int>(std::floor((b.max_m.y() + r - z0_m_) / res_m_)));
    for (int ix = i0; ix <= i1; ++ix)
      for (int iz = j0; iz <= j1; ++iz)
        if (distance_sq(centre(ix, iz), b) < r * r) free_[index(ix, iz)] = 0;
  }
}

void FreeSpaceGrid::block(const std::function<bool(const GroundPoint&)>& blocked) {
  for (int ix = 0; ix < nx_; ++ix)
    for (int iz = 0; iz < nz_; ++iz)
      if (free_[index(ix, iz)] && blocked(centre(ix, iz))) free_[index(ix, iz)] = 0;
}

int FreeSpaceGrid::nearest_free(const GroundPoint& p) const {
  int cx, cz;
  cell_of(p, &cx, &cz);
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int ix = std::max(0, cx - 2); ix <= std::min(nx_ - 1, cx + 2); ++ix)
    for (int iz = std::max(0, cz - 2); iz <= std::min(nz_ - 1, cz + 2); ++iz) {
      if (!free(ix, iz)) continue;
      const double d = (centre(ix, iz) - p).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(index(ix, iz));
      }
    }
  return best;
}

double FreeSpaceGrid::goal_cells_radius_m(double goal_radius_m) const {
  return std::max(goal_radius_m, res_m_ * M_SQRT1_2);
}

std::vector<double> FreeSpaceGrid::distance_to_goal(const GroundPoint& goal_m, double goal_radius_m) const {
  // Dijkstra with a bucket queue of one cell's width: every step is at least that long, so a
  // bucket's cells cannot lower one another and are taken in any (here: first-in) order. A cell
  // lowered again is queued again and stale entries are skipped, so the distances are those of
  // the binary-heap Dijkstra, bit for bit, in a fraction of its time.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(free_.size(), inf);
  using Item = std::pair<double, int>;
  std::vector<std::vector<Item>> buckets(1);
  std::size_t current = 0;
  auto push = [&](double d, std::size_t k) {
    const std::size_t b = std::max(current, static_cast<std::size_t>(d / res_m_));
    if (b >= buckets.size()) buckets.resize(b + 1);
    buckets[b].push_back({d, static_cast<int>(k)});
  };
  const double goal_r = goal_cells_radius_m(goal_radius_m);
  for (int ix = 0; ix < nx_; ++ix)
    for (int iz = 0; iz < nz_; ++iz)
      if (free(ix, iz) && (centre(ix, iz) - goal_m).norm() <= goal_r) {
        dist[index(ix, iz)] = 0;
        push(0.0, index(ix, iz));
      }
  const double diag = std::sqrt(2.0) * res_m_;
  for (; current < buckets.size(); ++current) {
    for (std::size_t q = 0; q < buckets[current].size(); ++q) {
      const double d = buckets[current][q].first;  // named, not bound: the lambda captures it (clang 14)
      const int k = buckets[current][q].second;
      if (d > dist[k]) continue;
      const int ix = k / nz_, iz = k % nz_;
      for_each_step(ix, iz, [&](int jx, int jz) {
        const double nd = d + (jx != ix && jz != iz ? diag : res_m_);
        const std::size_t j = index(jx, jz);
        if (nd < dist[j]) {
          dist[j] = nd;
          push(nd, j);
        }
      });
    }
    std::vector<Item>().swap(buckets[current]);
  }
  return dist;
}

bool FreeSpaceGrid::reachable(const GroundPoint& start_m, const GroundPoint& goal_m, double goal_radius_m) const {
  const int s = nearest_free(start_m);
  if (s < 0) return false;
  std::vector<std::uint8_t> seen(free_.size(), 0);
  std::deque<int> queue{s};
  seen[s] = 1;
  const double goal_r = goal_cells_radius_m(goal_radius_m), r_sq = goal_r * goal_r;
  while (!queue.empty()) {
    const int k = queue.front();
    queue.pop_front();
    const int ix = k / nz_, iz = k % nz_;
    if ((centre(ix, iz) - goal_m).squaredNorm() <= r_sq) return true;
    for_each_step(ix, iz, [&](int jx, int jz) {
      const std::size_t j = index(jx, jz);
      if (!seen[j]) {
        seen[j] = 1;
        queue.push_back(static_cast<int>(j));
      }
    });
  }
  return false;
}

}  // namespace vehsim
