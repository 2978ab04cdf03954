// Timed trajectories on the ground plane: what planners hand to controllers.
#pragma once

#include "vehsim/core/geometry.hpp"

#include <vector>

namespace vehsim {

/// State of a timed reference at t_s: position (m), velocity (m/s), acceleration (m/s^2).
struct TrajectorySample {
  double t_s = 0;
  GroundPoint p_m{0, 0}, v_mps{0, 0}, a_mps2{0, 0};
};

/// Time-parameterised curve; between knots the position moves along the straight segment with
/// constant tangential acceleration (exact for s(t)), while velocity and acceleration are
/// interpolated linearly in the arc-length fraction. Immutable once built: safe to sample from several threads.
class TimedTrajectory {
 public:
  TimedTrajectory() = default;
  explicit TimedTrajectory(std::vector<TrajectorySample> knots) : knots_(std::move(knots)) {}
  const std::vector<TrajectorySample>& knots() const { return knots_; }
  double duration_s() const { return knots_.empty() ? 0.0 : knots_.back().t_s; }
  bool empty() const { return knots_.empty(); }
  /// State at time t; before 0 the first knot, after the end it coasts at the final velocity.
  TrajectorySample sample(double t_s) const;

 private:
  std::vector<TrajectorySample> knots_;
};

}  // namespace vehsim
