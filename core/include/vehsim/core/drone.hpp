// The course's drone: parameters, state, command and its exact update law.
#pragma once

#include "vehsim/core/geometry.hpp"

namespace vehsim {

/// The course's drone (DroneController and prefab).
struct DroneParams {
  double max_accel_mps2 = 15.0;  ///< norm limit of the commanded acceleration
  double max_speed_mps = 15.0;   ///< norm limit of the velocity
  double radius_m = 2.7;         ///< sphere collider, 0.9 at scale 3
};

/// The drone's state: on the ground plane, and its altitude. On flat worlds it flies at its
/// release altitude (y and vy stay put); on heightfield worlds in 3D.
struct DroneState {
  GroundPoint p_m{0, 0};
  GroundPoint v_mps{0, 0};
  double y_m = 0;  ///< altitude of the centre, world frame
  double vy_mps = 0;
};

/// What a drone controller asks for: the desired acceleration, m/s^2, world frame. The vehicle
/// clips its norm to the current limit, then the speed to max_speed_mps, both on the 3D vectors.
struct DroneCommand {
  GroundPoint accel_mps2{0, 0};  ///< on the ground plane (x, z)
  /// Along y (up). Flown on heightfield worlds; on flat worlds the altitude is held and this is
  /// ignored (it takes no part in the clip either).
  double accel_y_mps2 = 0;
};

/// v scaled down to norm `limit` when longer (the course's clip).
GroundPoint clip_norm(const GroundPoint& v, double limit);
Eigen::Vector3d clip_norm_3d(const Eigen::Vector3d& v, double limit);

/// The velocity the course's update gives after one step: clip(v + clip(a, a_max) dt, v_max).
GroundPoint course_drone_velocity(const GroundPoint& v_mps, const GroundPoint& accel_cmd_mps2, double max_accel_mps2,
                                  double max_speed_mps, double dt_s);

/// One step of the course's exact drone update on the ground plane (altitude held): v += a dt,
/// clip |v|, x += v dt.
DroneState step_course_drone(const DroneState& s, const GroundPoint& accel_cmd_mps2, double max_accel_mps2,
                             double max_speed_mps, double dt_s);
/// The same update in 3D (heightfield worlds): the clips act on the 3D acceleration and velocity.
DroneState step_course_drone_3d(const DroneState& s, const DroneCommand& command, double max_accel_mps2,
                                double max_speed_mps, double dt_s);

}  // namespace vehsim
