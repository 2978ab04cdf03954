#include "vehsim/core/planning.hpp"

#include <algorithm>
#include <cmath>

namespace vehsim {

double entry_fraction(const GroundPoint& q, const GroundPoint& n, const GoalDisc& goal) {
  const GroundPoint d = n - q, f = q - goal.centre_m;
  const double a = d.squaredNorm(), b = 2 * f.dot(d), c = f.squaredNorm() - goal.radius_m * goal.radius_m;
  if (c <= 0 || a == 0) return 0.0;
  const double disc = std::max(0.0, b * b - 4 * a * c);
  return std::clamp((-b - std::sqrt(disc)) / (2 * a), 0.0, 1.0);
}

const char* to_string(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::kExactSolution: return "exact solution";
    case PlannerStatus::kInvalidStart: return "start state is in collision";
    case PlannerStatus::kInvalidGoal: return "goal region has no free state";
    case PlannerStatus::kBudgetSpent: return "planning budget spent without a solution";
    case PlannerStatus::kNoSolution: return "every reachable state explored without a solution";
    case PlannerStatus::kNotDrivable:
      return "no simulated run of the paths found reaches the goal without touching a wall";
  }
  return "unknown";
}

}  // namespace vehsim
