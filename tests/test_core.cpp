// The shared vocabulary against closed forms: angles, the course's drone update, the car's
// derived figures, timed trajectories, vehicle kinds.
#include "vehsim/core/car.hpp"
#include "vehsim/core/control.hpp"
#include "vehsim/core/drone.hpp"
#include "vehsim/core/geometry.hpp"
#include "vehsim/core/rules.hpp"
#include "vehsim/core/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace vehsim;

TEST(Core, WrapAngleLandsInMinusPiToPi) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.5), 0.5);
  EXPECT_NEAR(wrap_angle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(M_PI), -M_PI, 1e-12);
}

TEST(Core, PathLengthSumsSegments) { EXPECT_DOUBLE_EQ(path_length_m({{0, 0}, {3, 4}, {3, 10}}), 11.0); }

TEST(Core, TimeAfterStepsIsExact) {
  EXPECT_EQ(rules::time_after(50), 1.0);
  EXPECT_EQ(rules::time_after(7500), 150.0);
}

TEST(Core, CourseDroneUpdateClipsAccelerationThenSpeed) {
  // |a| = 30 is clipped to 15: one step from rest gives v = 15 * 0.02 = 0.3 m/s along a.
  const DroneState s1 = step_course_drone({{0, 0}, {0, 0}}, {18, 24}, 15, 15, 0.02);
  EXPECT_NEAR(s1.v_mps.norm(), 0.3, 1e-12);
  EXPECT_NEAR(s1.v_mps.x() / s1.v_mps.y(), 0.75, 1e-12);
  EXPECT_NEAR(s1.p_m.norm(), 0.3 * 0.02, 1e-12);  // x += v' dt (semi-implicit)
  // At full speed, pushing on along the velocity keeps |v| at 15.
  const DroneState s2 = step_course_drone({{0, 0}, {15, 0}}, {15, 0}, 15, 15, 0.02);
  EXPECT_DOUBLE_EQ(s2.v_mps.x(), 15.0);
}

TEST(Core, CarShapeComesFromTheCarsParameters) {
  const CarParams p;
  const CarShape s = p.shape();
  EXPECT_DOUBLE_EQ(s.wheelbase_m, 2.87);
  EXPECT_DOUBLE_EQ(s.length_m, 4.5);
  EXPECT_DOUBLE_EQ(s.width_m, 2.0);
  EXPECT_DOUBLE_EQ(s.rear_axle_to_centre_m, 1.6);
  EXPECT_NEAR(s.min_turn_radius_m(), 2.87 / std::tan(25 * M_PI / 180), 1e-12);  // 6.15 m
  const Pose2 rear = p.rear_axle_pose({10, 0, 20}, M_PI / 2);                   // heading +z
  EXPECT_NEAR(rear.x_m, 10, 1e-12);
  EXPECT_NEAR(rear.z_m, 20 - 1.6, 1e-12);
}

TEST(Core, TimedTrajectoryUnderConstantAccelerationIsClosedForm) {
  // From rest at 2 m/s^2 along +x: s = a t^2 / 2, v = a t.
  std::vector<TrajectorySample> k;
  for (int i = 0; i <= 10; ++i) {
    const double t = i * 0.5;
    k.push_back({t, {t * t, 0}, {2 * t, 0}, {2, 0}});
  }
  const TimedTrajectory traj(k);
  EXPECT_NEAR(traj.sample(1.25).p_m.x(), 1.25 * 1.25, 1e-12);
  // Velocity is interpolated linearly in arc length between the knots (2 and 3 m/s here): within
  // 2% of the exact 2.5 m/s mid-segment, exact at the knots.
  EXPECT_NEAR(traj.sample(1.25).v_mps.x(), 2.5, 0.02 * 2.5);
  EXPECT_DOUBLE_EQ(traj.sample(1.5).v_mps.x(), 3.0);
  EXPECT_NEAR(traj.sample(6.0).p_m.x(), 25 + 10 * 1.0, 1e-12);  // coasts at the final velocity
}

TEST(Core, VehicleKindsHaveNames) {
  EXPECT_STREQ(to_string(VehicleKind::kCar), "car");
  EXPECT_EQ(vehicle_kind("drone"), VehicleKind::kDrone);
  EXPECT_FALSE(vehicle_kind("boat"));
}
