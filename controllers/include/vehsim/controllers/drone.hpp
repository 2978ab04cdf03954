// Trajectory tracking for the course's drone.
#pragma once

#include "vehsim/controllers/pid.hpp"
#include "vehsim/core/control.hpp"
#include "vehsim/core/drone.hpp"
#include "vehsim/core/trajectory.hpp"

namespace vehsim {

/// Follows a timed trajectory: a = clip(a_ref(t) + kp (p_ref(t) - p) + kd (v_ref(t) - v), a_max),
/// one PD per axis, accelerations in m/s^2: on the ground plane, and along y as well when the
/// trajectory is vertical() (then the clip acts on the 3D vector). The trajectory is not owned
/// and must outlive the controller. One controller per race; not thread-safe.
class DroneTrackingController final : public Controller {
 public:
  struct Gains {
    double kp = 16.0;  ///< 1/s^2: critically damped at 4 rad/s with kd = 8
    double kd = 8.0;   ///< 1/s
  };
  DroneTrackingController(const TimedTrajectory* trajectory, double max_accel_mps2, Gains gains);
  DroneTrackingController(const TimedTrajectory* trajectory, double max_accel_mps2)
      : DroneTrackingController(trajectory, max_accel_mps2, Gains{}) {}
  /// Desired acceleration at time t_s for the measured state.
  DroneCommand accel(double t_s, const DroneState& s, double dt_s);
  /// accel() at the observation's time and state.
  Command command(const Observation& observation) override;

 private:
  const TimedTrajectory* traj_;
  double max_accel_mps2_;
  Pid axis_[2];
  Pid vertical_;
};

}  // namespace vehsim
