#include "vehsim/controllers/drone.hpp"

namespace vehsim {

GroundPoint clip_norm(const GroundPoint& v, double limit) {
  const double n = v.norm();
  return n > limit ? GroundPoint(v * (limit / n)) : v;
}

GroundPoint course_drone_velocity(const GroundPoint& v, const GroundPoint& a, double max_accel, double max_speed,
                                  double dt) {
  return clip_norm(v + clip_norm(a, max_accel) * dt, max_speed);
}

DroneState step_course_drone(const DroneState& s, const GroundPoint& a, double max_accel, double max_speed, double dt) {
  DroneState out;
  out.v_mps = course_drone_velocity(s.v_mps, a, max_accel, max_speed, dt);
  out.p_m = s.p_m + out.v_mps * dt;
  return out;
}

DroneTrackingController::DroneTrackingController(const TimedTrajectory* trajectory, double max_accel_mps2, Gains gains)
    : traj_(trajectory), max_accel_mps2_(max_accel_mps2) {
  for (Pid& p : axis_) p = Pid(PidGains{gains.kp, 0.0, gains.kd});
}

GroundPoint DroneTrackingController::command(double t_s, const DroneState& s, double dt_s) {
  const TrajectorySample ref = traj_->sample(t_s);
  GroundPoint a = ref.a_mps2;
  for (int k = 0; k < 2; ++k) a[k] += axis_[k].update(ref.p_m[k] - s.p_m[k], ref.v_mps[k] - s.v_mps[k], dt_s);
  return clip_norm(a, max_accel_mps2_);
}

}  // namespace vehsim
