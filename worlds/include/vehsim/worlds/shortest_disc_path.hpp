// The exact shortest path of a disc among axis-aligned walls, and the least time to fly a length
// at a speed and acceleration limit: the parts of a certified lower bound on a race.
#pragma once

#include "vehsim/core/geometry.hpp"
#include "vehsim/core/planning.hpp"
#include "vehsim/core/rules.hpp"

#include <vector>

namespace vehsim {

/// A shortest path of a disc's centre: straight pieces and arcs, as a polyline (arcs sampled).
struct DiscPath {
  bool found = false;
  /// false: the search among many walls stopped before it proved the path clear of all of them;
  /// the path then avoids only some, and is no longer than the shortest.
  bool exact = true;
  double length_m = 0;  ///< exact: the straight pieces plus the arcs, to the goal region's edge
  std::vector<GroundPoint> points;
};

/// How shortest_disc_path() searches among many walls.
struct DiscPathOptions {
  /// Up to this many walls, one graph over all of them.
  std::size_t all_walls_at_once = 64;
  /// Beyond, a graph over the walls the paths so far have met, grown until its path meets no
  /// other wall, or until it would hold more walls than this: then the path (exact = false) is
  /// the shortest among those walls, no longer than the true one, and the bound still holds.
  std::size_t max_graph_walls = 3000;
  /// At most this many graphs are searched, each over more walls than the last; then, as above.
  std::size_t max_rounds = 40;
};

/// The shortest path of a disc of `radius_m` from `start` into `goal` (the path ends where the
/// centre enters the goal disc) among the walls, exact for the geometry: each wall grown by the
/// radius is a box with rounded corners, and the path is found on the graph of the tangents
/// between the corner circles, the start and the goal, and the arcs along the circles between
/// them. Walls may touch and overlap; the map's edges are not walls. A start inside a grown wall
/// gives found = false.
DiscPath shortest_disc_path(const std::vector<Box2>& walls, double radius_m, const GroundPoint& start,
                            const GoalDisc& goal, const DiscPathOptions& options = {});

/// Least time to cover `length_m` from rest with speed at most `max_speed_mps` and acceleration
/// at most `max_accel_mps2`, turns free, in steps of `step_s` of the course's update (v += a dt,
/// clipped, then x += v dt): full acceleration, then cruise, to the first step that has covered
/// the length. A whole number of steps; a race, which ends at a step, can be no faster.
double least_time_s(double length_m, double max_speed_mps, double max_accel_mps2, double step_s = rules::kStepS);

}  // namespace vehsim
