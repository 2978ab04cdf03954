// The drone's minimum-time flight under the course's exact model.
#include "test_util.hpp"
#include "vehsim/core/rules.hpp"
#include "vehsim/planners/exact_flight.hpp"
#include "vehsim/planners/rrt_star.hpp"
#include "vehsim/planners/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace vehsim;

namespace {

constexpr double kStepS = 0.02;
constexpr double kLimit = 15.0;        // m/s and m/s^2
constexpr double kWallRadiusM = 2.72;  // the drone's 2.7 m and the rollout's margin

/// A flight at kStepS that follows `traj`'s velocity at each step until it is inside `goal`.
PointMassMotion follow(const TimedTrajectory& traj, const GroundPoint& start, const GoalDisc& goal) {
  PointMassMotion f;
  f.step_s = kStepS;
  f.p_m = {start};
  f.v_mps = {{0, 0}};
  for (long k = 1; k < 100000 && !goal.contains(f.p_m.back()); ++k) {
    const GroundPoint v = traj.sample(k * kStepS).v_mps;
    f.a_mps2.push_back((v - f.v_mps.back()) / kStepS);
    f.v_mps.push_back(v);
    f.p_m.push_back(f.p_m.back() + kStepS * v);
  }
  return f;
}

/// Every step within the limits, the model's update, clear of the walls, the last in the goal.
void expect_exact_and_clear(const PointMassMotion& f, const WallClearance& walls, const GoalDisc& goal) {
  ASSERT_EQ(f.p_m.size(), f.a_mps2.size() + 1);
  EXPECT_EQ(f.step_s, kStepS);
  for (long k = 0; k < f.steps(); ++k) {
    EXPECT_LE(f.a_mps2[k].norm(), kLimit) << "step " << k;
    EXPECT_LE(f.v_mps[k + 1].norm(), kLimit) << "step " << k;
    EXPECT_LT((f.v_mps[k + 1] - f.v_mps[k] - kStepS * f.a_mps2[k]).norm(), 1e-9) << "step " << k;
    EXPECT_LT((f.p_m[k + 1] - f.p_m[k] - kStepS * f.v_mps[k + 1]).norm(), 1e-9) << "step " << k;
    EXPECT_TRUE(walls.segment_free(f.p_m[k], f.p_m[k + 1])) << "step " << k;
  }
  EXPECT_TRUE(goal.contains(f.p_m.back()));
}

/// Steps of the model to cover `distance_m` in a straight line from rest, at full acceleration
/// to full speed: no flight of the model covers it in fewer.
long fewest_steps(double distance_m) {
  long steps = 0;
  for (double v = 0, z = 0; z < distance_m; ++steps) {
    v = std::min(kLimit, v + kLimit * kStepS);
    z += v * kStepS;
  }
  return steps;
}
}  // namespace

/// A straight run of 300 m in an open square to a goal disc of 10 m, and a guess that accelerates
/// at a third of the limit; full acceleration to full speed, then full speed, takes `fewest` steps
/// and no flight of the model gets there sooner.
struct StraightRun {
  World w = test::open_square(350);
  WallClearance walls{w, kWallRadiusM};
  GoalDisc goal{w.goal_ground(), 10.0};
  PointMassMotion guess =
      follow(time_parameterize({w.start_ground(), w.goal_ground()}, MotionLimits{kLimit, 5.0}), w.start_ground(), goal);
  long fewest = fewest_steps(300 - 10);
};

TEST(ExactFlight, AStraightRunTakesTheFewestStepsTheLimitsAllow) {
  const StraightRun run;
  const PointMassMotion fast = minimum_time_flight(run.guess, run.walls, run.goal);
  expect_exact_and_clear(fast, run.walls, run.goal);
  EXPECT_LT(fast.steps(), run.guess.steps());
  EXPECT_GE(fast.steps(), run.fewest);
  EXPECT_LE(fast.steps(), run.fewest + 1);
}

/// Terrain C's flight problem: its walls at the rollout's radius, the finish from 3 m up, and a
/// guess that flies RRT*'s path at 12 m/s and 10 m/s^2, corners and all.
struct TerrainC {
  World w = load_world(test::world_path("C"));
  WallClearance walls{w, kWallRadiusM};
  GoalDisc goal{w.goal_ground(), std::sqrt(10.0 * 10.0 - 3.0 * 3.0)};
  PointMassMotion guess;

  TerrainC() {
    const WallClearance plan_walls(w, 3.0);
    DiscPlanningProblem problem;
    problem.clearance = &plan_walls;
    problem.start_m = w.start_ground();
    problem.goal = {w.goal_ground(), 9.49};
    problem.sample_bounds = plan_walls.bounds();
    const PlannerResult path = InformedRrtStar(RrtStarParams{}).solve(problem, {20000, 0.0, 1000});
    EXPECT_EQ(path.status, PlannerStatus::kExactSolution);
    const TimedTrajectory slow = time_parameterize(resample(path.path, 1.0), MotionLimits{12.0, 10.0});
    guess = follow(slow, w.start_ground(), goal);
  }
};

TEST(ExactFlight, OnTerrainCReachesTheCoursesAchievableTimeClearAndDeterministically) {
  const TerrainC c;
  const PointMassMotion fast = minimum_time_flight(c.guess, c.walls, c.goal);
  expect_exact_and_clear(fast, c.walls, c.goal);
  // The course's best verified achievable time on C is 5.52 s (276 steps).
  EXPECT_LE(fast.steps(), 276) << "guess " << c.guess.steps() << " steps";
  const PointMassMotion again = minimum_time_flight(c.guess, c.walls, c.goal);
  ASSERT_EQ(again.steps(), fast.steps());
  for (long k = 0; k <= fast.steps(); ++k) EXPECT_EQ(again.p_m[k], fast.p_m[k]) << "step " << k;
}

TEST(ExactFlight, CoarseFirstRoundsReachTheTimeOfRoundsAtTheModelsStepAlone) {
  const TerrainC c;
  ExactFlightParams coarse, fine;
  coarse.coarse_steps = 4;
  fine.coarse_steps = 1;
  ASSERT_GE(c.guess.steps(), 40 * coarse.coarse_steps) << "the guess is long enough for coarse rounds";
  const PointMassMotion a = minimum_time_flight(c.guess, c.walls, c.goal, coarse);
  const PointMassMotion b = minimum_time_flight(c.guess, c.walls, c.goal, fine);
  expect_exact_and_clear(a, c.walls, c.goal);
  expect_exact_and_clear(b, c.walls, c.goal);
  EXPECT_LE(std::abs(a.steps() - b.steps()), 1) << "coarse first " << a.steps() << ", base step " << b.steps();
}

TEST(ExactFlight, OneRoundFliesTheFewestStepsItsTimeAllows) {
  // A round's flight, slowed to fill the whole steps its time needs, is a flight of the model
  // too: on a straight run one round at the model's step from a slow guess is already the
  // fastest flight.
  const StraightRun run;
  ExactFlightParams one;
  one.coarse_steps = 1;
  one.rounds = 1;
  const PointMassMotion fast = minimum_time_flight(run.guess, run.walls, run.goal, one);
  expect_exact_and_clear(fast, run.walls, run.goal);
  EXPECT_LE(fast.steps(), run.fewest + 1) << "guess " << run.guess.steps() << " steps";
}

TEST(ExactFlight, ItsTrajectoryHandsBackEachStepsStateAndAcceleration) {
  const PointMassMotion f = StraightRun().guess;
  const TimedTrajectory traj = f.trajectory();
  for (long k = 0; k < f.steps(); ++k) {
    const TrajectorySample s = traj.sample(rules::time_after(k));
    EXPECT_EQ(s.p_m, f.p_m[k]);
    EXPECT_EQ(s.v_mps, f.v_mps[k]);
    EXPECT_EQ(s.a_mps2, f.a_mps2[k]);
  }
}

TEST(ExactFlight, InThreeDItKeepsTheFloorAndTheThreeDLimitsAndEntersTheGoalBall) {
  const World w = test::open_square(350);
  const WallClearance walls(w, kWallRadiusM);
  constexpr double kAltitudeM = 3.0;  // the release; the goal ball is centred on the ground
  const FlightGoal goal{w.goal_ground(), 0.0, 10.0};
  // A floor at the release altitude, rising by 2 m past the half-way line.
  const FlightFloor floor = [](const GroundPoint& p, double reach_m) {
    return p.y() + reach_m >= 200 ? kAltitudeM + 2.0 : kAltitudeM;
  };
  // The guess: level at the release altitude, then up to 5 m well before the rise.
  PointMassMotion guess;
  guess.step_s = kStepS;
  guess.p_m = {w.start_ground()};
  guess.v_mps = {{0, 0}};
  guess.y_m = {kAltitudeM};
  guess.vy_mps = {0.0};
  for (long k = 1; k < 100000; ++k) {
    const GroundPoint v(0.0, std::min(10.0, 5.0 * k * kStepS));
    const double vy = guess.p_m.back().y() > 120 && guess.y_m.back() < kAltitudeM + 2.0 ? 1.0 : 0.0;
    guess.a_mps2.push_back((v - guess.v_mps.back()) / kStepS);
    guess.ay_mps2.push_back((vy - guess.vy_mps.back()) / kStepS);
    guess.v_mps.push_back(v);
    guess.vy_mps.push_back(vy);
    guess.p_m.push_back(guess.p_m.back() + kStepS * v);
    guess.y_m.push_back(guess.y_m.back() + kStepS * vy);
    if (goal.contains(guess.p_m.back(), guess.y_m.back())) break;
  }
  ASSERT_GE(guess.y_m.back(), kAltitudeM + 2.0 - 1e-9);
  const PointMassMotion fast = minimum_time_flight_3d(guess, walls, floor, goal);
  ASSERT_TRUE(fast.vertical());
  EXPECT_LT(fast.steps(), guess.steps());
  EXPECT_TRUE(goal.contains(fast.p_m.back(), fast.y_m.back()));
  for (long k = 0; k < fast.steps(); ++k) {
    EXPECT_LE(std::hypot(fast.a_mps2[k].x(), fast.ay_mps2[k], fast.a_mps2[k].y()), kLimit) << "step " << k;
    EXPECT_LE(std::hypot(fast.v_mps[k + 1].x(), fast.vy_mps[k + 1], fast.v_mps[k + 1].y()), kLimit) << "step " << k;
    EXPECT_LT(std::abs(fast.y_m[k + 1] - fast.y_m[k] - kStepS * fast.vy_mps[k + 1]), 1e-9) << "step " << k;
    EXPECT_GE(fast.y_m[k + 1], floor(fast.p_m[k + 1], 0.0) - 1e-6) << "step " << k;
  }
  // No faster than a straight level run at the limits to where the ball meets the release altitude.
  const long fewest = fewest_steps(300 - std::sqrt(100.0 - kAltitudeM * kAltitudeM));
  EXPECT_GE(fast.steps(), fewest);
  EXPECT_LE(fast.steps(), fewest + 3);
}
