// The course's drone as a Bullet rigid body: a 2.7 m sphere driven by a commanded acceleration
// with the course's acceleration and speed clips, no gravity. Held at constant altitude on flat
// worlds (the course's), free in 3D over a heightfield.
#pragma once

#include "vehsim/core/drone.hpp"

#include <Eigen/Core>

#include <memory>

class btDiscreteDynamicsWorld;
class btRigidBody;
class btSphereShape;
struct btDefaultMotionState;

namespace vehsim {

class BulletDrone {
 public:
  /// Adds the drone to `world` at rest at `position_m` (x, y, z); `hold_altitude` locks y.
  BulletDrone(btDiscreteDynamicsWorld& world, const DroneParams& params, const Eigen::Vector3d& position_m,
              bool hold_altitude = true);
  ~BulletDrone();
  BulletDrone(const BulletDrone&) = delete;
  BulletDrone& operator=(const BulletDrone&) = delete;

  DroneState state() const;
  Eigen::Vector3d position_m() const;
  Eigen::Vector3d velocity_mps() const;
  const btRigidBody* body() const { return body_.get(); }
  double max_accel_mps2() const { return max_accel_mps2_; }

  /// Sets the force for the next physics step so that Bullet's semi-implicit Euler step
  /// reproduces the course's update: v' = clip(v + clip(a) dt), x' = x + v' dt (on the ground
  /// plane while the altitude is held, else in 3D).
  void command(const DroneCommand& command, double dt_s);
  /// The course's collision penalty: halve the acceleration limit and stop.
  void apply_collision_penalty();

 private:
  btDiscreteDynamicsWorld& world_;
  DroneParams params_;
  double max_accel_mps2_;
  bool hold_altitude_;
  std::unique_ptr<btSphereShape> shape_;
  std::unique_ptr<btDefaultMotionState> motion_;
  std::unique_ptr<btRigidBody> body_;
};

}  // namespace vehsim
