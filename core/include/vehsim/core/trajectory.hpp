// Timed trajectories on the ground plane: what planners hand to controllers.
#pragma once

#include "vehsim/core/geometry.hpp"

#include <vector>

namespace vehsim {

/// State of a timed reference at t_s: position (m), velocity (m/s), acceleration (m/s^2).
struct TrajectorySample {
  double t_s = 0;
  GroundPoint p_m{0, 0}, v_mps{0, 0}, a_mps2{0, 0};
  /// Altitude channel (y up), for flight in 3D: set only on a trajectory that is vertical().
  double y_m = 0, vy_mps = 0, ay_mps2 = 0;
};

/// Time-parameterised curve; between knots the position moves along the straight segment with
/// constant tangential acceleration (exact for s(t)), while velocity and acceleration are
/// interpolated linearly in the arc-length fraction. A vertical() trajectory also carries an
/// altitude, interpolated at the same fraction. Immutable once built: safe to sample from several threads.
class TimedTrajectory {
 public:
  TimedTrajectory() = default;
  explicit TimedTrajectory(std::vector<TrajectorySample> knots, bool vertical = false)
      : knots_(std::move(knots)), vertical_(vertical) {}
  /// The knots' altitude channel is meaningful (a 3D flight); otherwise it is zero.
  bool vertical() const { return vertical_; }
  const std::vector<TrajectorySample>& knots() const { return knots_; }
  double duration_s() const { return knots_.empty() ? 0.0 : knots_.back().t_s; }
  bool empty() const { return knots_.empty(); }
  /// State at time t; before 0 the first knot, after the end it coasts at the final velocity.
  TrajectorySample sample(double t_s) const;

 private:
  std::vector<TrajectorySample> knots_;
  bool vertical_ = false;
};

}  // namespace vehsim
