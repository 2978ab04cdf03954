#include "vehsim/core/car.hpp"
#include "vehsim/core/drone.hpp"
#include "vehsim/core/rules.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vehsim {

// The squared norm of a finite vector over about 1e154 overflows: its norm is then taken without
// squaring (stableNorm), so that every finite input clips to `limit`. Other inputs take norm(),
// the course's arithmetic, bit for bit.
namespace {

template <class V>
V clipped(const V& v, double limit) {
  double n = v.norm();
  if (std::isinf(n) && v.allFinite()) n = v.stableNorm();
  return n > limit ? V(v * (limit / n)) : v;
}

}  // namespace

GroundPoint clip_norm(const GroundPoint& v, double limit) { return clipped(v, limit); }
Eigen::Vector3d clip_norm_3d(const Eigen::Vector3d& v, double limit) { return clipped(v, limit); }

GroundPoint course_drone_velocity(const GroundPoint& v, const GroundPoint& a, double max_accel, double max_speed,
                                  double dt) {
  return clip_norm(v + clip_norm(a, max_accel) * dt, max_speed);
}

DroneState step_course_drone(const DroneState& s, const GroundPoint& a, double max_accel, double max_speed, double dt) {
  DroneState out;
  out.v_mps = course_drone_velocity(s.v_mps, a, max_accel, max_speed, dt);
  out.p_m = s.p_m + out.v_mps * dt;
  out.y_m = s.y_m;
  return out;
}

DroneState step_course_drone_3d(const DroneState& s, const DroneCommand& c, double max_accel, double max_speed,
                                double dt) {
  const Eigen::Vector3d v(s.v_mps.x(), s.vy_mps, s.v_mps.y());
  const Eigen::Vector3d a(c.accel_mps2.x(), c.accel_y_mps2, c.accel_mps2.y());
  const Eigen::Vector3d v_next = clip_norm_3d(v + clip_norm_3d(a, max_accel) * dt, max_speed);
  DroneState out;
  out.v_mps = {v_next.x(), v_next.z()};
  out.vy_mps = v_next.y();
  out.p_m = s.p_m + out.v_mps * dt;
  out.y_m = s.y_m + out.vy_mps * dt;
  return out;
}

CarShape CarParams::shape() const {
  CarShape s;
  s.wheelbase_m = wheelbase_m();
  s.max_steer_rad = max_steer_rad;
  s.length_m = 2 * chassis_half_m.z();
  s.width_m = 2 * chassis_half_m.x();
  s.rear_axle_to_centre_m = -rear_wheel_z_m;
  s.max_grade = max_grade();
  s.underbody = underbody();
  return s;
}

CarUnderbody CarParams::underbody() const {
  CarUnderbody u;
  u.wheel_across_m = wheel_x_m;
  u.front_wheel_along_m = wheelbase_m();
  u.rear_along_m = -chassis_half_m.z() - rear_wheel_z_m;
  u.front_along_m = chassis_half_m.z() - rear_wheel_z_m;
  u.half_width_m = chassis_half_m.x();
  // The underside's height above the body origin, and a wheel's lowest point below it with its
  // spring carrying a quarter of the weight (the mean of the two axles).
  const double underside_y_m = chassis_centre_y_m - chassis_half_m.y();
  const double sag_m = mass_kg * rules::kGravityMps2 / (4 * spring_n_per_m);
  const double front_low_m = front_wheel_y_m - suspension_rest_m - front_wheel_radius_m + sag_m;
  const double rear_low_m = rear_wheel_y_m - suspension_rest_m - rear_wheel_radius_m + sag_m;
  u.rest_clearance_m = underside_y_m - 0.5 * (front_low_m + rear_low_m);
  u.suspension_travel_m = suspension_travel_m;
  return u;
}

double CarParams::max_grade() const {
  const double grip = tyre_friction;
  const double pull = full_torque_nm / rear_wheel_radius_m / (mass_kg * rules::kGravityMps2);  // sin of the angle
  const double climb = pull >= 1 ? std::numeric_limits<double>::infinity() : pull / std::sqrt(1 - pull * pull);
  const double tip = wheel_x_m / centre_of_mass_height_m();
  return kGradeSafety * std::min({grip, climb, tip});
}

Pose2 CarParams::rear_axle_pose(const Eigen::Vector3d& o, double th) const {
  return {o.x() + rear_wheel_z_m * std::cos(th), o.z() + rear_wheel_z_m * std::sin(th), th};
}

}  // namespace vehsim
