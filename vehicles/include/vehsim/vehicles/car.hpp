// The course's car (Unity Standard Assets CarController and prefab) as a Bullet btRaycastVehicle.
//
// Frames: world is the course's (x–z ground, y up, metres). The car's body frame has x to the
// right, y up, z forward; its origin (the position the race measures) sits near the ground,
// 1.6 m ahead of the rear axle.
#pragma once

#include "vehsim/planners/reeds_shepp.hpp"

#include <Eigen/Core>

#include <array>
#include <memory>

class btDiscreteDynamicsWorld;
class btRigidBody;

namespace vehsim {

struct CarParams {
  double mass_kg = 1000;
  double linear_drag = 0.1, angular_drag = 0.05;
  double full_torque_nm = 2500;    ///< over all four wheels
  double reverse_torque_nm = 500;  ///< per wheel, as the course's controller applies it
  double brake_torque_nm = 20000;  ///< per wheel
  double max_steer_rad = 25.0 * M_PI / 180.0;
  double top_speed_mps = 67.06;  ///< 150 mph
  double downforce_n_per_mps = 100;
  double steer_helper = 0.644;    ///< share of each yaw change turned into the velocity
  double traction_control = 1.0;  ///< 1: cut torque fully while a driven wheel slips
  double front_wheel_radius_m = 0.335, rear_wheel_radius_m = 0.37;
  double wheel_x_m = 1.0, front_wheel_y_m = 0.45, rear_wheel_y_m = 0.5;
  double front_wheel_z_m = 1.27, rear_wheel_z_m = -1.6;
  double suspension_rest_m = 0.3, suspension_travel_m = 0.2;
  double spring_n_per_m = 70000, damper_ns_per_m = 3500;  ///< per wheel
  double tyre_friction = 1.0;                             ///< mu
  double roll_influence = 0.1;      ///< Bullet's: applies side forces this far toward the COM height
  double centre_of_mass_y_m = 0.3;  ///< above the body origin; low so the car does not roll over
  Eigen::Vector3d chassis_half_m{1.0, 0.5, 2.25};
  double chassis_centre_y_m = 0.9;  ///< box centre above the body origin
  double wheelbase_m() const { return front_wheel_z_m - rear_wheel_z_m; }
  double min_turn_radius_m() const;
};

/// The course's Move(steering, accel, footbrake, handbrake), each clipped to its range.
struct CarInput {
  double steering = 0;   ///< [-1, 1], +1 steers left (heading grows)
  double accel = 0;      ///< [0, 1]
  double footbrake = 0;  ///< [0, 1]: brakes while moving forward faster than 5 mph, else reverses
  double handbrake = 0;  ///< [0, 1], rear wheels
};

class BulletCar {
 public:
  /// Adds the car at rest with its body origin at `origin_m`, heading `heading_rad` (0 = +x).
  BulletCar(btDiscreteDynamicsWorld& world, const CarParams& params, const Eigen::Vector3d& origin_m,
            double heading_rad);
  ~BulletCar();
  BulletCar(const BulletCar&) = delete;
  BulletCar& operator=(const BulletCar&) = delete;

  /// The course controller's Move for the next physics step (call once per step, before
  /// stepping): steering, steer helper, drive and brakes, top-speed cap, downforce, traction
  /// control, in the course's order.
  void move(const CarInput& input, double dt_s);

  Eigen::Vector3d origin_m() const;  ///< body origin, the race's position of the car
  Eigen::Vector3d velocity_mps() const;
  double heading_rad() const;        ///< of the body's forward axis on the ground plane
  double forward_speed_mps() const;  ///< signed, along the heading
  Pose2 rear_axle_pose() const;
  bool all_wheels_grounded() const;
  const btRigidBody* body() const;
  const CarParams& params() const { return params_; }
  double current_torque_nm() const { return torque_nm_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  CarParams params_;
  double torque_nm_;
  double old_yaw_rad_ = 0;
};

}  // namespace vehsim
