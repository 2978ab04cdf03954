// The built-in racers "drone" and "car", made through the same Racer interface a plugin
// implements, and registered by the programs with register_builtin_racers().
#pragma once

#include "vehsim/controllers/car.hpp"
#include "vehsim/racers/params.hpp"
#include "vehsim/sim/racer.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace vehsim {

/// Adds "drone" and "car" (default parameters) to `registry`, each unless a racer of that name is
/// there already, so that a second call is harmless. The vehsim command line and the Python
/// module call it on RacerRegistry::global() before loading plugins.
void register_builtin_racers(RacerRegistry& registry = RacerRegistry::global());

/// Informed RRT* path (0.3 m margin, 0.06 m for narrower passages), racing line with soft wall
/// repulsion, friction-circle speed profile at 99% of the limits, each candidate checked by a
/// rollout of the course's exact drone model; PD + feed-forward tracking.
std::shared_ptr<const Racer> make_drone_racer(const DroneRacerParams& params = {});

/// Hybrid A* at two resolutions, smoothed forward stretches, traction-limited speed profile,
/// every candidate driven in Bullet at falling speed scales, the fastest clean run kept; pure
/// pursuit and speed PID.
std::shared_ptr<const Racer> make_car_racer(const CarRacerParams& params = {});

/// The car racer's plan: the RacePlan plus the speed-profiled reference its controller follows.
struct CarRacePlan : RacePlan {
  std::vector<CarReference> reference;
  double speed_scale = 1.0;  ///< of the speed profile that drove clean
  bool verified = false;     ///< a simulated run of it finished without touching a wall
  long expansions = 0;       ///< Hybrid A* expansions of the chosen route
  double reference_s = 0;    ///< the reference's own duration along the line (0: not timed)
  std::optional<double> duration_s() const override {
    if (reference_s > 0) return reference_s;
    return RacePlan::duration_s();
  }
};

/// The car racer's verifying drives on a forward line of the rear axle of one's own, from rest.
/// The line gets the racer's speed profile and is driven in the simulator with its tracker at
/// falling speed scales; each drive that touches a wall is driven again, slowed where it touched,
/// as the racer drives its own lines. The fastest clean drive's plan is returned (`path` and
/// `racing_line` the line, `path_length_m` its whole length, `speed_scale` that drive's).
/// The car is released at the world's start, so the line should begin where its rear axle then
/// is: the start moved rear_wheel_z_m along z (1.6 m toward -z for the course car), facing +z.
/// That is not checked: the tracker steers onto a line that begins elsewhere.
/// Where no drive finishes clean (each touched a wall or the ground, or ran out of time),
/// `verified` is false and the status kNotDrivable, with the failure said. A line of fewer than
/// two points, or with a point not finite, is kNoSolution. Race the plan with race_plan() and
/// make_car_racer(params). Deterministic; safe to call from several threads at once.
CarRacePlan car_racer_line_plan(const World& w, const Path2& rear_line, const RaceOptions& opt = {},
                                const CarRacerParams& params = {});

/// The drone racer's plan: the RacePlan plus its exact-model rollout.
struct DroneRacePlan : RacePlan {
  double predicted_time_s = 0;  ///< race time of the rollout
  bool rollout_clear = false;   ///< the rollout finished and kept its clearance
  /// Wall clock of the path searches (raster guide and RRT*), a part of planning_time_s; the
  /// rest is the racing line: smoothing, reshaping for time, timing and rollouts.
  double search_time_s = 0;
};

}  // namespace vehsim
