// The built-in racers' tuning, one documented struct per racer. Every scalar is also a parameter
// by name (Racer::params(); `--set NAME=VALUE`, a sweep's "options", Python's options={...});
// the lists are set in C++ only. The defaults are the values the lap-time baseline was raced with.
#pragma once

#include "vehsim/controllers/car.hpp"
#include "vehsim/core/car.hpp"
#include "vehsim/core/drone.hpp"
#include "vehsim/planners/trajectory.hpp"
#include "vehsim/sim/racer.hpp"

#include <map>
#include <string>
#include <vector>

namespace vehsim {

/// A racer's line on a circuit: the minimum-curvature closed line, `margin_m` beyond the
/// vehicle's footprint from both edges, sampled every `spacing_m`, raced `run_through_m` on past
/// the last finish.
struct CircuitLineParams {
  double margin_m = 1.0;
  double length_weight = 0;  ///< MinCurvatureParams::length_weight
  double spacing_m = 1.0;
  double run_through_m = 50.0;
};

/// One racing line the drone racer tries: the smoothing stiffness (0: the path itself), the
/// share of the acceleration limit its speed profile may use, and the clearance beyond the
/// radius it is smoothed at (negative: the planning margin times smooth_share, verified at
/// verify_share).
struct DroneLineAttempt {
  double stiffness = 0.02;
  double accel_fraction = 0.99;
  double smooth_margin_m = -1;
};

struct DroneRacerParams {
  DroneParams vehicle;                ///< the course drone (physics, not tuning)
  double plan_margin_m = 0.3;         ///< RRT* clearance beyond the radius
  double thin_plan_margin_m = 0.06;   ///< the retry's, for passages too narrow for plan_margin_m
  double smooth_share = 2.0 / 3;      ///< racing lines are smoothed at this share of the margin...
  double verify_share = 1.0 / 3;      ///< ...and must keep this share of it
  double rollout_margin_m = 0.02;     ///< the exact-model rollout keeps this from every wall
  double goal_inset_m = 0.05;         ///< plan a hair inside the finish circle
  double finish_inset_m = 1e-4;       ///< the minimum-time flight ends this far inside it
  double run_through_goal_m = 6.0;    ///< the line goes on past the goal, crossed at speed
  double unsmoothed_spacing_m = 0.5;  ///< resampling of a path raced unsmoothed
  /// Over a heightfield the sphere's bottom keeps ground_margin_m above the highest ground within
  /// its radius plus ground_disc_margin_m (tracking error, the line between points).
  double ground_margin_m = 1.0;
  double ground_disc_margin_m = 0.5;
  /// The minimum-time flight is flown as planned: its margins over the ground are a step's
  /// travel beside (0.3 m at 15 m/s) and 0.1 m below.
  double exact_ground_disc_margin_m = 0.3;
  double exact_ground_margin_m = 0.1;
  /// The fastest clear line's stiffness is tried again this close to the walls (beyond the
  /// radius, verified at half of it, which must stay outside rollout_margin_m).
  double tight_line_margin_m = 0.05;
  std::vector<DroneLineAttempt> lines = {{0.02, 0.99}, {0.05, 0.99}};
  /// Fairing steps of a line on the ground plane (RacingLineParams::iterations over a
  /// heightfield). There the minimum-time flight moves the line freely and the line is only its
  /// first guess, which these steps make clear and smooth enough to start from.
  int flat_fairing_iterations = 50;
  /// When no line flies clear: the planner's own path, slower, with its full clearance.
  std::vector<DroneLineAttempt> fallbacks = {{0.02, 0.8}, {0.0, 0.8}, {0.0, 0.5}};
  /// Over a heightfield: clearances beyond the radius each clear line is reshaped for time at,
  /// tightest first.
  std::vector<double> reshape_margins_m = {0.2, 0.4};
  /// The reshaping's passes: bumps every 4 m (16 m wide) from 1 m moves, then every 2 m (8 m
  /// wide) from 0.25 m moves, each down to 2 cm moves or 6000 trial timings.
  std::vector<MinimumTimeParams> reshape_passes = {{4.0, 8.0, 1.0, 0.02, 6000, 100'000'000},
                                                   {2.0, 4.0, 0.25, 0.02, 6000, 100'000'000}};
  /// On a circuit: the line, and the shares of the acceleration limit its profile is flown at in
  /// Bullet, highest first, until a flight finishes the laps without touching a barrier.
  CircuitLineParams circuit{};
  std::vector<double> circuit_accel_shares = {0.97, 0.93, 0.88, 0.8, 0.7, 0.55, 0.4};
};

/// How the car racer smooths a route's stretch before driving it.
enum class CarSmoothing { kNone, kRearAxle, kBodyCentre };
struct CarLineChoice {
  CarSmoothing how = CarSmoothing::kBodyCentre;
  double margin_m = 0.3;
};

struct CarRacerParams {
  CarParams vehicle;          ///< the course car (physics, not tuning)
  double goal_inset_m = 0.1;  ///< plan a little inside the finish circle
  /// Speed-profile limits forward: Bullet's raycast car with the course's steer helper holds
  /// 30-39 m/s^2 laterally above 20 m/s and pulls about 6 m/s^2 from rest; the profile brakes
  /// gently, as the tracker follows an early, long braking far better than a late one.
  MotionLimits forward_limits{40.0, 38.0, 6.5, 8.0};
  MotionLimits reverse_limits{4.0, 6.0, 2.0, 3.0};
  /// The speed scales the verifying drives fall through, fastest first, until one drives clean.
  std::vector<double> speed_scales = {1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4};
  /// A line whose verifying drive touches a wall is driven again with its speeds from
  /// slow_back_m behind the body to slow_ahead_m ahead capped at slow_share of the reference's:
  /// at most slow_down_drives times a scale, and slowed_drives_per_route a route.
  int slow_down_drives = 3;
  int slowed_drives_per_route = 6;
  double slow_back_m = 10.0;
  double slow_ahead_m = 5.0;
  double slow_share = 0.9;
  /// The profile reads the ground along the line over +- this: grades and crests on the scale of
  /// the car, not the ripple its suspension absorbs.
  double profile_baseline_m = 5.0;
  /// Over a heightfield the speed where the underside is close to the ground is held to what the
  /// suspension absorbs: a bump at rough_speed_mps is taken to use the whole travel, slower in
  /// proportion, and the underside keeps rough_keep_m above the ground at the rest clearance less
  /// that compression (chassis_fit).
  double rough_speed_mps = 15.0;
  double rough_keep_m = 0.05;
  /// A verifying drive not finished this long after its reference's duration (times the factor,
  /// plus the slack) has failed and is stopped there.
  double verify_overrun_factor = 1.5;
  double verify_overrun_s = 5.0;
  double creep_mps = 0.5;  ///< speeds below this count as this for a reference's duration
  /// Lines are faired coarse to fine: the long bends settle at 4 m spacing.
  RacingLineParams line_fairing{.coarse_iterations = 300, .coarse_spacing_m = 4.0};
  /// The last fairing step projects back only to the margin less this share of it (a full
  /// projection leaves kinks at a wall's corners, and the profile slows for each).
  double last_step_give_share = 0.25;
  /// Where a smoothed line's chord to its point start_look_m along points more than
  /// start_slack_rad off the start heading, the search's own start turn is kept.
  double start_look_m = 10.0;
  double start_slack_rad = 0.4;
  /// The lines each route is driven on, in turn.
  std::vector<CarLineChoice> line_choices = {{CarSmoothing::kBodyCentre, 0.3},
                                             {CarSmoothing::kRearAxle, 0.3},
                                             {CarSmoothing::kRearAxle, 1.0},
                                             {CarSmoothing::kNone, 0.0}};
  CarTrackingParams tracking;  ///< the pure-pursuit and speed controller that drives the lines
  /// On a circuit: the line, driven at the speed scales above (the margin from the car's sides),
  /// with a profile of its own. Its top speed is above the car's (67.06 m/s), so that the
  /// tracker holds full throttle along a straight; it corners and brakes harder than on the
  /// course terrains, whose passages are narrower (its lateral limit is a target the tracker
  /// falls short of in a corner, and every drive is verified clean). Tuned on the TUM database's
  /// 25 tracks (bench/CIRCUITS.md).
  CircuitLineParams circuit{};
  MotionLimits circuit_limits{70.0, 50.0, 5.0, 9.0};
};

/// The scalars of each struct by name, with their defaults, ranges and help.
std::vector<OptionSpec> drone_racer_param_specs();
std::vector<OptionSpec> car_racer_param_specs();

/// `base` with the named values of `params` set (checked by the specs already, see
/// check_racer_params()). @throws InputError("race options", "racer_params.NAME") for an unknown
/// name or a value the other parameters rule out.
DroneRacerParams with_params(DroneRacerParams base, const std::map<std::string, double>& params);
CarRacerParams with_params(CarRacerParams base, const std::map<std::string, double>& params);

}  // namespace vehsim
