// Race runner: plan before the release (timed separately), then fly or drive the plan in Bullet
// at the fixed step until the goal tolerance is reached or the race is given up.
#pragma once

#include "vehsim/controllers/car.hpp"
#include "vehsim/controllers/drone.hpp"
#include "vehsim/planners/hybrid_a_star.hpp"
#include "vehsim/planners/rrt_star.hpp"
#include "vehsim/planners/trajectory.hpp"
#include "vehsim/worlds/world.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace vehsim {

struct RaceOptions {
  std::uint64_t seed = 1;
  bool collision_penalty = true;                  ///< the course's: each collision halves the acceleration limit
  double give_up_s = 150.0;                       ///< counted as did-not-finish
  long planner_iterations = 60000;                ///< deterministic budget (hard cap)
  long planner_iterations_after_solution = 3000;  ///< stop this long after the first solution
  double planner_time_s = 0.0;                    ///< optional wall-clock cap (breaks bit-identical replays)
};

/// One physics step of the race as recorded; the frame is the course's (y up), metres.
struct StepRecord {
  double t_s = 0;
  Eigen::Vector3d p_m{0, 0, 0}, v_mps{0, 0, 0}, a_mps2{0, 0, 0};
  int collisions = 0;  ///< collisions so far
};

struct RaceResult {
  std::string world, vehicle;
  std::uint64_t seed = 0;
  bool finished = false;
  double race_time_s = 0;      ///< release to goal, or the give-up time
  double planning_time_s = 0;  ///< wall clock, before the release
  int collisions = 0;
  double path_length_m = 0;  ///< planned path up to where it enters the goal region
  double max_speed_mps = 0;
  double max_accel_mps2 = 0;
  Path2 planned_path;          ///< planner output (shortest-path estimate)
  Path2 racing_line;           ///< smoothed curve the trajectory follows
  TimedTrajectory trajectory;  ///< timed reference
  std::vector<StepRecord> steps;
  std::vector<Eigen::Vector3d> collision_points_m;
  double min_turn_radius_m = 0;  ///< car: tightest turn driven (course change over 0.2 s at > 2 m/s)
  double reversing_s = 0;        ///< car: time spent driving backward
  std::string trajectory_hash;   ///< FNV-1a 64 of every recorded number, hex
};

/// The drone's plan: geometric path, racing line and timed trajectory, checked by a rollout of
/// the course's exact drone model under the tracking controller.
struct DronePlan {
  PlannerResult search;
  Path2 racing_line;
  TimedTrajectory trajectory;
  double predicted_time_s = 0;
  bool rollout_clear = false;
  double planning_time_s = 0;
};

/// Ground-plane radius of the goal region for a vehicle flying or driving at `altitude_m`.
double goal_radius_in_plane_m(const World& world, double altitude_m);

/// Rejects a race that cannot be run: start overlapping a wall, goal region unreachable.
/// Throws InputError naming the world's file and the field.
void check_race_input(const World& world, double radius_m, double altitude_m, const char* vehicle);

DronePlan plan_drone(const World& world, const DroneParams& drone, const RaceOptions& options);
/// Checks the input, plans and flies. Throws InputError when the race cannot be run.
RaceResult run_drone_race(const World& world, const RaceOptions& options, const DroneParams& drone = {});
/// Flies a plan in Bullet from the release to the finish or the give-up time.
RaceResult fly_drone(const World& world, const DronePlan& plan, const RaceOptions& options,
                     const DroneParams& drone = {});

/// The car's plan: Hybrid A* path, smoothed forward segments, speed profile, and the speed
/// scale at which a simulated run of it stayed clear of every wall.
struct CarPlan {
  HybridAStarResult search;
  std::vector<CarReference> reference;
  double speed_scale = 1.0;
  bool verified = false;
  double planning_time_s = 0;
};

CarPlan plan_car(const World& world, const RaceOptions& options);
/// Drives a plan in Bullet from the release to the finish or the give-up time.
RaceResult drive_car(const World& world, const CarPlan& plan, const RaceOptions& options);
/// Checks the input, plans and drives. Throws InputError when the race cannot be run.
RaceResult run_car_race(const World& world, const RaceOptions& options);

/// Appends physics step k (position, velocity, the velocity before the step) to `r`, updates
/// its maxima, and marks it finished when the 3D goal tolerance is reached; returns that.
bool record_step(RaceResult& r, const World& world, long k, const Eigen::Vector3d& p_m, const Eigen::Vector3d& v_mps,
                 const Eigen::Vector3d& v_before_mps);

/// FNV-1a 64-bit hash of the recorded steps, as 16 hex digits.
std::string hash_steps(const std::vector<StepRecord>& steps);

}  // namespace vehsim
