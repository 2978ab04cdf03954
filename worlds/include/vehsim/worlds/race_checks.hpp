// Checks that a race can be run in a world at all, before any planning.
#pragma once

#include "vehsim/worlds/world.hpp"

#include <limits>
#include <string>

namespace vehsim {

/// Ground-plane radius of the goal region for a vehicle whose measured position is at
/// `altitude_m`: sqrt(tolerance^2 - (altitude - goal_y)^2), 0 when out of reach.
double goal_radius_in_plane_m(const World& world, double altitude_m);

/// Height of a vehicle's measured position at the goal, for the 10 m rule: `ride_height_m` above
/// start_pos on flat worlds (the course's vehicles keep their release level), above the ground
/// at goal_pos over a heightfield (they follow the ground).
double height_at_goal_m(const World& world, double ride_height_m);

/// Rejects a race that cannot be run: start overlapping a wall, goal region unreachable for a
/// disc of `radius_m` at `altitude_m` (proved on a free-space raster) without crossing ground
/// steeper than `max_grade` (rise over run; a vehicle that flies has no limit). Thread-safe.
/// @throws InputError naming the world's file and the field.
void check_race_input(const World& world, double radius_m, double altitude_m, const std::string& vehicle,
                      double max_grade = std::numeric_limits<double>::infinity());

}  // namespace vehsim
