// A fine raster of the configuration space of a disc: which cell centres the disc may occupy.
// Used to prove goals unreachable before any planning, and for grid distances.
#pragma once

#include "vehsim/worlds/clearance.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

namespace vehsim {

/// The 8-neighbour steps of a raster, the orthogonal ones first (steps 4-7 are diagonal).
inline constexpr int kRasterStepDx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, kRasterStepDz[8] = {0, 0, 1, -1, 1, -1, 1, -1};

/// The moves of every search over a raster of disc positions: to each free 8-neighbour of cell
/// (ix, iz) inside nx x nz cells that a disc reaches without cutting a corner (a diagonal step
/// needs both orthogonal neighbours free), in the order of kRasterStepDx/Dz.
template <class Free, class Step>
void for_each_raster_step(int ix, int iz, int nx, int nz, Free&& free, Step&& step) {
  for (int m = 0; m < 8; ++m) {
    const int jx = ix + kRasterStepDx[m], jz = iz + kRasterStepDz[m];
    if (jx < 0 || jz < 0 || jx >= nx || jz >= nz || !free(jx, jz)) continue;
    if (m >= 4 && (!free(jx, iz) || !free(ix, jz))) continue;
    step(jx, jz);
  }
}

/// Immutable once built: every query may be called from several threads at once.
class FreeSpaceGrid {
 public:
  /// Rasterises `clearance` over the whole map at `resolution_m`; a cell is free when its centre
  /// is free.
  FreeSpaceGrid(const World& world, const WallClearance& clearance, double resolution_m);
  /// The same over `region` only (see race_region()); points outside it lie in no cell.
  FreeSpaceGrid(const World& world, const WallClearance& clearance, double resolution_m, const Box2& region);

  /// Marks every cell whose centre satisfies `blocked` as occupied (steep ground, say).
  void block(const std::function<bool(const GroundPoint&)>& blocked);

  int nx() const { return nx_; }
  int nz() const { return nz_; }
  double resolution_m() const { return res_m_; }
  GroundPoint centre(int ix, int iz) const { return {x0_m_ + (ix + 0.5) * res_m_, z0_m_ + (iz + 0.5) * res_m_}; }
  bool free(int ix, int iz) const { return free_[index(ix, iz)] != 0; }
  /// Cell containing p; false when p lies outside the raster (the indices are then out of range).
  bool cell_of(const GroundPoint& p, int* ix, int* iz) const {
    *ix = static_cast<int>(std::floor((p.x() - x0_m_) / res_m_));
    *iz = static_cast<int>(std::floor((p.y() - z0_m_) / res_m_));
    return *ix >= 0 && *iz >= 0 && *ix < nx_ && *iz < nz_;
  }

  /// Calls step(jx, jz) for every free 8-neighbour of cell (ix, iz) that a disc moves to without
  /// cutting a corner (a diagonal step needs both orthogonal neighbours free): the moves of every
  /// search over the grid, the orthogonal ones first.
  template <class Step>
  void for_each_step(int ix, int iz, Step&& step) const {
    for_each_raster_step(
        ix, iz, nx_, nz_, [this](int jx, int jz) { return free(jx, jz); }, step);
  }

  /// Goal discs: a disc narrower than a cell may hold no cell centre, so the cells whose centre
  /// is within this of the goal count as inside: max(radius, half a cell diagonal).
  double goal_cells_radius_m(double goal_radius_m) const;

  /// True when some free cell inside the disc (goal_m, goal_radius_m) is 8-connected through free
  /// cells to the free cell nearest `start_m` (within two cells of the start's cell).
  bool reachable(const GroundPoint& start_m, const GroundPoint& goal_m, double goal_radius_m) const;

  /// 8-connected Dijkstra distance (metres) from every free cell to the free cells inside the goal
  /// disc; +infinity where unreachable.
  std::vector<double> distance_to_goal(const GroundPoint& goal_m, double goal_radius_m) const;

 private:
  std::size_t index(int ix, int iz) const { return static_cast<std::size_t>(ix) * nz_ + iz; }

  double x0_m_, z0_m_, res_m_;
  int nx_, nz_;
  std::vector<std::uint8_t> free_;
};

/// FreeSpaceGrid(world, clearance, resolution_m, region) with the cells `blocked` (may be empty)
/// then marked occupied, asked reachable(start_m, goal_m, goal_radius_m): the same answer, but no
/// whole raster is built. A best-first search towards the goal rasterises a 64 x 64 tile of cells
/// only when it enters it, so an open map costs about the tiles along the way, not the map's area.
bool disc_reachable(const WallClearance& clearance, const Box2& region, double resolution_m,
                    const std::function<bool(const GroundPoint&)>& blocked, const GroundPoint& start_m,
                    const GroundPoint& goal_m, double goal_radius_m);

}  // namespace vehsim
