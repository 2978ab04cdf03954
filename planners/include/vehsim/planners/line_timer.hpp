// The time to a goal along a line under the speed law of time_parameterize(), kept current while
// an optimiser moves the line's points a few at a time.
#pragma once

#include "vehsim/core/planning.hpp"
#include "vehsim/planners/trajectory.hpp"

#include <memory>
#include <span>

namespace vehsim {

/// Times a line from rest under `limits` (the profile of time_parameterize(line, limits)) to the
/// disc `goal`, and retimes it when points move: a move recomputes the curvature next to the moved
/// points, the forward (traction) pass until it meets its previous speeds again and the backward
/// (braking) pass likewise, not the whole line.
///
/// time_to_goal_s() is time_to_goal_s(time_parameterize(line, limits), goal) up to rounding (the
/// segment times are summed in fixed blocks rather than one after another), and a function of the
/// current points only, whatever moves led there. Not thread-safe; copyable.
class LineTimer {
 public:
  LineTimer(Path2 line, const MotionLimits& limits, const GoalDisc& goal);
  LineTimer(const LineTimer&);
  LineTimer& operator=(const LineTimer&);
  ~LineTimer();

  const Path2& line() const;
  double time_to_goal_s() const;
  /// Sets points first, first + 1, ... to `points` and retimes; returns how many point speeds were
  /// recomputed (a measure of the work, for budgets).
  /// @throws std::out_of_range when the points run past the end of the line.
  std::size_t move(std::size_t first, std::span<const GroundPoint> points);
  /// Puts the line and its timing back exactly as they were before the last move (once per move;
  /// a copy of a timer has nothing to undo).
  /// @throws std::logic_error when there is no move to undo.
  void undo();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace vehsim
