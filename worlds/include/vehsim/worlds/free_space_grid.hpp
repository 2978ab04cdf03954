// A fine raster of the configuration space of a disc: which cell centres the disc may occupy.
// Used to prove goals unreachable before any planning, and for grid distances.
#pragma once

#include "vehsim/worlds/clearance.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace vehsim {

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
  GroundPoint centre(int ix, int iz) const;
  bool free(int ix, int iz) const { return free_[index(ix, iz)] != 0; }
  /// Cell containing p, or -1 components when outside.
  bool cell_of(const GroundPoint& p, int* ix, int* iz) const;

  /// Goal discs: a disc narrower than a cell may hold no cell centre, so the cells whose centre
  /// is within max(radius, half a cell diagonal) of the goal count as inside.

  /// True when some free cell inside the disc (goal_m, goal_radius_m) is 8-connected through free
  /// cells to the free cell nearest `start_m`.
  bool reachable(const GroundPoint& start_m, const GroundPoint& goal_m, double goal_radius_m) const;

  /// 8-connected Dijkstra distance (metres) from every free cell to the free cells inside the goal
  /// disc; +infinity where unreachable.
  std::vector<double> distance_to_goal(const GroundPoint& goal_m, double goal_radius_m) const;

 private:
  std::size_t index(int ix, int iz) const { return static_cast<std::size_t>(ix) * nz_ + iz; }
  int nearest_free(const GroundPoint& p) const;
  double goal_cells_radius_m(double goal_radius_m) const;

  double x0_m_, z0_m_, res_m_;
  int nx_, nz_;
  std::vector<std::uint8_t> free_;
};

}  // namespace vehsim
