// A race's outcome as plain data: what the step loop records, the outputs write and the
// renderer draws. Nothing here knows the physics engine.
#pragma once

#include "vehsim/core/control.hpp"
#include "vehsim/core/geometry.hpp"
#include "vehsim/core/record.hpp"
#include "vehsim/core/trajectory.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vehsim {

/// Where a finished race's time went, seconds; the three add up to its race time.
struct TimeSplit {
  /// The timed trajectory the racer planned (its duration); none when it planned none.
  std::optional<double> plan_s;
  /// What the tracking lost against the plan (negative: gained): the rest of the race time.
  double tracking_s = 0;
  /// What the collisions cost under the penalty: the race time less that of the same plan raced
  /// without the penalty; 0 without collisions or without the penalty.
  double collisions_s = 0;
};

/// A race's outcome. Frames and units as in vehsim/core/geometry.hpp.
struct RaceResult {
  std::string world;  ///< the world's short name
  std::string racer;  ///< the racer's registered name ("drone", "car", or a user's)
  VehicleKind vehicle = VehicleKind::kDrone;
  std::uint64_t seed = 0;
  bool finished = false;
  double race_time_s = 0;      ///< release to goal, or the give-up time
  double planning_time_s = 0;  ///< wall clock, before the release
  int collisions = 0;          ///< new contacts of the vehicle's body with a wall or the ground
  std::string retired;         ///< why the vehicle left the race early ("rolled over"), else empty
  double path_length_m = 0;    ///< planned path up to where it enters the goal region
  double max_speed_mps = 0;
  double max_accel_mps2 = 0;
  /// Total ascent of the measured position, rises under 0.1 m ignored (suspension travel).
  double climb_m = 0;
  /// Smallest clearance of the body above the ground over the race (VehicleBody::ground_clearance_m).
  double min_ground_clearance_m = 0;
  Path2 planned_path;             ///< planner output
  Path2 racing_line;              ///< the curve the vehicle was meant to follow
  TimedTrajectory trajectory;     ///< timed reference
  std::vector<StepRecord> steps;  ///< the release (t = 0) and every physics step after it
  std::vector<Eigen::Vector3d> collision_points_m;
  std::vector<Metric> metrics;  ///< the vehicle's own figures, e.g. a car's "reversing_s"
  /// A circuit's laps asked (0: a race from a start to a goal), and the time of each lap driven,
  /// the first from the standing start, the others flying; they add up to race_time_s once
  /// finished.
  int laps = 0;
  std::vector<double> lap_times_s;
  std::string trajectory_hash;  ///< FNV-1a 64 of every recorded number, 16 hex digits
  /// A certified lower bound on any racer's time for this vehicle in this world (none where vehsim
  /// computes none), vehsim/sim/bound.hpp.
  std::optional<double> lower_bound_s;
  /// Where the time went, for a finished race of a racer's plan (none for one stepped by hand).
  std::optional<TimeSplit> time_split;
  /// race_time_s / lower_bound_s for a finished race with a bound, else none.
  std::optional<double> gap() const {
    if (!finished || !lower_bound_s || !(*lower_bound_s > 0)) return std::nullopt;
    return race_time_s / *lower_bound_s;
  }

  /// The fastest lap driven, if any.
  std::optional<double> best_lap_s() const {
    if (lap_times_s.empty()) return std::nullopt;
    double best = lap_times_s[0];
    for (const double t : lap_times_s) best = t < best ? t : best;
    return best;
  }

  /// When the race ended for the vehicle: race_time_s, but for a vehicle that retired the time of
  /// its last recorded step.
  double end_time_s() const { return !finished && !retired.empty() && !steps.empty() ? steps.back().t_s : race_time_s; }
  /// The named metric, if the vehicle has it.
  std::optional<double> metric(std::string_view name) const;
};

}  // namespace vehsim
