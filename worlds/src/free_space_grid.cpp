#include "vehsim/worlds/free_space_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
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

/// Goal discs narrower than a cell may hold no cell centre: the cells whose centre is within
/// max(radius, half a cell's diagonal) count as inside.
double goal_cells_radius(double goal_radius_m, double cell_m) { return std::max(goal_radius_m, cell_m * M_SQRT1_2); }

/// Writes whether the disc of `clearance` may sit at each cell centre of the block
/// [ix0, ix1) x [iz0, iz1): inside the map by its radius, then every wall's inflated footprint
/// stamped out (no query per cell). `walls` calls its visitor with every wall that may block a
/// cell of the block; `set(ix, iz, free)` receives each answer (false ones possibly twice).
template <class Walls, class Set>
void rasterise(const RasterShape& r, const WallClearance& clearance, int ix0, int ix1, int iz0, int iz1, Walls&& walls,
               Set&& set) {
  const double rad = clearance.radius_m();
  const Box2& bounds = clearance.bounds();
  for (int ix = ix0; ix < ix1; ++ix)
    for (int iz = iz0; iz < iz1; ++iz) {
      const GroundPoint c = r.centre(ix, iz);
      set(ix, iz,
          c.x() >= bounds.min_m.x() + rad && c.x() <= bounds.max_m.x() - rad && c.y() >= bounds.min_m.y() + rad &&
              c.y() <= bounds.max_m.y() - rad);
    }
  walls([&](const Box2& b) {
    const int i0 = std::max(ix0, static_cast<int>(std::floor((b.min_m.x() - rad - r.x0_m) / r.res_m)));
    const int i1 = std::min(ix1 - 1, static_cast<int>(std::floor((b.max_m.x() + rad - r.x0_m) / r.res_m)));
    const int j0 = std::max(iz0, static_cast<int>(std::floor((b.min_m.y() - rad - r.z0_m) / r.res_m)));
    const int j1 = std::min(iz1 - 1, static_cast<int>(std::floor((b.max_m.y() + rad - r.z0_m) / r.res_m)));
    for (int ix = i0; ix <= i1; ++ix)
      for (int iz = j0; iz <= j1; ++iz)
        if (distance_sq(r.centre(ix, iz), b) < rad * rad) set(ix, iz, false);
  });
}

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
/// `seen(ix, iz)` marks the cell and says whether it already was.
template <class Free, class Seen>
bool best_first_reachable(const RasterShape& r, Free&& free, Seen&& seen, const GroundPoint& start_m,
                          const GroundPoint& goal_m, double goal_r) {
  const int s = nearest_free_cell(r, free, start_m);
  if (s < 0) return false;
  struct Item {
    double to_goal_m;
    std::uint64_t order;  // found before: taken before on a tie
    int ix, iz;
    bool operator>(const Item& o) const { return to_goal_m != o.to_goal_m ? to_goal_m > o.to_goal_m : order > o.order; }
  };
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  std::uint64_t found = 0;
  auto discover = [&](int ix, int iz) {
    if (!seen(ix, iz)) open.push({(r.centre(ix, iz) - goal_m).norm(), found++, ix, iz});
  };
  discover(s / r.nz, s % r.nz);
  while (!open.empty()) {
    const Item at = open.top();
    open.pop();
    if (at.to_goal_m <= goal_r) return true;
    for_each_raster_step(at.ix, at.iz, r.nx, r.nz, free, discover);
  }
  return false;
}

/// One byte of flags per cell of a raster, kept in 64 x 64 tiles made when first touched: a
/// search that sees a few cells of a 4096 x 4096 raster makes a few tiles. A new tile is handed
/// to `fill(ix0, ix1, iz0, iz1, at)` with its cell range and an accessor `at(ix, iz)` to set up.
template <class Fill>
class LazyCellFlags {
 public:
  LazyCellFlags(const RasterShape& r, Fill fill)
      : nx_(r.nx), nz_(r.nz), tiles_z_((r.nz + kTile - 1) / kTile), fill_(std::move(fill)) {
    tiles_.resize(static_cast<std::size_t>((r.nx + kTile - 1) / kTile) * tiles_z_);
  }
  std::uint8_t& at(int ix, int iz) {
    const std::size_t index = static_cast<std::size_t>(ix / kTile) * tiles_z_ + iz / kTile;
    if (index == last_index_) return (*last_)[(ix % kTile) * kTile + iz % kTile];  // most steps stay in a tile
    std::unique_ptr<Tile>& t = tiles_[index];
    if (!t) {
      t = std::make_unique<Tile>();  // value-initialised: all flags clear
      Tile& made = *t;
      const int ix0 = ix / kTile * kTile, iz0 = iz / kTile * kTile;
      fill_(ix0, std::min(nx_, ix0 + kTile), iz0, std::min(nz_, iz0 + kTile),
            [&](int jx, int jz) -> std::uint8_t& { return made[(jx % kTile) * kTile + jz % kTile]; });
    }
    last_index_ = index;
    last_ = t.get();
    return (*t)[(ix % kTile) * kTile + iz % kTile];
  }

 private:
  static constexpr int kTile = 64;
  using Tile = std::array<std::uint8_t, kTile * kTile>;
  int nx_, nz_, tiles_z_;
  Fill fill_;
  std::vector<std::unique_ptr<Tile>> tiles_;
  std::size_t last_index_ = static_cast<std::size_t>(-1);
  Tile* last_ = nullptr;
};

}  // namespace

bool disc_reachable(const WallClearance& clearance, const Box2& region, double resolution_m,
                    const std::function<bool(const GroundPoint&)>& blocked, const GroundPoint& start_m,
                    const GroundPoint& goal_m, double goal_radius_m) {
  enum : std::uint8_t { kFree = 1, kSeen = 2 };
  const RasterShape r(region, resolution_m);
  // A tile is rasterised whole when the search first touches it, walls stamped as FreeSpaceGrid
  // stamps them, then the `blocked` test on its free cells.
  auto fill = [&](int ix0, int ix1, int iz0, int iz1, auto&& at) {
    const Box2 area{r.centre(ix0, iz0), r.centre(ix1 - 1, iz1 - 1)};
    rasterise(
        r, clearance, ix0, ix1, iz0, iz1, [&](auto&& stamp) { clearance.for_each_wall_near(area, stamp); },
        [&](int ix, int iz, bool free) { at(ix, iz) = free ? kFree : 0; });
    if (blocked)
      for (int ix = ix0; ix < ix1; ++ix)
        for (int iz = iz0; iz < iz1; ++iz)
          if (at(ix, iz) && blocked(r.centre(ix, iz))) at(ix, iz) = 0;
  };
  LazyCellFlags flags(r, fill);
  auto free = [&](int ix, int iz) { return (flags.at(ix, iz) & kFree) != 0; };
  auto seen = [&](int ix, int iz) {
    std::uint8_t& f = flags.at(ix, iz);
    const bool was = f & kSeen;
    f |= kSeen;
    return was;
  };
  return best_first_reachable(r, free, seen, start_m, goal_m, goal_cells_radius(goal_radius_m, resolution_m));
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
  rasterise(
      shape, clearance, 0, nx_, 0, nz_,
      [&](auto&& stamp) {
        for (const Box2& b : world.walls) stamp(b);
      },
      [&](int ix, int iz, bool free) { free_[index(ix, iz)] = free; });
}

void FreeSpaceGrid::block(const std::function<bool(const GroundPoint&)>& blocked) {
  for (int ix = 0; ix < nx_; ++ix)
    for (int iz = 0; iz < nz_; ++iz)
      if (free_[index(ix, iz)] && blocked(centre(ix, iz))) free_[index(ix, iz)] = 0;
}

double FreeSpaceGrid::goal_cells_radius_m(double goal_radius_m) const {
  return goal_cells_radius(goal_radius_m, res_m_);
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
  auto relax = [&](double nd, std::size_t j) {
    if (nd < dist[j]) {
      dist[j] = nd;
      push(nd, j);
    }
  };
  // The raster's steps, in for_each_raster_step's order, as index offsets (x moves by nz cells, z by
  // one): off the raster's border no step needs a bounds test.
  std::ptrdiff_t along_x[8], along_z[8];
  for (int m = 0; m < 8; ++m)
    along_x[m] = static_cast<std::ptrdiff_t>(kRasterStepDx[m]) * nz_, along_z[m] = kRasterStepDz[m];
  for (; current < buckets.size(); ++current) {
    for (std::size_t q = 0; q < buckets[current].size(); ++q) {
      const double d = buckets[current][q].first;  // named, not bound: the lambda captures it (clang 14)
      const int k = buckets[current][q].second;
      if (d > dist[k]) continue;
      const int ix = k / nz_, iz = k % nz_;
      if (ix == 0 || iz == 0 || ix == nx_ - 1 || iz == nz_ - 1) {
        for_each_step(ix, iz,
                      [&](int jx, int jz) { relax(d + (jx != ix && jz != iz ? diag : res_m_), index(jx, jz)); });
        continue;
      }
      for (int m = 0; m < 8; ++m) {
        const std::size_t j = k + along_x[m] + along_z[m];
        if (!free_[j]) continue;
        // A diagonal step needs both cells it passes between free (no corner cutting).
        if (m >= 4 && (!free_[k + along_x[m]] || !free_[k + along_z[m]])) continue;
        relax(d + (m >= 4 ? diag : res_m_), j);
      }
    }
    std::vector<Item>().swap(buckets[current]);
  }
  return dist;
}

bool FreeSpaceGrid::reachable(const GroundPoint& start_m, const GroundPoint& goal_m, double goal_radius_m) const {
  const RasterShape shape(x0_m_, z0_m_, res_m_, nx_, nz_);
  std::vector<std::uint8_t> seen(free_.size(), 0);
  auto mark = [&](int ix, int iz) { return std::exchange(seen[index(ix, iz)], 1) != 0; };
  auto free_cell = [this](int ix, int iz) { return free(ix, iz); };
  return best_first_reachable(shape, free_cell, mark, start_m, goal_m, goal_cells_radius_m(goal_radius_m));
}

}  // namespace vehsim
