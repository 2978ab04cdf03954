#include "vehsim/vehicles/car.hpp"

#include "vehsim/core/rules.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>

namespace vehsim {

namespace {
constexpr double kMphToMps = 0.44704;
constexpr double kHandbrakeImpulse = 1e5;    // the course's handbrake is effectively unbounded
constexpr double kSlipSkid = 0.99;           // Bullet skid info below this: friction saturated
constexpr double kMaxSuspensionForceG = 20;  // largest suspension force, in car weights
// The course's CarController: the steer helper acts only on yaw changes below this per step,
// the footbrake brakes only while rolling forward (velocity within this cone of the heading)
// faster than 5 mph, and traction control moves the torque by this much per wheel and step.
constexpr double kSteerHelperMaxYawRad = 10.0 * M_PI / 180.0;
constexpr double kBrakeAboveSpeedMps = 5 * kMphToMps;
constexpr double kForwardConeRad = 50.0 * M_PI / 180.0;
constexpr double kTractionStepNm = 10;

/// Bullet's btDefaultVehicleRaycaster, less one test: every wheel ray starts inside the car's own
/// chassis box, and a ray from inside a convex shape reports no hit, so the chassis is skipped
/// instead of cast against (about a tenth of a race's time). Same hits, same results.
class WheelRaycaster final : public btVehicleRaycaster {
 public:
  WheelRaycaster(btDynamicsWorld* world, const btCollisionObject* chassis) : world_(world), chassis_(chassis) {}

  void* castRay(const btVector3& from, const btVector3& to, btVehicleRaycasterResult& result) override {
    struct NotChassis : btCollisionWorld::ClosestRayResultCallback {
      NotChassis(const btVector3& a, const btVector3& b, const btCollisionObject* c)
          : ClosestRayResultCallback(a, b), chassis(c) {}
      bool needsCollision(btBroadphaseProxy* proxy) const override {
        return proxy->m_clientObject != chassis && ClosestRayResultCallback::needsCollision(proxy);
      }
      const btCollisionObject* chassis;
    } ray(from, to, chassis_);
    world_->rayTest(from, to, ray);
    if (!ray.hasHit()) return nullptr;
    const btRigidBody* body = btRigidBody::upcast(ray.m_collisionObject);
    if (!body || !body->hasContactResponse()) return nullptr;
    result.m_hitPointInWorld = ray.m_hitPointWorld;
    result.m_hitNormalInWorld = ray.m_hitNormalWorld;
    result.m_hitNormalInWorld.normalize();
    result.m_distFraction = ray.m_closestHitFraction;
    return const_cast<btRigidBody*>(body);
  }

 private:
  btDynamicsWorld* world_;
  const btCollisionObject* chassis_;
};
}  // namespace

struct BulletCar::Impl {
  btDiscreteDynamicsWorld& world;
  btBoxShape box;
  btCompoundShape shape;
  btDefaultMotionState motion;
  std::unique_ptr<btRigidBody> body;
  std::unique_ptr<WheelRaycaster> raycaster;
  std::unique_ptr<btRaycastVehicle> vehicle;
  Impl(btDiscreteDynamicsWorld& w, const btVector3& half) : world(w), box(half) {}
};

BulletCar::BulletCar(btDiscreteDynamicsWorld& world, const CarParams& p, const Eigen::Vector3d& origin, double heading)
    : impl_(std::make_unique<Impl>(world, btVector3(p.chassis_half_m.x(), p.chassis_half_m.y(), p.chassis_half_m.z()))),
      params_(p),
      // The course's controller starts at full torque less the traction-control share (zero at
      // full traction control) and ramps up while the wheels grip.
      torque_nm_(p.full_torque_nm * (1 - p.traction_control)) {
  Impl& m = *impl_;
  // Rigid-body frame = centre of mass, centre_of_mass_y_m above the body origin.
  btTransform box_local;
  box_local.setIdentity();
  box_local.setOrigin(btVector3(0, p.chassis_centre_y_m - p.centre_of_mass_y_m, 0));
  m.shape.addChildShape(box_local, &m.box);
  btVector3 inertia(0, 0, 0);
  m.box.calculateLocalInertia(p.mass_kg, inertia);
  btTransform start;
  start.setIdentity();
  // Body +z (forward) must point along (cos heading, sin heading) on the ground: a rotation about
  // +y by pi/2 - heading.
  start.setRotation(btQuaternion(btVector3(0, 1, 0), M_PI / 2 - heading));
  start.setOrigin(btVector3(origin.x(), origin.y(), origin.z()) +
                  start.getBasis() * btVector3(0, p.centre_of_mass_y_m, 0));
  m.motion.setWorldTransform(start);
  btRigidBody::btRigidBodyConstructionInfo info(p.mass_kg, &m.motion, &m.shape, inertia);
  info.m_linearDamping = p.linear_drag;
  info.m_angularDamping = p.angular_drag;
  m.body = std::make_unique<btRigidBody>(info);
  m.body->setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(m.body.get());

  btRaycastVehicle::btVehicleTuning tuning;
  // Bullet multiplies suspension stiffness and damping by the chassis mass: per-wheel
  // k [N/m] = stiffness * mass, c [N s/m] = damping * mass.
  tuning.m_suspensionStiffness = p.spring_n_per_m / p.mass_kg;
  tuning.m_suspensionCompression = p.damper_ns_per_m / p.mass_kg;
  tuning.m_suspensionDamping = p.damper_ns_per_m / p.mass_kg;
  tuning.m_maxSuspensionTravelCm = p.suspension_travel_m * 100;
  tuning.m_frictionSlip = p.tyre_friction;  // friction impulse <= mu * normal impulse
  tuning.m_maxSuspensionForce = kMaxSuspensionForceG * p.mass_kg * rules::kGravityMps2;
  m.raycaster = std::make_unique<WheelRaycaster>(&world, m.body.get());
  m.vehicle = std::make_unique<btRaycastVehicle>(tuning, m.body.get(), m.raycaster.get());
  m.vehicle->setCoordinateSystem(0, 1, 2);
  const btVector3 down(0, -1, 0), axle(-1, 0, 0);
  const double cy = p.centre_of_mass_y_m;
  struct W {
    double x, y, z, r;
    bool front;
  };
  const W wheels[4] = {{p.wheel_x_m, p.front_wheel_y_m, p.front_wheel_z_m, p.front_wheel_radius_m, true},
                       {-p.wheel_x_m, p.front_wheel_y_m, p.front_wheel_z_m, p.front_wheel_radius_m, true},
                       {p.wheel_x_m, p.rear_wheel_y_m, p.rear_wheel_z_m, p.rear_wheel_radius_m, false},
                       {-p.wheel_x_m, p.rear_wheel_y_m, p.rear_wheel_z_m, p.rear_wheel_radius_m, false}};
  for (const W& w : wheels) {
    btWheelInfo& wi =
        m.vehicle->addWheel(btVector3(w.x, w.y - cy, w.z), down, axle, p.suspension_rest_m, w.r, tuning, w.front);
    wi.m_rollInfluence = p.roll_influence;
  }
  world.addVehicle(m.vehicle.get());
  old_yaw_rad_ = heading;
}

BulletCar::~BulletCar() {
  impl_->world.removeVehicle(impl_->vehicle.get());
  impl_->world.removeRigidBody(impl_->body.get());
}

const btRigidBody* BulletCar::body() const { return impl_->body.get(); }

Eigen::Vector3d BulletCar::origin_m() const {
  const btTransform& t = impl_->body->getCenterOfMassTransform();
  const btVector3 o = t.getOrigin() - t.getBasis() * btVector3(0, params_.centre_of_mass_y_m, 0);
  return {o.x(), o.y(), o.z()};
}

Eigen::Vector3d BulletCar::velocity_mps() const {
  const btVector3& v = impl_->body->getLinearVelocity();
  return {v.x(), v.y(), v.z()};
}

double BulletCar::heading_rad() const {
  const btVector3 f = impl_->body->getCenterOfMassTransform().getBasis().getColumn(2);
  return std::atan2(f.z(), f.x());
}

double BulletCar::forward_speed_mps() const {
  const btVector3 f = impl_->body->getCenterOfMassTransform().getBasis().getColumn(2);
  return impl_->body->getLinearVelocity().dot(f);
}

Pose2 BulletCar::rear_axle_pose() const {
  const double th = heading_rad();
  const Eigen::Vector3d o = origin_m();
  return {o.x() + params_.rear_wheel_z_m * std::cos(th), o.z() + params_.rear_wheel_z_m * std::sin(th), th};
}

bool BulletCar::all_wheels_grounded() const {
  for (int i = 0; i < impl_->vehicle->getNumWheels(); ++i)
    if (!impl_->vehicle->getWheelInfo(i).m_raycastInfo.m_isInContact) return false;
  return true;
}

Eigen::Vector3d BulletCar::up_axis() const {
  const btVector3 u = impl_->body->getCenterOfMassTransform().getBasis().getColumn(1);
  return {u.x(), u.y(), u.z()};
}

std::vector<Eigen::Vector3d> BulletCar::underside_points_m() const {
  constexpr int kAcross = 3, kAlong = 5;
  const btTransform& t = impl_->body->getCenterOfMassTransform();
  const Eigen::Vector3d& half = params_.chassis_half_m;
  const double bottom_y = params_.chassis_centre_y_m - half.y() - params_.centre_of_mass_y_m;
  std::vector<Eigen::Vector3d> out;
  out.reserve(kAcross * kAlong);
  for (int a = 0; a < kAcross; ++a)
    for (int b = 0; b < kAlong; ++b) {
      const double x = half.x() * (2.0 * a / (kAcross - 1) - 1), z = half.z() * (2.0 * b / (kAlong - 1) - 1);
      const btVector3 q = t * btVector3(x, bottom_y, z);
      out.emplace_back(q.x(), q.y(), q.z());
    }
  return out;
}

std::array<double, 4> BulletCar::wheel_speeds_radps(double dt) const {
  std::array<double, 4> w{};
  for (int i = 0; i < 4; ++i) w[i] = impl_->vehicle->getWheelInfo(i).m_deltaRotation / dt;
  return w;
}

void BulletCar::move(const CarCommand& in, double dt) {
  Impl& m = *impl_;
  const CarParams& p = params_;
  const double steering = std::clamp(in.steering, -1.0, 1.0);
  const double accel = std::clamp(in.accel, 0.0, 1.0);
  const double footbrake = -std::clamp(in.footbrake, -1.0, 0.0);  // the course's: -1 is full
  const double handbrake = std::clamp(in.handbrake, 0.0, 1.0);

  // Steering: Bullet's positive steering value yaws the wheel about +y, which turns the car to
  // the right (heading shrinks) in this frame, as the course's +1 does.
  steering_ = steering;
  for (int i = 0; i < 2; ++i) m.vehicle->setSteeringValue(steering * p.max_steer_rad, i);

  // Steer helper: turn the velocity with the body by a share of this step's yaw change.
  const double yaw = heading_rad();
  const double dyaw = wrap_angle(yaw - old_yaw_rad_);
  if (all_wheels_grounded() && std::abs(dyaw) < kSteerHelperMaxYawRad) {
    const double b = dyaw * p.steer_helper;
    const btVector3 v = m.body->getLinearVelocity();
    m.body->setLinearVelocity(
        btVector3(v.x() * std::cos(b) - v.z() * std::sin(b), v.y(), v.x() * std::sin(b) + v.z() * std::cos(b)));
  }
  old_yaw_rad_ = yaw;

  // Drive: four-wheel drive; the footbrake brakes while moving forward faster than 5 mph, and
  // otherwise drives backward with the reverse torque.
  const btVector3 vel = m.body->getLinearVelocity();
  const btVector3 fwd = m.body->getCenterOfMassTransform().getBasis().getColumn(2);
  const double speed = vel.length();
  const bool rolling_forward = speed > kBrakeAboveSpeedMps && vel.dot(fwd) > std::cos(kForwardConeRad) * speed;
  for (int i = 0; i < 4; ++i) {
    const double r = m.vehicle->getWheelInfo(i).m_wheelsRadius;
    double motor = accel * torque_nm_ / 4, brake = 0;
    if (rolling_forward)
      brake = p.brake_torque_nm * footbrake;
    else if (footbrake > 0)
      motor = -p.reverse_torque_nm * footbrake;
    if (i >= 2 && handbrake > 0) brake = std::max(brake, handbrake * kHandbrakeImpulse * r / dt);
    m.vehicle->applyEngineForce(motor / r, i);
    // Bullet's brake is the largest rolling-friction impulse of one step.
    m.vehicle->setBrake(brake / r * dt, i);
  }

  // Top speed cap.
  if (speed > p.top_speed_mps) m.body->setLinearVelocity(vel * (p.top_speed_mps / speed));
  // Downforce along the body's down axis.
  const btVector3 up = m.body->getCenterOfMassTransform().getBasis().getColumn(1);
  m.body->applyCentralForce(-up * (p.downforce_n_per_mps * m.body->getLinearVelocity().length()));

  // Traction control, per wheel as the course's controller does: torque down while a wheel
  // slides, up otherwise (a wheel in the air reports no slip, so the torque also builds up
  // while the car drops after its release).
  for (int i = 0; i < 4; ++i) {
    const btWheelInfo& wi = m.vehicle->getWheelInfo(i);
    const bool slipping = wi.m_raycastInfo.m_isInContact && wi.m_skidInfo < kSlipSkid;
    if (slipping && torque_nm_ >= 0)
      torque_nm_ -= kTractionStepNm * p.traction_control;
    else
      torque_nm_ = std::min(p.full_torque_nm, torque_nm_ + kTractionStepNm * p.traction_control);
  }
  torque_nm_ = std::max(0.0, torque_nm_);
}

VehicleLimits car_vehicle_limits(const CarParams& p) {
  VehicleLimits m;
  // Each wheel's drive at most: a quarter of the full torque forward, the reverse torque backward.
  const double wheel_torque_nm = std::max(p.full_torque_nm / 4, p.reverse_torque_nm);
  m.max_drive_accel_mps2 = wheel_torque_nm * (2 / p.front_wheel_radius_m + 2 / p.rear_wheel_radius_m) / p.mass_kg;
  // Bullet's damping scales the velocity by (1 - d)^dt each step: a drag of -ln(1 - d) v per kg.
  const double drag_per_s = -std::log(1 - p.linear_drag);
  const double downforce_per_s = p.downforce_n_per_mps / p.mass_kg;
  m.speed_work_per_s = std::max(0.0, downforce_per_s - drag_per_s);
  // The cap holds at each move(); the step after it adds at most the engine, gravity, the
  // downforce and the strongest push of the four wheels' suspension.
  const double step_accel_mps2 =
      m.max_drive_accel_mps2 + rules::kGravityMps2 * (1 + 4 * kMaxSuspensionForceG) + downforce_per_s * p.top_speed_mps;
  m.max_speed_mps = p.top_speed_mps + step_accel_mps2 * rules::kStepS;
  m.moved_by_gravity = true;
  // The centre of mass is centre_of_mass_y_m above the body origin, and below the chassis box
  // (which the ground holds up) by less than its distance to the box's centre.
  m.centre_slack_m = std::abs(p.centre_of_mass_y_m) + std::abs(p.chassis_centre_y_m - p.centre_of_mass_y_m);
  return m;
}

}  // namespace vehsim
