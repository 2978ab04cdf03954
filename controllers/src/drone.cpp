#include "vehsim/controllers/drone.hpp"

namespace vehsim {

DroneTrackingController::DroneTrackingController(const TimedTrajectory* trajectory, double max_accel_mps2, Gains gains)
    : traj_(trajectory), max_accel_mps2_(max_accel_mps2), vertical_(PidGains{gains.kp, 0.0, gains.kd}) {
  for (Pid& p : axis_) p = Pid(PidGains{gains.kp, 0.0, gains.kd});
}

DroneCommand DroneTrackingController::accel(double t_s, const DroneState& s, double dt_s) {
  const TrajectorySample ref = traj_->sample(t_s);
  GroundPoint a = ref.a_mps2;
  for (int k = 0; k < 2; ++k) a[k] += axis_[k].update(ref.p_m[k] - s.p_m[k], ref.v_mps[k] - s.v_mps[k], dt_s);
  if (!traj_->vertical()) return DroneCommand{clip_norm(a, max_accel_mps2_)};
  const double ay = ref.ay_mps2 + vertical_.update(ref.y_m - s.y_m, ref.vy_mps - s.vy_mps, dt_s);
  const Eigen::Vector3d a3 = clip_norm_3d({a.x(), ay, a.y()}, max_accel_mps2_);
  return DroneCommand{{a3.x(), a3.z()}, a3.y()};
}

Command DroneTrackingController::command(const Observation& o) {
  const DroneState s{{o.position_m.x(), o.position_m.z()},
                     {o.velocity_mps.x(), o.velocity_mps.z()},
                     o.position_m.y(),
                     o.velocity_mps.y()};
  return accel(o.time_s, s, o.dt_s);
}

}  // namespace vehsim
