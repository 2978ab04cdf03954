// The vehicle interface: a kind of vehicle that can be put into a Bullet world at a race's
// release and driven one physics step at a time by Commands.
#pragma once

#include "vehsim/core/control.hpp"
#include "vehsim/core/record.hpp"
#include "vehsim/worlds/world.hpp"

#include <limits>
#include <memory>
#include <string>
#include <vector>

class btCollisionObject;
class btDiscreteDynamicsWorld;

namespace vehsim {

/// One vehicle in one physics world, from its release to the end of the race. Not thread-safe:
/// it lives inside one simulation.
class VehicleBody {
 public:
  virtual ~VehicleBody() = default;
  /// Holds `command` for the next physics step (called once per step, before stepping).
  /// @throws std::invalid_argument when the command is for another kind of vehicle.
  virtual void apply(const Command& command) = 0;
  /// Fills the vehicle's part of `obs`: position, velocity, heading, forward speed and the
  /// kind's own fields. The step loop fills step, time, collisions and plan.
  virtual void observe(Observation& obs) const = 0;
  /// The body whose contacts with walls count as collisions.
  virtual const btCollisionObject* collision_object() const = 0;
  /// Called once per new wall or ground contact when the race's collision penalty is on.
  virtual void apply_collision_penalty() {}
  /// Why the vehicle is out of the race (a car on its roof: "rolled over"), or empty while it
  /// races. The step loop ends the race unfinished at the first non-empty answer.
  virtual std::string retired() const { return {}; }
  /// Clearance between the vehicle's body and the ground, metres, negative below it.
  virtual double ground_clearance_m(const World& world) const = 0;
};

/// A figure computed along the race from the recorded steps (a car's reversing time, say).
class StepMetric {
 public:
  virtual ~StepMetric() = default;
  virtual std::string name() const = 0;
  /// After each physics step: the steps recorded so far (not yet `now`) and the new observation.
  virtual void update(const std::vector<StepRecord>& recorded, const Observation& now) = 0;
  virtual double value() const = 0;
};

/// The most a vehicle's own drive and its laws of motion can get out of it, whoever controls it:
/// what a certified lower bound on a race rests on (race_bound()). Infinite where nothing is
/// known, which leaves that bound out.
struct VehicleLimits {
  /// Speed the vehicle never exceeds at any step, m/s.
  double max_speed_mps = std::numeric_limits<double>::infinity();
  /// Drive acceleration: the vehicle's own propulsion (the drone's thrust, the car's engine at
  /// full torque on every wheel) over its mass, m/s^2.
  double max_drive_accel_mps2 = std::numeric_limits<double>::infinity();
  /// Work a speed-proportional force may do on the motion, per kilogram, per m/s of speed and
  /// per metre travelled (the car's downforce, pressing along the body, does work when the body
  /// is tilted against its velocity), net of the linear drag it loses; 1/s.
  double speed_work_per_s = 0;
  /// Whether gravity moves the vehicle (the car rolls downhill; the drone holds its altitude).
  bool moved_by_gravity = false;
  /// How far the centre of mass may lie above the race's position at the release, and below
  /// the lowest ground at any time, m (the drop gravity can turn into speed counts both).
  double centre_slack_m = 0;
};

/// A kind of vehicle with its parameters. Immutable: spawn() and metrics() may be called from
/// several threads at once.
class Vehicle {
 public:
  virtual ~Vehicle() = default;
  /// Which Command it takes and how snapshots draw it.
  virtual VehicleKind kind() const = 0;
  /// Radius of a disc inside the vehicle's footprint, for the start and reachability checks.
  virtual double footprint_radius_m() const = 0;
  /// Height of the race's measured position above the ground under start_pos while racing (the
  /// drone flies at its release height, the car's body origin rides near the ground).
  virtual double ride_height_m() const = 0;
  /// What bounds its motion (nothing known by default).
  virtual VehicleLimits vehicle_limits() const { return {}; }
  /// Steepest ground (rise over run) the vehicle can race over; unlimited for one that flies.
  virtual double max_grade() const { return std::numeric_limits<double>::infinity(); }
  /// Adds the vehicle at rest at the world's release pose: rules::kReleaseHeightM above
  /// start_pos, heading +z.
  virtual std::unique_ptr<VehicleBody> spawn(btDiscreteDynamicsWorld& physics, const World& world) const = 0;
  /// Fresh metrics for one race (none by default).
  virtual std::vector<std::unique_ptr<StepMetric>> metrics() const { return {}; }
};

/// The course's drone with `params`.
std::shared_ptr<const Vehicle> make_drone_vehicle(const DroneParams& params = {});
/// The course's car on Bullet's raycast vehicle with `params`.
std::shared_ptr<const Vehicle> make_car_vehicle(const CarParams& params = {});

}  // namespace vehsim
