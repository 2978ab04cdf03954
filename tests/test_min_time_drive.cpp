// The point-mass minimum-time drive within a grip envelope.
#include "test_util.hpp"
#include "vehsim/planners/min_time_drive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace vehsim;

namespace {

constexpr double kStepS = 0.02;

/// A car-like envelope: drive falling with speed, strong braking, lateral grip rising with it.
GripEnvelope car_like() {
  GripEnvelope g;
  g.speed_mps = {0, 10, 20, 30, 40};
  g.drive_mps2 = {6, 5, 4, 3, 2};
  g.brake_mps2 = {30, 30, 32, 34, 36};
  g.lateral_mps2 = {15, 17, 25, 30, 34};
  g.max_speed_mps = 40;
  g.min_turn_radius_m = 6;
  return g;
}

/// Time for a straight run from rest to cover `distance_m` at full drive (to top speed): no
/// motion within the envelope covers it sooner.
double straight_bound_s(const GripEnvelope& g, double distance_m) {
  double v = 0, z = 0, t = 0;
  constexpr double h = 1e-4;
  while (z < distance_m) {
    v = std::min(g.max_speed_mps, v + g.drive_at(v) * h);
    z += v * h;
    t += h;
  }
  return t;
}

/// A slow straight motion from `from` along +z at a constant 2 m/s^2 for `steps` steps.
PointMassMotion slow_straight(const GroundPoint& from, long steps) {
  PointMassMotion m;
  m.step_s = kStepS;
  m.p_m = {from};
  m.v_mps = {{0, 0}};
  for (long k = 0; k < steps; ++k) {
    m.a_mps2.push_back({0, 2.0});
    m.v_mps.push_back(m.v_mps.back() + kStepS * m.a_mps2.back());
    m.p_m.push_back(m.p_m.back() + kStepS * m.v_mps.back());
  }
  return m;
}
}  // namespace

// The envelope's limits are drawn at the last round's speeds, so where the drive falls steeply
// with speed the result may draw a little more of it than the speed it reaches allows: it is
// within 2% of full drive here, on either side.
TEST(MinTimeDrive, AStraightRunComesWithinTwoPercentOfFullDrive) {
  const World w = test::open_square(250);
  const WallClearance walls(w, 1.0);
  const GoalDisc goal{w.goal_ground(), 10.0};
  const GripEnvelope grip = car_like();
  // 2 m/s^2 from rest: 1/2 * 2 * t^2 = 195 m after about 14 s.
  const PointMassMotion guess = slow_straight(w.start_ground(), 700);
  ASSERT_TRUE(goal.contains(guess.p_m.back()));
  const MinTimeDrive best = minimum_time_drive(guess, walls, goal, grip);
  const double bound_s = straight_bound_s(grip, 200.0 - 10.0);
  EXPECT_TRUE(best.clear);
  EXPECT_TRUE(goal.contains(best.motion.p_m.back()));
  EXPECT_LT(best.time_s, guess.steps() * guess.step_s);
  EXPECT_GE(best.time_s, bound_s * 0.98);
  EXPECT_LE(best.time_s, bound_s * 1.02);
  for (const GroundPoint& v : best.motion.v_mps) EXPECT_LE(v.norm(), grip.max_speed_mps);
}

TEST(MinTimeDrive, TheSameGuessGivesTheSameMotionBitForBit) {
  const World w = test::open_square(250);
  const WallClearance walls(w, 1.0);
  const GoalDisc goal{w.goal_ground(), 10.0};
  const PointMassMotion guess = slow_straight(w.start_ground(), 700);
  const MinTimeDrive a = minimum_time_drive(guess, walls, goal, car_like());
  const MinTimeDrive b = minimum_time_drive(guess, walls, goal, car_like());
  ASSERT_EQ(a.motion.p_m.size(), b.motion.p_m.size());
  EXPECT_EQ(a.time_s, b.time_s);
  for (std::size_t k = 0; k < a.motion.p_m.size(); ++k) EXPECT_EQ(a.motion.p_m[k], b.motion.p_m[k]) << k;
}

TEST(MinTimeDrive, AnEnvelopeWithTablesOfDifferentLengthsOrNoGripIsRefused) {
  GripEnvelope g = car_like();
  g.lateral_mps2.pop_back();
  EXPECT_THROW(g.validate(), std::invalid_argument);
  g = car_like();
  g.brake_mps2[2] = 0;
  EXPECT_THROW(g.validate(), std::invalid_argument);
  g = car_like();
  g.speed_mps[3] = g.speed_mps[2];
  EXPECT_THROW(g.validate(), std::invalid_argument);
  EXPECT_NO_THROW(car_like().validate());
}

TEST(MinTimeDrive, TheEnvelopeIsUsedWhollyOnItsBoundaryAndTheTurningCircleLimitsSlowTurns) {
  const GripEnvelope g = car_like();
  // Full drive along the velocity, full braking against it, full grip across it.
  EXPECT_NEAR(g.use({0, 20}, {0, 4}), 1.0, 1e-12);
  EXPECT_NEAR(g.use({0, 20}, {0, -32}), 1.0, 1e-12);
  EXPECT_NEAR(g.use({20, 0}, {0, 25}), 1.0, 1e-12);
  // At 5 m/s a turn at full lock (25 / 6 m/s^2 across) uses it all, with or without some drive.
  EXPECT_NEAR(g.use({0, 5}, {25.0 / 6.0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(g.use({0, 5}, {25.0 / 6.0, 2.0}), 1.0, 1e-12);
  // At 5 m/s the turning circle (25 / 6 m/s^2) binds before the grip (16 m/s^2).
  EXPECT_NEAR(g.lateral_at(5.0), 25.0 / 6.0, 1e-12);
  EXPECT_NEAR(g.lateral_at(30.0), 30.0, 1e-12);
}
