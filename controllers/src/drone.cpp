#include "vehsim/controllers/drone.hpp"

namespace vehsim {

DroneTrackingController::DroneTrackingController(const TimedTrajectory* trajectory, double max_accel_mps2, Gains gains)
    : traj_(trajectory), max_accel_mps2_(max_accel_mps2) {
  for (Pid& p : axis_) p = Pid(PidGains{gains.kp, 0.0, gains.kd});
}

GroundPoint DroneTrackingController::accel(double t_s, const DroneState& s, double dt_s) {
  const TrajectorySample ref = traj_->sample(t_s);
  GroundPoint a = ref.a_mps2;
  for (int k = 0; k < 2; ++k) a[k] += axis_[k].update(ref.p_m[k] - s.p_m[k], ref.v_mps[k] - s.v_mps[k], dt_s);
  return clip_norm(a, max_accel_mps2_);
}

Command DroneTrackingController::command(const Observation& o) {
  const DroneState s{{o.position_m.x(), o.position_m.z()}, {o.velocity_mps.x(), o.velocity_mps.z()}};
  return DroneCommand{accel(o.time_s, s, o.dt_s)};
}

}  // namespace vehsim
