#include "vehsim/vehicles/drone.hpp"

#include <btBulletDynamicsCommon.h>

namespace vehsim {

namespace {
constexpr double kDroneMassKg = 1.0;  // the course's drone is a point mass; forces are m * a
}

BulletDrone::BulletDrone(btDiscreteDynamicsWorld& world, const DroneParams& params, const Eigen::Vector3d& p,
                         bool hold_altitude)
    : world_(world), params_(params), max_accel_mps2_(params.max_accel_mps2), hold_altitude_(hold_altitude) {
  shape_ = std::make_unique<btSphereShape>(params.radius_m);
  btTransform start;
  start.setIdentity();  // heading +z
  start.setOrigin(btVector3(p.x(), p.y(), p.z()));
  motion_ = std::make_unique<btDefaultMotionState>(start);
  btRigidBody::btRigidBodyConstructionInfo info(kDroneMassKg, motion_.get(), shape_.get(), btVector3(0, 0, 0));
  info.m_linearDamping = 0;
  info.m_angularDamping = 0;
  info.m_friction = 0;
  info.m_restitution = 0;
  body_ = std::make_unique<btRigidBody>(info);
  body_->setFlags(body_->getFlags() | BT_DISABLE_WORLD_GRAVITY);  // hovers: gravity is compensated
  body_->setGravity(btVector3(0, 0, 0));
  body_->setLinearFactor(btVector3(1, hold_altitude ? 0 : 1, 1));  // altitude held exactly on flat worlds
  body_->setAngularFactor(btVector3(0, 0, 0));                     // a point mass does not spin
  body_->setActivationState(DISABLE_DEACTIVATION);
  world_.addRigidBody(body_.get());
}

BulletDrone::~BulletDrone() { world_.removeRigidBody(body_.get()); }

Eigen::Vector3d BulletDrone::position_m() const {
  const btVector3& o = body_->getCenterOfMassPosition();
  return {o.x(), o.y(), o.z()};
}

Eigen::Vector3d BulletDrone::velocity_mps() const {
  const btVector3& v = body_->getLinearVelocity();
  return {v.x(), v.y(), v.z()};
}

DroneState BulletDrone::state() const {
  const Eigen::Vector3d p = position_m(), v = velocity_mps();
  return {{p.x(), p.z()}, {v.x(), v.z()}, p.y(), v.y()};
}

void BulletDrone::command(const DroneCommand& c, double dt) {
  const DroneState s = state();
  body_->clearForces();
  // The speed clip is folded into the force: Bullet integrates v += F / m dt, then x += v dt.
  if (hold_altitude_) {
    const GroundPoint v_next = course_drone_velocity(s.v_mps, c.accel_mps2, max_accel_mps2_, params_.max_speed_mps, dt);
    const GroundPoint f = kDroneMassKg * (v_next - s.v_mps) / dt;
    body_->applyCentralForce(btVector3(f.x(), 0, f.y()));
    return;
  }
  const DroneState n = step_course_drone_3d(s, c, max_accel_mps2_, params_.max_speed_mps, dt);
  const GroundPoint f = kDroneMassKg * (n.v_mps - s.v_mps) / dt;
  body_->applyCentralForce(btVector3(f.x(), kDroneMassKg * (n.vy_mps - s.vy_mps) / dt, f.y()));
}

void BulletDrone::apply_collision_penalty() {
  max_accel_mps2_ *= 0.5;
  body_->setLinearVelocity(btVector3(0, 0, 0));
}

}  // namespace vehsim
