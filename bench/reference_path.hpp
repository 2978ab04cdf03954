// Reference shortest paths for a disc, to measure planners against: any-angle search (Theta*)
// on a fine raster of the disc's free space, every straight piece checked exactly against the
// walls. The result is a collision-free path, so its length can only overestimate the shortest.
// Deliberately its own code, sharing nothing with the planners it measures (whose guide is an
// 8-connected raster path pulled taut, planners/any_angle.hpp).
#pragma once

#include "vehsim/worlds/world.hpp"

namespace vehsim::bench {

struct ReferencePath {
  bool found = false;
  double length_m = 0;  ///< start to the first point within the goal radius
  long expansions = 0;
};

/// Shortest path found for a disc of `radius_m` from `start_m` into the disc (`goal_m`,
/// `goal_radius_m`), searching cell centres `resolution_m` apart with any-angle parents.
ReferencePath reference_shortest_path(const World& world, double radius_m, const GroundPoint& start_m,
                                      const GroundPoint& goal_m, double goal_radius_m, double resolution_m);

}  // namespace vehsim::bench
