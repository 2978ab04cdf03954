// What every planner is asked and answers: goal regions, budgets, typed outcomes.
#pragma once

#include "vehsim/core/geometry.hpp"

namespace vehsim {

/// Goal region: a disc on the ground plane (any heading).
struct GoalDisc {
  GroundPoint centre_m{0, 0};
  double radius_m = 10.0;
  bool contains(const GroundPoint& p) const { return (p - centre_m).squaredNorm() <= radius_m * radius_m; }
};

/// Smallest t in [0, 1] where segment q + t (n - q) meets the goal circle, from outside (0 when q
/// is inside).
double entry_fraction(const GroundPoint& q, const GroundPoint& n, const GoalDisc& goal);

/// When a planner stops. Iterations keep runs deterministic; a time limit caps wall-clock time.
struct Termination {
  long max_iterations = 0;  ///< 0 = no iteration limit
  double max_time_s = 0.0;  ///< 0 = no time limit (a time limit breaks bit-identical replays)
  /// Stop this many iterations after the first solution (0 = use the whole budget). Keeps the
  /// budget deterministic yet short on easy problems and long enough on hard ones.
  long iterations_after_solution = 0;
};

/// Why a planner stopped (nav2's typed failures: StartOccupied, GoalOccupied, PlannerTimedOut).
enum class PlannerStatus {
  kExactSolution,  ///< path from start into the goal region
  kInvalidStart,   ///< start state is not free
  kInvalidGoal,    ///< no free state in the goal region
  kBudgetSpent,    ///< termination reached without any solution
  kNoSolution,     ///< every state the search can reach was explored: none is in the goal region
  kNotDrivable,    ///< paths were found, but no simulated run along them reaches the goal without touching a wall
};

const char* to_string(PlannerStatus s);

}  // namespace vehsim
