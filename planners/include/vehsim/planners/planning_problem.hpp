// What a planner is asked to solve, and what it answers. Planners never see the map directly:
// they get a validity checker (WallClearance, for a disc footprint), a start and a goal region.
#pragma once

#include "vehsim/worlds/clearance.hpp"

#include <string>
#include <vector>

namespace vehsim {

/// Goal region: a disc on the ground plane (any heading).
struct GoalDisc {
  GroundPoint centre_m;
  double radius_m = 10.0;
  bool contains(const GroundPoint& p) const { return (p - centre_m).squaredNorm() <= radius_m * radius_m; }
};

struct DiscPlanningProblem {
  const WallClearance* clearance = nullptr;  ///< validity of states and motions
  GroundPoint start_m;
  GoalDisc goal;
  Box2 sample_bounds;  ///< where states are drawn from
};

/// When a planner stops. Iterations keep runs deterministic; a time limit caps wall-clock time.
struct Termination {
  long max_iterations = 0;  ///< 0 = no iteration limit
  double max_time_s = 0.0;  ///< 0 = no time limit
  /// Stop this many iterations after the first solution (0 = use the whole budget). Keeps the
  /// budget deterministic yet short on easy problems and long enough on hard ones.
  long iterations_after_solution = 0;
};

enum class PlannerStatus {
  kExactSolution,  ///< path from start into the goal region
  kInvalidStart,   ///< start state is not free
  kInvalidGoal,    ///< no free state in the goal region
  kBudgetSpent,    ///< termination reached without any solution
};

const char* to_string(PlannerStatus s);

/// Polyline on the ground plane, start first, last point where it enters the goal region.
using Path2 = std::vector<GroundPoint>;

double path_length_m(const Path2& path);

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
