// Hybrid A* (Dolgov, Thrun, Montemerlo & Diebel 2008) for a car-like vehicle on the ground plane:
// continuous (x, z, heading) states binned on a grid, forward and reverse arcs at full and partial
// steer, a rectangle footprint, and analytic Reeds–Shepp expansions toward the goal region. Over a
// heightfield, ground steeper than the car's max_grade under either axle is closed like a wall, as
// is a pose whose chassis would come down on the ground (worlds/chassis.hpp), and climbing and
// rough ground cost extra.
#pragma once

#include "vehsim/core/car.hpp"
#include "vehsim/planners/planning_problem.hpp"
#include "vehsim/planners/reeds_shepp.hpp"

#include <memory>
#include <vector>

namespace vehsim {

struct HybridAStarParams {
  double xy_resolution_m = 0.5;
  int headings = 72;
  double primitive_length_m = 3.3;  ///< arc length of one expansion (six heading bins at full steer)
  double footprint_margin_m = 0.3;  ///< added on every side of the rectangle
  double reverse_penalty = 2.0;     ///< cost factor on reversing arcs
  double direction_change_penalty_m = 10.0;
  double steer_penalty = 0.05;         ///< cost factor per unit of |steer fraction|
  double steer_change_penalty = 0.05;  ///< cost factor per unit of steer fraction change
  /// Over a heightfield: path-length equivalent of a metre of ascent (about g over the car's
  /// drive acceleration: the time a climb costs at full throttle).
  double climb_cost_per_m = 1.5;
  /// Over a heightfield: the chassis underside keeps this much of its rest clearance above the
  /// ground at every pose (chassis_fit: breakover, approach, departure, bumps), for the model's
  /// error and the suspension's give at a crawl; faster, the speed profile leaves it the rest.
  double min_body_clearance_m = 0.15;
  /// Over a heightfield: path-length equivalent of a metre driven with the underside's whole rest
  /// clearance used up, in proportion to the share used beyond rough_free_share (the ground's
  /// swell that any line meets is free): rough ground is avoided where smooth ground costs less.
  double rough_cost_per_m = 1.5;
  double rough_free_share = 0.4;
  /// f = g + w h. w > 1 trades optimality for far fewer expansions (weighted A*).
  double heuristic_weight = 1.2;
  bool allow_reverse = true;
  long max_expansions = 200000;
};

/// One pose of the result and the direction it is driven in (+1 forward, -1 reverse).
struct CarPathPoint {
  Pose2 pose;
  int direction = 1;
};

struct HybridAStarResult {
  PlannerStatus status = PlannerStatus::kBudgetSpent;
  std::vector<CarPathPoint> path;  ///< rear-axle poses, about 0.25 m apart
  double length_m = 0;
  long expansions = 0;
  double solve_time_s = 0;
  /// When no path was found: the body centre of the explored pose nearest the goal (by the
  /// heuristic), and, over a heightfield, where the underside would come down on the ground on
  /// the first way on from there that did (NaN when none did: walls or grades stopped them).
  GroundPoint nearest_m{NAN, NAN};
  GroundPoint grounded_m{NAN, NAN};
};

/// Plans for one world. What does not depend on the start (footprint checker, goal-distance
/// field) is built once and reused by every solve with the same goal. Not thread-safe: solve()
/// updates those caches; use one planner per thread.
class HybridAStar {
 public:
  HybridAStar(const World& world, const CarShape& car, const HybridAStarParams& params = {});
  ~HybridAStar();

  /// Plans from `start` (rear axle) until the body centre (rear_axle_to_centre_m ahead of the
  /// rear axle, where the race measures the car's position) is inside `goal`.
  HybridAStarResult solve(const Pose2& start, const GoalDisc& goal);

  /// Is the car's footprint (with margin) at this rear-axle pose clear of the walls, the ground
  /// under its axles within its grade limit, and its underside off the ground?
  bool pose_free(const Pose2& p) const;
  /// Body centre of the car at rear-axle pose p.
  GroundPoint centre_of(const Pose2& p) const;
  const CarShape& car() const { return car_; }

 private:
  /// Over a heightfield: is the underside at least min_body_clearance_m off the ground, and no
  /// wheel compressed past its travel?
  bool body_clear(const Pose2& p) const;
  /// A result saying where a start the heuristic's raster cannot join to the goal is stopped:
  /// the reachable cell nearest the goal, and where the underside meets the ground headed on.
  HybridAStarResult stopped_short(const Pose2& start, const GoalDisc& goal) const;

  struct Impl;
  struct Search;
  // The same for a pose whose heading's unit vector (cos, sin) the caller already has.
  bool pose_free(const Pose2& p, const GroundPoint& ahead) const;
  GroundPoint centre_of(const Pose2& p, const GroundPoint& ahead) const;
  CarShape car_;
  HybridAStarParams params_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vehsim
