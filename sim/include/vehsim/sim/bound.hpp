// A certified lower bound on a race: no racer of the vehicle can finish the world faster.
#pragma once

#include "vehsim/core/control.hpp"
#include "vehsim/vehicles/vehicle.hpp"
#include "vehsim/worlds/world.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vehsim {

/// A race's lower bound and what it rests on.
struct RaceBound {
  std::optional<double> lower_bound_s;  ///< none where vehsim computes none (see `assumes`)
  double path_m = 0;                    ///< the shortest path of the vehicle's disc into the goal region
  bool path_exact = true;  ///< false: the walls were too many to finish the search, and path_m is shorter still
  std::string assumes;     ///< one line: how it is computed and what it leaves out
};

/// The exact shortest path of the vehicle's footprint disc from the start into the goal region
/// among the walls (shortest_disc_path()), timed by what the vehicle's vehicle_limits() allow:
/// - a vehicle that gravity does not move (the drone): from rest at its speed and acceleration
///   limits, turns free (least_time_s()); over a heightfield its ground track bounds its 3D path;
/// - the car on flat ground: its own full-throttle run straight ahead from the release, in
///   Bullet (full_throttle_run()), turns and braking free;
/// - the car over a heightfield, where a downhill can beat that run: the energy its engine,
///   its downforce and the deepest drop from the release can give it (least_time_by_energy_s()).
/// None for a vehicle without limits. Thread-safe; each call computes afresh (BoundCache keeps them).
RaceBound race_bound(const World& world, const Vehicle& vehicle);

/// Full throttle, wheels straight, every step.
class FullThrottle final : public Controller {
 public:
  Command command(const Observation&) override { return CarCommand{0.0, 1.0, 0.0, 0.0}; }
};

/// A vehicle's full-throttle run straight ahead from the release on flat open ground, in Bullet:
/// the distance it has covered along the ground after each step.
struct StraightRun {
  std::vector<double> t_s, distance_m;  ///< per step from the release, time rising
  /// When the run has covered `length_m`, interpolated between steps; past its end, at the
  /// fastest speed it reached or `max_speed_mps`, whichever is faster (a car still gaining speed
  /// at the run's end gains no more than its cap allows).
  double time_to_cover_s(double length_m, double max_speed_mps = 0) const;
};

/// Longest run full_throttle_run() drives, m: long past the course car's top speed.
constexpr double kMaxStraightRunM = 3000.0;

/// The car `vehicle` at full throttle (FullThrottle) from the release until it has covered
/// `length_m` (at most kMaxStraightRunM), on open flat ground. Deterministic; thread-safe.
StraightRun full_throttle_run(const Vehicle& vehicle, double length_m = kMaxStraightRunM);

/// Least time to travel `length_m` from rest for a vehicle of `limits` that can drop `drop_m`:
/// its energy per kilogram W obeys dW/ds <= a + q sqrt(2 W) from W(0) = g drop (a the drive
/// acceleration, q the speed work; gravity counted by the deepest drop), so its speed is at
/// most min(max speed, sqrt(2 W)) after s metres. Less one step of the course's update, by which
/// a step of the physics may lead the continuous motion. Infinite limits give 0.
double least_time_by_energy_s(double length_m, const VehicleLimits& limits, double drop_m);

/// Bounds computed once per world and vehicle and kept for the next races on it (a sweep's, a
/// race command's, a Python session's). A world is known by its geometry's fingerprint (walls,
/// start, goal, ground); a vehicle by its address, so the vehicles given must outlive the
/// cache. Thread-safe: two threads asking for one new bound at once both compute it, and
/// neither waits on the other (a forked child never inherits a wait). Holds at most
/// `max_bounds` bounds, forgetting all when full.
class BoundCache {
 public:
  static constexpr std::size_t kMaxCachedBounds = 4096;
  explicit BoundCache(std::size_t max_bounds = kMaxCachedBounds) : max_bounds_(std::max<std::size_t>(1, max_bounds)) {}
  /// race_bound(world, vehicle), computed at the first call for the pair.
  RaceBound get(const World& world, const Vehicle& vehicle);
  /// Bounds computed so far (not found in the cache).
  std::size_t computed() const;

 private:
  using Key = std::pair<std::uint64_t, const Vehicle*>;
  mutable std::mutex mutex_;
  std::map<Key, RaceBound> bounds_;
  std::size_t max_bounds_;
  std::size_t computed_ = 0;
};

/// The fingerprint BoundCache knows a world by: FNV-1a 64 of what race_bound() reads of it.
std::uint64_t bound_fingerprint(const World& world);

}  // namespace vehsim
