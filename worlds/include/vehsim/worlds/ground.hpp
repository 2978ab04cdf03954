// Queries on a world's ground surface: the heightfield's triangles (vehsim/worlds/world.hpp), or
// the plane y = 0 of a flat world. Pure functions of an immutable World: thread-safe.
#pragma once

#include "vehsim/worlds/world.hpp"

#include <Eigen/Core>

namespace vehsim {

/// An upper bound on the ground height within horizontal distance `radius_m` of `p`: the highest
/// sample of every heightfield cell that meets the square around the disc (each triangle is
/// highest at a corner), so a sphere of that radius centred above it by its radius is clear.
double max_ground_in_disc_m(const World& world, const GroundPoint& p, double radius_m);

/// Distance from `p_m` (x, y, z) to the ground surface: exact when it is at most `search_m` (the
/// triangles within that horizontal distance are searched), at least `search_m` otherwise; the
/// negative height below the ground for a point under it.
double ground_distance_m(const World& world, const Eigen::Vector3d& p_m, double search_m);

/// Upward unit normal of the ground triangle under `p` (clamped to the map).
Eigen::Vector3d ground_normal(const World& world, const GroundPoint& p);

}  // namespace vehsim
