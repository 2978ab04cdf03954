// Checks that a race can be run in a world at all, before any planning.
#pragma once

#include "vehsim/worlds/world.hpp"

#include <string>

namespace vehsim {

/// Ground-plane radius of the goal region for a vehicle whose measured position is at
/// `altitude_m`: sqrt(tolerance^2 - (altitude - goal_y)^2), 0 when out of reach.
double goal_radius_in_plane_m(const World& world, double altitude_m);

/// Rejects a race that cannot be run: start overlapping a wall, goal region unreachable for a
/// disc of `radius_m` at `altitude_m` (proved on a free-space raster). Thread-safe.
/// @throws InputError naming the world's file and the field.
void check_race_input(const World& world, double radius_m, double altitude_m, const std::string& vehicle);

}  // namespace vehsim
