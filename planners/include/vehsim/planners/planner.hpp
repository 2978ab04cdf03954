// The path-planner interface (after OMPL's Planner::solve and nav2's GlobalPlanner): a world, a
// start, a goal region and a budget in; a path and a typed status out.
#pragma once

#include "vehsim/core/car.hpp"
#include "vehsim/core/planning.hpp"
#include "vehsim/planners/hybrid_a_star.hpp"
#include "vehsim/planners/rrt_star.hpp"
#include "vehsim/worlds/world.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace vehsim {

struct PathRequest {
  const World* world = nullptr;  ///< must outlive the call
  Pose2 start;                   ///< disc planners ignore the heading
  GoalDisc goal;
  Termination budget;
  std::uint64_t seed = 1;  ///< for sampling planners; the same seed and budget give the same path
};

struct PlannedPath {
  PlannerStatus status = PlannerStatus::kBudgetSpent;
  /// Start first. Disc planners give the direction of travel as heading; car planners the rear
  /// axle's pose.
  std::vector<Pose2> poses;
  std::vector<int> directions;  ///< +1 forward, -1 reverse, one per pose
  double length_m = 0;          ///< up to where the path enters the goal region
  long iterations = 0;          ///< iterations or expansions spent
  double solve_time_s = 0;
  Path2 points() const;  ///< the poses' positions
};

/// A path planner for one vehicle footprint. solve() is const and may be called from several
/// threads at once; a planner keeps no state between calls.
class PathPlanner {
 public:
  virtual ~PathPlanner() = default;
  virtual std::string name() const = 0;
  virtual PlannedPath solve(const PathRequest& request) const = 0;
};

/// Informed RRT* for a disc of `radius_m + margin_m`. A start closer to a wall than that is
/// first moved straight away from the wall until it has the clearance; the path then begins at
/// the real start.
std::unique_ptr<PathPlanner> make_rrt_star_planner(double radius_m, double margin_m, RrtStarParams params = {});
/// Hybrid A* for the car's rectangle; the goal disc is for the body centre.
std::unique_ptr<PathPlanner> make_hybrid_a_star_planner(const CarShape& car, HybridAStarParams params = {});

}  // namespace vehsim
