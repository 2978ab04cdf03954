// Where a car's body sits over the ground at a planar pose: the quasi-static model of a rigid
// body on four equal springs, which settles on the least-squares plane through the ground under
// its four wheels. It tells a planner where the chassis would bottom out: on a crest between the
// axles (breakover), where the nose or the tail meets a rise (approach and departure), and on a
// bump under the body higher than its clearance. Pure functions of an immutable World:
// thread-safe.
#pragma once

#include "vehsim/core/car.hpp"
#include "vehsim/worlds/world.hpp"

namespace vehsim {

/// The body over the ground at one pose, its suspension at rest under the car's weight.
struct ChassisFit {
  /// Least height of the underside above the ground straight below it (negative: the ground
  /// comes through it), at the rest clearance; at a compression c the underside is c lower.
  double clearance_m = 0;
  GroundPoint lowest_m{0, 0};  ///< where that least height is
  /// Largest compression beyond rest a wheel needs to stay on the body's plane: above the
  /// suspension's travel it bottoms out and the body rides on it.
  double compression_m = 0;
  /// Largest distance of a wheel's ground from the plane, either way: how far the ground twists
  /// the suspension (0 on any plane).
  double twist_m = 0;
};

/// Samples the underside at most this far apart along the body and across it: a bump shorter
/// than the first, or narrower than the second, may fall between samples (a heightfield's bumps
/// are at least two of its samples wide).
constexpr double kChassisSampleM = 0.5;
constexpr double kChassisAcrossSampleM = 1.0;

/// The body at rear-axle pose `rear_axle` (heading 0 along +x, toward +z positive) over the
/// world's ground. On a flat world: the rest clearance everywhere, no compression or twist.
ChassisFit chassis_fit(const World& world, const CarUnderbody& body, const Pose2& rear_axle);

/// Is the body, its underside kept `keep_m` above the ground and no wheel past its travel
/// (chassis_fit), held at none of `headings` evenly spread headings with the underside's centre
/// at `centre`? A ground planner closes such a place like a wall. Places where the ground within
/// the body's reach varies too little to touch it are answered without fitting.
bool chassis_blocked_at_every_heading(const World& world, const CarUnderbody& body, const GroundPoint& centre,
                                      double keep_m, int headings = 16);

}  // namespace vehsim
