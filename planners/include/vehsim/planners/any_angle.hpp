// Near-shortest paths for a disc from a raster of its free space: the shortest 8-connected path
// between cell centres (A*), then pulled taut (each vertex goes straight on to the farthest later
// one it sees), so it bends only where walls make it. Every straight piece is checked exactly
// against the walls: the path is collision-free, and a guide for sampling planners on large maps,
// where it finds the right way round in milliseconds.
#pragma once

#include "vehsim/core/planning.hpp"
#include "vehsim/worlds/free_space_grid.hpp"

namespace vehsim {

struct AnyAnglePath {
  bool found = false;
  Path2 path;           ///< start first; the last point is where the path enters the goal disc
  double length_m = 0;  ///< of `path`
  long expansions = 0;
};

/// A path from `start_m` into `goal` for the disc of `walls` (whose radius the raster `grid` must
/// have been built with); not found when the raster has no way (a passage narrower than its
/// cells may close). Not thread-safe for one `walls` (see WallClearance); the grid may be shared.
AnyAnglePath any_angle_path(const WallClearance& walls, const FreeSpaceGrid& grid, const GroundPoint& start_m,
                            const GoalDisc& goal);

}  // namespace vehsim
