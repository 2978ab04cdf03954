// The controller interface: once per physics step, an observation in and a command out.
//
// The step loop (sim/) calls Controller::command with the observation after the previous step
// (time t = k * 0.02 s), applies the command to the vehicle, advances the physics by one 0.02 s
// step and observes again. Everything is in the world frame of vehsim/core/geometry.hpp.
#pragma once

#include "vehsim/core/car.hpp"
#include "vehsim/core/drone.hpp"
#include "vehsim/core/geometry.hpp"
#include "vehsim/core/planning.hpp"
#include "vehsim/core/rules.hpp"
#include "vehsim/core/trajectory.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace vehsim {

/// The two kinds of vehicle: which Command a vehicle takes, and how snapshots draw it.
enum class VehicleKind { kDrone, kCar };
/// "drone" or "car".
const char* to_string(VehicleKind kind);
/// The kind named "drone" or "car"; nothing for any other name.
std::optional<VehicleKind> vehicle_kind(std::string_view name);

/// A vehicle's command for one step: DroneCommand for a drone, CarCommand for a car. A vehicle
/// refuses (std::invalid_argument) the other kind.
using Command = std::variant<DroneCommand, CarCommand>;

/// Most points each of a plan's path, racing line and trajectory may hold (a point a metre over a
/// 1000 km line); a plan over it is refused, which keeps plan.json under 300 MB.
constexpr std::size_t kMaxPlanPoints = 1'000'000;

/// What a racer's planning produced before the release. Racers may derive from it to carry more
/// (a car's speed-profiled reference, say); the step loop and the outputs use these fields.
/// A plan is good unless it says otherwise: a racer that cannot plan sets another status and
/// the failure, or throws PlanningFailed (vehsim/sim/racer.hpp).
struct RacePlan {
  virtual ~RacePlan() = default;
  PlannerStatus status = PlannerStatus::kExactSolution;
  std::string failure;         ///< why, when status is not kExactSolution (shown to the user)
  Path2 path;                  ///< the planner's geometric path, start first
  double path_length_m = 0;    ///< up to where the path enters the goal region
  Path2 racing_line;           ///< the curve the vehicle is meant to follow (may equal path)
  TimedTrajectory trajectory;  ///< timed reference along racing_line (may be empty)
  double planning_time_s = 0;  ///< wall clock, measured by the race
  /// The plan's own duration from the release, when it is timed (the part of a race's time the
  /// plan accounts for): the trajectory's by default, none without one.
  virtual std::optional<double> duration_s() const {
    if (trajectory.empty()) return std::nullopt;
    return trajectory.duration_s();
  }
};

/// The vehicle as a controller sees it after a physics step.
struct Observation {
  long step = 0;                        ///< physics steps since the release
  double time_s = 0;                    ///< step / 50, seconds since the release
  double dt_s = rules::kStepS;          ///< the step the next command is held for
  Eigen::Vector3d position_m{0, 0, 0};  ///< world frame; the car's body origin, the drone's centre
  Eigen::Vector3d velocity_mps{0, 0, 0};
  /// Heading of the body's forward axis on the ground plane (0 = +x, toward +z). The drone does
  /// not rotate: pi/2 (+z) throughout.
  double heading_rad = 0;
  double forward_speed_mps = 0;  ///< signed velocity along the heading
  int collisions = 0;            ///< wall contacts so far
  /// Drone: the current acceleration limit (the course halves it at every collision).
  double max_accel_mps2 = 0;
  /// Car: the steering applied in the last step, [-1, 1] as in CarCommand.
  double steering = 0;
  /// Car: wheel spin rates in rad/s (front left, front right, rear left, rear right), > 0 rolling
  /// forward. Zero for a drone.
  std::array<double, 4> wheel_speeds_radps{0, 0, 0, 0};
  bool grounded = false;  ///< car: every wheel touches the ground
};

/// A feedback law for one race. command() is called once per step, in order, from one thread;
/// a controller may keep state between calls (integrators, progress along a path).
class Controller {
 public:
  virtual ~Controller() = default;
  /// The command to hold for the next physics step.
  virtual Command command(const Observation& observation) = 0;
};

}  // namespace vehsim
