#include "vehsim/vehicles/vehicle.hpp"

#include "vehsim/core/rules.hpp"
#include "vehsim/vehicles/car.hpp"
#include "vehsim/vehicles/drone.hpp"
#include "vehsim/worlds/ground.hpp"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace vehsim {

namespace {

Eigen::Vector3d release_point(const World& w) { return w.start_m + Eigen::Vector3d(0, rules::kReleaseHeightM, 0); }
constexpr double kReleaseHeadingRad = M_PI / 2;  // +z, the identity rotation of the course's prefabs
// The drone's clearance is exact up to this distance from its sphere (larger ones are reported
// as at least this).
constexpr double kClearanceSearchM = 5.0;

class DroneBody final : public VehicleBody {
 public:
  DroneBody(btDiscreteDynamicsWorld& physics, const DroneParams& p, const World& w)
      : drone_(physics, p, release_point(w), !w.has_heightfield), radius_m_(p.radius_m) {}
  void apply(const Command& c) override {
    const auto* cmd = std::get_if<DroneCommand>(&c);
    if (!cmd) throw std::invalid_argument("a drone takes a DroneCommand, got a CarCommand");
    drone_.command(*cmd, rules::kStepS);
  }
  void observe(Observation& o) const override {
    o.position_m = drone_.position_m();
    o.velocity_mps = drone_.velocity_mps();
    o.heading_rad = kReleaseHeadingRad;
    o.forward_speed_mps = o.velocity_mps.z();
    o.max_accel_mps2 = drone_.max_accel_mps2();
  }
  const btCollisionObject* collision_object() const override { return drone_.body(); }
  void apply_collision_penalty() override { drone_.apply_collision_penalty(); }
  double ground_clearance_m(const World& w) const override {
    return ground_distance_m(w, drone_.position_m(), radius_m_ + kClearanceSearchM) - radius_m_;
  }

 private:
  BulletDrone drone_;
  double radius_m_;
};

class DroneVehicle final : public Vehicle {
 public:
  explicit DroneVehicle(const DroneParams& p) : p_(p) {}
  VehicleKind kind() const override { return VehicleKind::kDrone; }
  double footprint_radius_m() const override { return p_.radius_m; }
  double ride_height_m() const override { return rules::kReleaseHeightM; }
  VehicleLimits vehicle_limits() const override {
    VehicleLimits m;
    m.max_speed_mps = p_.max_speed_mps;
    m.max_drive_accel_mps2 = p_.max_accel_mps2;
    return m;
  }
  std::unique_ptr<VehicleBody> spawn(btDiscreteDynamicsWorld& physics, const World& w) const override {
    return std::make_unique<DroneBody>(physics, p_, w);
  }

 private:
  DroneParams p_;
};

class CarBody final : public VehicleBody {
 public:
  CarBody(btDiscreteDynamicsWorld& physics, const CarParams& p, const World& w)
      : car_(physics, p, release_point(w), w.start_heading_rad) {}
  void apply(const Command& c) override {
    const auto* cmd = std::get_if<CarCommand>(&c);
    if (!cmd) throw std::invalid_argument("a car takes a CarCommand, got a DroneCommand");
    car_.move(*cmd, rules::kStepS);
  }
  void observe(Observation& o) const override {
    o.position_m = car_.origin_m();
    o.velocity_mps = car_.velocity_mps();
    o.heading_rad = car_.heading_rad();
    o.forward_speed_mps = car_.forward_speed_mps();
    o.steering = car_.steering();
    o.wheel_speeds_radps = car_.wheel_speeds_radps(rules::kStepS);
    o.grounded = car_.all_wheels_grounded();
  }
  const btCollisionObject* collision_object() const override { return car_.body(); }
  std::string retired() const override { return car_.up_axis().y() < 0 ? "rolled over" : ""; }
  /// Lowest height of the chassis underside above the ground straight below it.
  double ground_clearance_m(const World& w) const override {
    double lowest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& q : car_.underside_points_m())
      lowest = std::min(lowest, q.y() - ground_height_m(w, {q.x(), q.z()}));
    return lowest;
  }

 private:
  BulletCar car_;
};

/// Time spent rolling backward faster than a creep.
class ReversingTime final : public StepMetric {
 public:
  std::string name() const override { return "reversing_s"; }
  void update(const std::vector<StepRecord>&, const Observation& now) override {
    if (now.forward_speed_mps < -kCreepMps) value_ += rules::kStepS;
  }
  double value() const override { return value_; }

 private:
  static constexpr double kCreepMps = 0.1;
  double value_ = 0;
};

/// Tightest turn driven: course change over the last 0.2 s while faster than 2 m/s, as arc
/// length over turned angle.
class MinTurnRadius final : public StepMetric {
 public:
  std::string name() const override { return "min_turn_radius_m"; }
  void update(const std::vector<StepRecord>& steps, const Observation& now) override {
    if (steps.size() <= kWindowSteps) return;
    const StepRecord& old = steps[steps.size() - kWindowSteps];
    const Eigen::Vector3d& v = now.velocity_mps;
    if (std::hypot(old.v_mps.x(), old.v_mps.z()) <= kMinSpeedMps || std::hypot(v.x(), v.z()) <= kMinSpeedMps) return;
    const double turn = std::abs(wrap_angle(std::atan2(v.z(), v.x()) - std::atan2(old.v_mps.z(), old.v_mps.x())));
    const double arc = std::hypot(now.position_m.x() - old.p_m.x(), now.position_m.z() - old.p_m.z());
    if (turn > kMinTurnRad) min_m_ = std::min(min_m_, arc / turn);
  }
  double value() const override { return std::isfinite(min_m_) ? min_m_ : 0.0; }

 private:
  static constexpr std::size_t kWindowSteps = 10;
  static constexpr double kMinSpeedMps = 2.0;
  static constexpr double kMinTurnRad = 1e-3;
  double min_m_ = std::numeric_limits<double>::infinity();
};

class CarVehicle final : public Vehicle {
 public:
  explicit CarVehicle(const CarParams& p) : p_(p) {}
  VehicleKind kind() const override { return VehicleKind::kCar; }
  double footprint_radius_m() const override { return p_.half_width_m(); }
  double ride_height_m() const override { return 0.0; }
  double max_grade() const override { return p_.max_grade(); }
  VehicleLimits vehicle_limits() const override { return car_vehicle_limits(p_); }
  std::unique_ptr<VehicleBody> spawn(btDiscreteDynamicsWorld& physics, const World& w) const override {
    return std::make_unique<CarBody>(physics, p_, w);
  }
  std::vector<std::unique_ptr<StepMetric>> metrics() const override {
    std::vector<std::unique_ptr<StepMetric>> m;
    m.push_back(std::make_unique<MinTurnRadius>());
    m.push_back(std::make_unique<ReversingTime>());
    return m;
  }

 private:
  CarParams p_;
};

}  // namespace

std::shared_ptr<const Vehicle> make_drone_vehicle(const DroneParams& p) { return std::make_shared<DroneVehicle>(p); }
std::shared_ptr<const Vehicle> make_car_vehicle(const CarParams& p) { return std::make_shared<CarVehicle>(p); }

}  // namespace vehsim
