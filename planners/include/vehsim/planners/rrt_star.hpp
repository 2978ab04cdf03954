// Informed RRT* (Karaman & Frazzoli 2011; Gammell et al. 2014) for a disc on the ground plane.
#pragma once

#include "vehsim/planners/planning_problem.hpp"

#include <cstdint>
#include <functional>

namespace vehsim {

struct RrtStarParams {
  std::uint64_t seed = 1;
  double max_edge_m = 20.0;  ///< steering range
  double goal_bias = 0.05;   ///< probability of sampling the goal region
  /// k-nearest rewiring, k = ceil(k_rrt * log(n)); k_rrt > e (1 + 1/d) = 4.08 for d = 2.
  double k_rrt = 6.0;
  bool informed = true;  ///< sample the informed set once a solution exists
  bool simplify = true;  ///< shortcut and tighten the solution before returning it
};

class InformedRrtStar {
 public:
  explicit InformedRrtStar(RrtStarParams params = {}) : params_(params) {}
  const RrtStarParams& params() const { return params_; }

  /// Plans from problem.start_m into problem.goal. Deterministic for a given seed and
  /// iteration budget. `on_improve(time_s, cost_m)` is called whenever the best cost drops.
  /// Thread-safe for problems that do not share a WallClearance.
  PlannerResult solve(const DiscPlanningProblem& problem, const Termination& stop,
                      const std::function<void(double, double)>& on_improve = {}) const;

 private:
  RrtStarParams params_;
};

/// The path up to the point where it first enters the goal disc.
Path2 truncate_at_goal(const Path2& path, const GoalDisc& goal);

/// Shortcuts a collision-free polyline and pulls its vertices taut, keeping it free; the last
/// vertex slides onto the goal boundary. Converges to a path close to the shortest one in the
/// same homotopy class.
Path2 shorten_path(const Path2& path, const WallClearance& clearance, const GoalDisc& goal, int passes = 60);

}  // namespace vehsim
