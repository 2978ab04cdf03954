// The course's car (Unity Standard Assets CarController and prefab): every parameter once, the
// planner's view of it, and its Move() command.
//
// Body frame: x to the right, y up, z forward. The body origin (the position the race measures)
// sits near the ground, 1.6 m ahead of the rear axle.
#pragma once

#include "vehsim/core/geometry.hpp"

#include <Eigen/Core>

#include <cmath>
#include <limits>

namespace vehsim {

/// The car's underside and wheels as ground planning sees them, in a frame at the rear axle's
/// centre: `along` forward (m), `across` to the left (m).
struct CarUnderbody {
  double wheel_across_m = 0;                   ///< each wheel this far from the centre line
  double front_wheel_along_m = 0;              ///< the front axle ahead of the rear one (the wheelbase)
  double rear_along_m = 0, front_along_m = 0;  ///< the chassis underside from here to here (rear < 0)
  double half_width_m = 0;                     ///< and this far to either side
  /// Height of the underside above the plane through the wheels' contact points, with the
  /// suspension at rest under the car's weight.
  double rest_clearance_m = 0;
  double suspension_travel_m = 0;  ///< how far a wheel compresses from rest at most
};

/// The car as a planner sees it. Poses are of the rear-axle centre, where a fixed steering
/// angle gives a circle of radius wheelbase / tan(steer).
struct CarShape {
  double wheelbase_m = 0;
  double max_steer_rad = 0;
  double length_m = 0;
  double width_m = 0;
  double rear_axle_to_centre_m = 0;  ///< body centre lies this far ahead of the rear axle
  /// Steepest ground it may be planned over, rise over run (CarParams::max_grade).
  double max_grade = std::numeric_limits<double>::infinity();
  CarUnderbody underbody;  ///< over a heightfield, where the body meets the ground
  double min_turn_radius_m() const { return wheelbase_m / std::tan(max_steer_rad); }
  /// Radius of the disc about the body centre that covers the body at any heading: half its
  /// diagonal.
  double cover_radius_m() const { return std::hypot(length_m / 2, width_m / 2); }
};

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
  double min_turn_radius_m() const { return wheelbase_m() / std::tan(max_steer_rad); }
  /// Height of the centre of mass above flat ground with the suspension at rest.
  double centre_of_mass_height_m() const {
    return centre_of_mass_y_m - (rear_wheel_y_m - suspension_rest_m - rear_wheel_radius_m);
  }
  /// Steepest ground the car is planned over (rise over run), in any direction: the least of the
  /// grade its tyres hold (mu, up the slope and across it), the grade its engine climbs (full
  /// torque at the rear wheels' radius against the weight: sin = F / (m g)), and the side slope
  /// it tips over on (half track over the centre of mass height); times kGradeSafety for the
  /// speed it carries, the ripple of the ground and the suspension's give.
  double max_grade() const;
  static constexpr double kGradeSafety = 0.6;
  /// Radius of the disc inside the body's width, for start and reachability checks.
  double half_width_m() const { return chassis_half_m.x(); }
  /// The rectangle and kinematics the planners use.
  CarShape shape() const;
  /// The underside and wheels the ground planning uses (CarShape::underbody).
  CarUnderbody underbody() const;
  /// Rear-axle pose of a car whose body origin is at `origin_m` with heading `heading_rad`.
  Pose2 rear_axle_pose(const Eigen::Vector3d& origin_m, double heading_rad) const;
};

/// The course's Move(steering, accel, footbrake, handbrake), in its ranges; the car clips each.
struct CarCommand {
  double steering = 0;   ///< [-1, 1]: +1 is full right (clockwise seen from above: heading shrinks)
  double accel = 0;      ///< [0, 1] throttle
  double footbrake = 0;  ///< [-1, 0]: brakes while moving forward faster than 5 mph, else reverses
  double handbrake = 0;  ///< [0, 1], rear wheels
};

}  // namespace vehsim
