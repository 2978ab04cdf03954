#include "vehsim/core/planning.hpp"

namespace vehsim {

const char* to_string(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::kExactSolution: return "exact solution";
    case PlannerStatus::kInvalidStart: return "start state is in collision";
    case PlannerStatus::kInvalidGoal: return "goal region has no free state";
    case PlannerStatus::kBudgetSpent: return "planning budget spent without a solution";
  }
  return "unknown";
}

}  // namespace vehsim
