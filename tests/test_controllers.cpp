#include "vehsim/controllers/drone.hpp"
#include "vehsim/controllers/pid.hpp"
#include "vehsim/planners/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace vehsim;

TEST(Pid, ProportionalIntegralDerivativeAndLimits) {
  Pid p(PidGains{2.0, 0.5, 0.1, 1.0, 10.0});
  EXPECT_DOUBLE_EQ(p.update(1.0, 0.0, 0.1), 2.0 + 0.05);
  EXPECT_DOUBLE_EQ(p.update(1.0, -1.0, 0.1), 2.0 + 0.1 - 0.1);
  for (int k = 0; k < 1000; ++k) p.update(1.0, 0.0, 0.1);
  EXPECT_DOUBLE_EQ(p.update(0.0, 0.0, 0.1), 1.0);     // integral capped at 1
  EXPECT_DOUBLE_EQ(p.update(100.0, 0.0, 0.1), 10.0);  // output capped
  p.reset();
  EXPECT_DOUBLE_EQ(p.update(0.0, 0.0, 0.1), 0.0);
}

TEST(CourseDrone, ClipsAccelerationThenSpeed) {
  DroneState s{{0, 0}, {14, 0}};
  // Ask for 30 m/s^2 along +x: clipped to 15, then the speed to 15.
  const DroneState n = step_course_drone(s, {30, 0}, 15, 15, 0.02);
  EXPECT_DOUBLE_EQ(n.v_mps.x(), 14.3);
  EXPECT_DOUBLE_EQ(n.p_m.x(), 14.3 * 0.02);
  DroneState fast{{0, 0}, {15, 0}};
  const DroneState m = step_course_drone(fast, {0, 15}, 15, 15, 0.02);
  EXPECT_NEAR(m.v_mps.norm(), 15.0, 1e-12);
  EXPECT_GT(m.v_mps.y(), 0);
}

TEST(CourseDrone, ConstantAccelerationIsSemiImplicitEuler) {
  // x_n = a dt^2 n (n + 1) / 2 for semi-implicit Euler from rest; -> a t^2 / 2 as dt -> 0.
  DroneState s;
  const double a = 3.0, dt = 0.02;
  for (int n = 1; n <= 100; ++n) {
    s = step_course_drone(s, {a, 0}, 15, 15, dt);
    EXPECT_NEAR(s.p_m.x(), a * dt * dt * n * (n + 1) / 2, 1e-12);
  }
  EXPECT_NEAR(s.p_m.x(), a * 2.0 * 2.0 / 2, a * dt * 2.0);  // within one step of s = a t^2 / 2
}

TEST(DroneTracking, FollowsAStraightTrajectory) {
  const Path2 line = resample({{0, 0}, {200, 0}}, 1.0);
  const TimedTrajectory traj = time_parameterize(line, {15, 14});
  DroneTrackingController ctrl(&traj, 15);
  DroneState s{{0, 0.5}, {0, 0}};  // half a metre off the line
  double worst_late = 0;
  for (int k = 0; k < 700; ++k) {
    const double t = k * 0.02;
    const GroundPoint a = ctrl.accel(t, s, 0.02).accel_mps2;
    EXPECT_LE(a.norm(), 15 + 1e-12);
    s = step_course_drone(s, a, 15, 15, 0.02);
    if (t > 3) worst_late = std::max(worst_late, std::abs(s.p_m.y()));
  }
  EXPECT_LT(worst_late, 0.01);  // lateral error decays
  EXPECT_NEAR(s.v_mps.x(), 15.0, 1e-6);
}
