#include "vehsim/worlds/free_space_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <tuple>
#include <utility>

namespace vehsim {

namespace {

/// Where the cells of a raster over a region lie: FreeSpaceGrid's layout, for searches that keep
/// no raster.
struct RasterShape {
  double x0_m, z0_m, res_m;
  int nx, nz;
  RasterShape(const Box2& region, double resolution_m)
      : x0_m(region.min_m.x()), z0_m(region.min_m.y()), res_m(resolution_m) {
    nx = std::max(1, static_cast<int>(std::floor((region.max_m.x() - region.min_m.x()) / res_m)));
    nz = std::max(1, static_cast<int>(std::floor((region.max_m.y() - region.min_m.y()) / res_m)));
  }
  RasterShape(double x0, double z0, double res, int cells_x, int cells_z)
      : x0_m(x0), z0_m(z0), res_m(res), nx(cells_x), nz(cells_z) {}
  GroundPoint centre(int ix, int iz) const { return {x0_m + (ix + 0.5) * res_m, z0_m + (iz + 0.5) * res_m}; }
  int cell_x(double x) const { return static_cast<int>(std::floor((x - x0_m) / res_m)); }
  int cell_z(double z) const { return static_cast<int>(std::floor((z - z0_m) / res_m)); }
};

/// The free cell nearest p among the 5 x 5 around p's cell (first in x, then z, on ties); -1 when
/// none. Cells are numbered ix * nz + iz.
template <class Free>
int nearest_free_cell(const RasterShape& r, Free&& free, const GroundPoint& p) {
  const int cx = r.cell_x(p.x()), cz = r.cell_z(p.y());
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int ix = std::max(0, cx - 2); ix <= std::min(r.nx - 1, cx + 2); ++ix)
    for (int iz = std::max(0, cz - 2); iz <= std::min(r.nz - 1, cz + 2); ++iz) {
      if (!free(ix, iz)) continue;
      const double d = (r.centre(ix, iz) - p).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = ix * r.nz + iz;
      }
    }
  return best;
}

/// Whether a cell whose centre lies within goal_r of goal_m is connected to the free cell nearest
/// start_m by raster steps. Best-first on the straight distance to the goal (ties in the order
/// cells were found): it ends on reaching the goal, or when every connected cell was seen.
/// `seen(k)` marks cell k and says whether it already was.
template <class Free, class Seen>
bool best_first_reachable(const RasterShape& r, Free&& free, Seen&& seen, const GroundPoint& start_m,
                          const GroundPoint& goal_m, double goal_r) {
  const int s = nearest_free_cell(r, free, start_m);
  if (s < 0) return false;
  using Item = std::tuple<double, std::uint64_t, int>;  // distance to the goal, order found, cell
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  std::uint64_t found = 0;
  auto discover = [&](int ix, int iz) {
    const int k = ix * r.nz + iz;
    if (!seen(k)) open.emplace((r.centre(ix, iz) - goal_m).norm(), found++, k);
  };
  discover(s / r.nz, s % r.nz);
  while (!open.empty()) {
    const auto [d, order, k] = open.top();
    open.pop();
    if (d <= goal_r) return true;
    for_each_raster_step(k / r.nz, k % r.nz, r.nx, r.nz, free, discover);
  }
  return false;
}

/// One byte of flags per cell of a raster, kept in 64 x 64 tiles made when first touched: a
/// search that sees a few cells of a 4096 x 4096 raster allocates a few tiles.
class LazyCellFlags {
 public:
  explicit LazyCellFlags(const RasterShape& r) : nz_(r.nz), tiles_z_((r.nz + kTile - 1) / kTile) {
    tiles_.resize(static_cast<std::size_t>((r.nx + kTile - 1) / kTile) * tiles_z_);
  }
  std::uint8_t& at(int ix, int iz) {
    std::unique_ptr<Tile>& t = tiles_[static_cast<std::size_t>(ix / kTile) * tiles_z_ + iz / kTile];
    if (!t) t = std::make_unique<Tile>();  // value-initialised: all flags clear
    return (*t)[(ix % kTile) * kTile + iz % kTile];
  }
  std::uint8_t& at(int k) { return at(k / nz_, k % nz_); }

 private:
  static constexpr int kTile = 64;
  using Tile = std::array<std::uint8_t, kTile * kTile>;
  int nz_, tiles_z_;
  std::vector<std::unique_ptr<Tile>> tiles_;
};

}  // namespace

bool disc_reachable(const WallClearance& clearance, const Box2& region, double resolution_m,
                    const std::function<bool(const GroundPoint&)>& blocked, const GroundPoint& start_m,
                    const GroundPoint& goal_m, double goal_radius_m) {
  enum : std::uint8_t { kTested = 1, kFree = 2, kSeen = 4 };
  const RasterShape r(region, resolution_m);
  LazyCellFlags flags(r);
  auto free = [&](int ix, int iz) {
    std::uint8_t& f = flags.at(ix, iz);
    if (!(f & kTested)) {
      const GroundPoint c = r.centre(ix, iz);
      f |= kTested | (clearance.point_free(c) && !(blocked && blocked(c)) ? kFree : 0);
    }
    return (f & kFree) != 0;
  };
  auto seen = [&](int k) {
    std::uint8_t& f = flags.at(k);
    const bool was = f & kSeen;
    f |= kSeen;
    return was;
  };
  const double goal_r = std::max(goal_radius_m, resolution_m * M_SQRT1_2);  // as goal_cells_radius_m()
  return best_first_reachable(r, free, seen, start_m, goal_m, goal_r);
}

FreeSpaceGrid::FreeSpaceGrid(const World& world, const WallClearance& clearance, double resolution_m)
    : FreeSpaceGrid(world, clearance, resolution_m, clearance.bounds()) {}

FreeSpaceGrid::FreeSpaceGrid(const World& world, const WallClearance& clearance, double resolution_m,
                             const Box2& region)
    : x0_m_(region.min_m.x()), z0_m_(region.min_m.y()), res_m_(resolution_m) {
  const RasterShape shape(region, resolution_m);
  nx_ = shape.nx;
  nz_ = shape.nz;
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
  const RasterShape shape(x0_m_, z0_m_, res_m_, nx_, nz_);
  std::vector<std::uint8_t> seen(free_.size(), 0);
  auto mark = [&](int k) { return std::exchange(seen[k], 1) != 0; };
  auto free_cell = [this](int ix, int iz) { return free(ix, iz); };
  return best_first_reachable(shape, free_cell, mark, start_m, goal_m, goal_cells_radius_m(goal_radius_m));
}

}  // namespace vehsim
