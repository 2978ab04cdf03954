// What a planner is asked to solve, and what it answers. Planners never see the map directly:
// they get a validity checker (WallClearance, for a disc footprint), a start and a goal region.
#pragma once

#include "vehsim/core/planning.hpp"
#include "vehsim/worlds/clearance.hpp"

#include <string>
#include <vector>

namespace vehsim {

struct DiscPlanningProblem {
  const WallClearance* clearance = nullptr;  ///< validity of states and motions
  GroundPoint start_m;
  GoalDisc goal;
  Box2 sample_bounds;  ///< where states are drawn from
  /// Optional: a collision-free path from the start into the goal region (an any-angle raster
  /// search's, say). Its points, spaced at most one edge apart, join the tree as a chain before
  /// the first sample, so the search starts with a solution of its length and refines it.
  Path2 guide;
};

struct PlannerResult {
  PlannerStatus status = PlannerStatus::kBudgetSpent;
  Path2 path;
  double path_length_m = 0.0;
  long iterations = 0;
  long tree_size = 0;
  double first_solution_s = -1.0;  ///< wall-clock time to the first solution, -1 if none
  double solve_time_s = 0.0;
};

}  // namespace vehsim
