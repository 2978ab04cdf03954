// The course's drone: a point mass in the ground plane driven by a desired acceleration, and the
// controller that makes it follow a timed trajectory.
#pragma once

#include "vehsim/controllers/pid.hpp"
#include "vehsim/planners/trajectory.hpp"

namespace vehsim {

struct DroneParams {
  double max_accel_mps2 = 15.0;
  double max_speed_mps = 15.0;
  double radius_m = 2.7;  ///< sphere collider, 0.9 at scale 3
};

struct DroneState {
  GroundPoint p_m{0, 0};
  GroundPoint v_mps{0, 0};
};

/// v scaled down to norm `limit` when longer (the course's clip).
GroundPoint clip_norm(const GroundPoint& v, double limit);

/// The velocity the course's update gives after one step: clip(v + clip(a, a_max) dt, v_max).
GroundPoint course_drone_velocity(const GroundPoint& v_mps, const GroundPoint& accel_cmd_mps2, double max_accel_mps2,
                                  double max_speed_mps, double dt_s);

/// One step of the course's exact drone update: v += a dt, clip |v|, x += v dt.
DroneState step_course_drone(const DroneState& s, const GroundPoint& accel_cmd_mps2, double max_accel_mps2,
                             double max_speed_mps, double dt_s);

/// Feed-forward of the planned acceleration plus PD on position and velocity error (one PID per
/// ground axis), clipped to the acceleration limit.
class DroneTrackingController {
 public:
  struct Gains {
    double kp = 16.0;  ///< 1/s^2: critically damped at 4 rad/s with kd = 8
    double kd = 8.0;   ///< 1/s
  };
  DroneTrackingController(const TimedTrajectory* trajectory, double max_accel_mps2, Gains gains);
  DroneTrackingController(const TimedTrajectory* trajectory, double max_accel_mps2)
      : DroneTrackingController(trajectory, max_accel_mps2, Gains{}) {}
  /// Desired acceleration at time t_s for the measured state.
  GroundPoint command(double t_s, const DroneState& s, double dt_s);

 private:
  const TimedTrajectory* traj_;
  double max_accel_mps2_;
  Pid axis_[2];
};

}  // namespace vehsim
