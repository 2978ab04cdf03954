// The course's car (Unity Standard Assets CarController and prefab) as a Bullet btRaycastVehicle.
// Parameters and frames: vehsim/core/car.hpp.
#pragma once

#include "vehsim/vehicles/vehicle.hpp"

#include "vehsim/core/car.hpp"

#include <Eigen/Core>

#include <array>
#include <memory>
#include <vector>

class btDiscreteDynamicsWorld;
class btRigidBody;

namespace vehsim {

/// What bounds the car's motion whoever drives it (VehicleLimits): its top-speed cap, plus what one
/// step's forces add before the next cap; its engine at full torque on every wheel's radius; the
/// work its downforce may do net of its linear drag; gravity.
VehicleLimits car_vehicle_limits(const CarParams& params);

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
  void move(const CarCommand& input, double dt_s);

  Eigen::Vector3d origin_m() const;  ///< body origin, the race's position of the car
  Eigen::Vector3d velocity_mps() const;
  double heading_rad() const;        ///< of the body's forward axis on the ground plane
  double forward_speed_mps() const;  ///< signed, along the heading
  Pose2 rear_axle_pose() const;
  bool all_wheels_grounded() const;
  /// The body's up axis in the world frame (y > 0 while the car is upright).
  Eigen::Vector3d up_axis() const;
  /// Points on the chassis box's underside (a 3 x 5 grid over its width and length), world frame.
  std::vector<Eigen::Vector3d> underside_points_m() const;
  /// Wheel spin rates over the last step, rad/s, > 0 rolling forward: FL, FR, RL, RR.
  std::array<double, 4> wheel_speeds_radps(double dt_s) const;
  /// The steering of the last move(), in the course's range and sign.
  double steering() const { return steering_; }
  const btRigidBody* body() const;
  const CarParams& params() const { return params_; }
  double current_torque_nm() const { return torque_nm_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  CarParams params_;
  double torque_nm_;
  double old_yaw_rad_ = 0;
  double steering_ = 0;
};

}  // namespace vehsim
