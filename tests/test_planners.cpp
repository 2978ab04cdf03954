#include "test_util.hpp"
#include "vehsim/planners/any_angle.hpp"
#include "vehsim/planners/line_timer.hpp"
#include "vehsim/planners/planner.hpp"
#include "vehsim/planners/rrt_star.hpp"
#include "vehsim/planners/trajectory.hpp"
#include "vehsim/worlds/course_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <span>

using namespace vehsim;

namespace {

constexpr double kDroneRadiusM = 2.7;
constexpr double kMarginM = 0.3;  // the race plans with this margin
constexpr double kGoalRadiusM = 9.49;

struct Fixture {
  World world;
  WallClearance clearance;
  DiscPlanningProblem problem;
  explicit Fixture(const std::string& letter, double radius_m = kDroneRadiusM + kMarginM)
      : world(load_world(test::world_path(letter))), clearance(world, radius_m) {
    problem.clearance = &clearance;
    problem.start_m = world.start_ground();
    problem.goal = {world.goal_ground(), kGoalRadiusM};
    problem.sample_bounds = clearance.bounds();
  }
};

void expect_free(const Path2& p, const WallClearance& cc) {
  for (std::size_t k = 1; k < p.size(); ++k) EXPECT_TRUE(cc.segment_free(p[k - 1], p[k])) << "segment " << k;
}

}  // namespace

class RrtStarOnTerrain : public ::testing::TestWithParam<const char*> {};

TEST_P(RrtStarOnTerrain, FreeShortAndIntoTheGoal) {
  Fixture f(GetParam());
  const auto ref = course_reference("terrain" + std::string(GetParam()));
  ASSERT_TRUE(ref);
  for (std::uint64_t seed : {1, 2, 3}) {
    RrtStarParams p;
    p.seed = seed;
    const PlannerResult r = InformedRrtStar(p).solve(f.problem, {60000, 0.0, 3000});
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution) << "seed " << seed;
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_EQ(r.path.front(), f.problem.start_m);
    EXPECT_NEAR((r.path.back() - f.problem.goal.centre_m).norm(), kGoalRadiusM, 1e-6);
    expect_free(r.path, f.clearance);
    EXPECT_NEAR(r.path_length_m, path_length_m(r.path), 1e-9);
    // Within 5% of the exact shortest path for the bare 2.7 m disc, and not (meaningfully) below it.
    EXPECT_LE(r.path_length_m, 1.05 * ref->drone_shortest_path_m) << "seed " << seed;
    EXPECT_GE(r.path_length_m, ref->drone_shortest_path_m - 0.1) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Course, RrtStarOnTerrain, ::testing::Values("A", "B", "C", "D", "E"));

TEST(RrtStar, SameSeedSamePath) {
  Fixture f("D");
  RrtStarParams p;
  p.seed = 42;
  const PlannerResult a = InformedRrtStar(p).solve(f.problem, {4000});
  const PlannerResult b = InformedRrtStar(p).solve(f.problem, {4000});
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t k = 0; k < a.path.size(); ++k) EXPECT_EQ(a.path[k], b.path[k]);
  EXPECT_EQ(a.iterations, 4000);
}

TEST(RrtStar, ReportsWhyItFailed) {
  Fixture f("A");
  f.problem.start_m = {55, 155};  // inside the border wall
  EXPECT_EQ(InformedRrtStar().solve(f.problem, {1000}).status, PlannerStatus::kInvalidStart);
  Fixture g("A");
  g.problem.goal = {{55, 155}, 2.0};  // goal disc entirely inside a wall
  EXPECT_EQ(InformedRrtStar().solve(g.problem, {1000}).status, PlannerStatus::kInvalidGoal);
  Fixture h("B");
  EXPECT_EQ(InformedRrtStar().solve(h.problem, {50}).status, PlannerStatus::kBudgetSpent);
}

TEST(RrtStar, UninformedAlsoConverges) {
  Fixture f("C");
  RrtStarParams p;
  p.informed = false;
  const PlannerResult r = InformedRrtStar(p).solve(f.problem, {20000});
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
  EXPECT_LE(r.path_length_m, 1.05 * 73.0);
}

TEST(Trajectory, StraightLineFromRestMatchesClosedForm) {
  const MotionLimits lim{15.0, 15.0};
  for (double L : {3.0, 7.5, 100.0}) {
    const Path2 line = resample({{0, 0}, {L, 0}}, 0.25);
    const TimedTrajectory t = time_parameterize(line, lim);
    // s = a t^2 / 2 until v_max, then cruise.
    const double s_acc = lim.max_speed_mps * lim.max_speed_mps / (2 * lim.max_accel_mps2);
    const double expected = L <= s_acc ? std::sqrt(2 * L / lim.max_accel_mps2)
                                       : lim.max_speed_mps / lim.max_accel_mps2 + (L - s_acc) / lim.max_speed_mps;
    EXPECT_NEAR(t.duration_s(), expected, 1e-9) << L;
    const TrajectorySample mid = t.sample(expected / 2);
    EXPECT_LE(mid.v_mps.norm(), lim.max_speed_mps + 1e-9);
  }
}

TEST(RacingLine, APinnedStartLeavesAsThePathDoes) {
  // Up +z for 20 m, then hard right along +x: fairing alone cuts the corner from the start on.
  const World w = test::open_square(300);
  Path2 path;
  for (double z = 50; z < 70; z += 1) path.push_back({50, z});
  for (double x = 50; x <= 150; x += 1) path.push_back({x, 70});
  const WallClearance walls(w, 1.0);
  RacingLineParams prm;
  prm.coarse_iterations = 300;
  const Path2 free = smooth_racing_line(path, walls, walls, prm);
  prm.pin_start_m = 8.0;
  const Path2 pinned = smooth_racing_line(path, walls, walls, prm);
  ASSERT_GE(free.size(), 10u);
  ASSERT_GE(pinned.size(), 10u);
  auto leaves = [](const Path2& p) { return (p[5] - p[0]).normalized(); };
  EXPECT_LT(leaves(free).y(), 0.95);  // unpinned, the curve turns toward the corner at once
  // Pinned, it runs up +z as the path does (to within a coarse spacing of the pin's end, where
  // the coarse curve's next chord leaves the path).
  for (std::size_t i = 0; i < pinned.size() && (pinned[i] - pinned[0]).norm() <= 8.0 - 1.5; ++i)
    EXPECT_NEAR(pinned[i].x(), 50.0, 1e-9) << i;
  EXPECT_GT(leaves(pinned).y(), 0.999);
}

namespace {

/// The largest turn between consecutive segments of a polyline, in radians.
double sharpest_turn_rad(const Path2& p) {
  double worst = 0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const GroundPoint a = p[i] - p[i - 1], b = p[i + 1] - p[i];
    worst = std::max(worst, std::abs(std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b))));
  }
  return worst;
}

}  // namespace

TEST(RacingLine, APinnedStartTurnStaysOnItsArcAndTheCurveJoinsItWithoutAKink) {
  // A start turn at a car's lock (a quarter circle of 4 m radius about (54, 50)), then straight
  // along +x. Pinned, the turn is kept as the path's own points at the fine spacing (not the
  // coarse curve's 4 m chords, 0.5 m inside the arc), and the fairing holds it while it smooths
  // the rest, so the curve leaves its end with no corner.
  const World w = test::open_square(300);
  constexpr double kRadiusM = 4.0;
  const GroundPoint centre(54, 50);
  Path2 path;
  for (double a = 0; a < M_PI / 2; a += 0.25 / kRadiusM)
    path.push_back(centre + kRadiusM * GroundPoint(-std::cos(a), std::sin(a)));
  for (double x = 54; x <= 150; x += 0.25) path.push_back({x, 54});
  const WallClearance walls(w, 1.0);
  RacingLineParams prm;
  prm.coarse_iterations = 300;
  prm.pin_start_m = 5.0;
  const Path2 line = smooth_racing_line(path, walls, walls, prm);
  ASSERT_GE(line.size(), 10u);
  double along = 0;
  for (std::size_t i = 1; i < line.size() && along <= prm.pin_start_m - prm.spacing_m; ++i) {
    along += (line[i] - line[i - 1]).norm();
    EXPECT_NEAR((line[i] - centre).norm(), kRadiusM, 0.01) << i;
  }
  // The arc itself turns 0.25 rad a metre; the curve nowhere more than that.
  EXPECT_LT(sharpest_turn_rad(line), 0.3);
}

TEST(RacingLine, TheLastStepKeepsItsSmoothingWhereTheCurveStaysWithinTheLastClearance) {
  // A right-angle bend 4 m off the corner (200, 100) of a wall, 15 m arms: pulled taut, the
  // curve wraps the corner at the clearance, where projecting single points back out after the
  // last step leaves a kink.
  const World w = parse_course_terrain(
      R"({"x_low": 0, "x_high": 400, "x_N": 4, "z_low": 0, "z_high": 400, "z_N": 4,
          "traversability": [[0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]],
          "start_pos": {"x": 189, "y": 0, "z": 96}, "goal_pos": {"x": 204, "y": 0, "z": 110}})",
      "corner.json");
  Path2 path;
  for (double x = 189; x < 204; x += 1) path.push_back({x, 96});
  for (double z = 97; z < 111; z += 1) path.push_back({204, z});
  const WallClearance walls(w, 2.0), verify(w, 1.5);
  RacingLineParams prm;
  prm.clearance_m = 2.0;
  const Path2 projected = smooth_racing_line(path, walls, verify, prm);
  prm.last_clearance_m = 1.75;
  const Path2 kept = smooth_racing_line(path, walls, verify, prm);
  ASSERT_GE(projected.size(), 10u);
  ASSERT_GE(kept.size(), 10u);
  for (const GroundPoint& q : kept) EXPECT_GE(walls.distance(q, 10.0), 1.75 - 1e-9) << q.transpose();
  EXPECT_GT(sharpest_turn_rad(projected), 0.3);
  EXPECT_LT(sharpest_turn_rad(kept), 0.5 * sharpest_turn_rad(projected));
}

TEST(Trajectory, SpeedCapsHoldAtTheirPointsAndAreBrakedIntoWithinTheLimits) {
  const MotionLimits lim{30.0, 10.0, 5.0, 8.0};
  const Path2 line = resample({{0, 0}, {400, 0}}, 0.5);
  const TimedTrajectory free = time_parameterize(line, lim);
  std::vector<double> cap(line.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 400; i <= 420; ++i) cap[i] = 10.0;  // 200 m to 210 m along
  const TimedTrajectory capped = time_parameterize(line, lim, 0.0, std::nullopt, nullptr, cap);
  const auto& k = capped.knots();
  for (std::size_t i = 400; i <= 420; ++i) EXPECT_LE(k[i].v_mps.norm(), 10.0 + 1e-9) << i;
  EXPECT_GT(free.knots()[410].v_mps.norm(), 20.0);  // the cap binds: free, it is at full speed
  for (std::size_t i = 0; i < k.size(); ++i) {
    EXPECT_LE(k[i].v_mps.norm(), free.knots()[i].v_mps.norm() + 1e-9) << i;
    EXPECT_GE(k[i].a_mps2.x(), -lim.max_brake_decel_mps2 - 1e-9) << i;  // braked into, not dropped
    EXPECT_LE(k[i].a_mps2.x(), lim.max_drive_accel_mps2 + 1e-9) << i;
  }
  EXPECT_GT(capped.duration_s(), free.duration_s());
  // Past the end of the caps nothing is capped.
  const TimedTrajectory short_caps = time_parameterize(line, lim, 0.0, std::nullopt, nullptr, std::span(cap).first(10));
  EXPECT_EQ(short_caps.duration_s(), free.duration_s());
}

TEST(Trajectory, CircleSpeedIsTheFrictionLimit) {
  const double R = 10.0;
  Path2 circle;
  for (int k = 0; k <= 400; ++k) {
    const double a = 2 * M_PI * k / 400;
    circle.push_back({R * std::cos(a), R * std::sin(a)});
  }
  const std::vector<double> kappa = curvature(circle);
  for (std::size_t k = 1; k + 1 < circle.size(); ++k) EXPECT_NEAR(kappa[k], 1 / R, 1e-3);
  const MotionLimits lim{15.0, 15.0};
  const TimedTrajectory t = time_parameterize(circle, lim);
  const double v_circle = std::sqrt(lim.max_accel_mps2 * R);  // 12.2 m/s
  for (const TrajectorySample& s : t.knots()) {
    EXPECT_LE(s.v_mps.norm(), v_circle * (1 + 1e-3));
    EXPECT_LE(s.a_mps2.norm(), lim.max_accel_mps2 * 1.02);
  }
  EXPECT_NEAR(t.knots()[200].v_mps.norm(), v_circle, 0.05 * v_circle);
}

TEST(Trajectory, ResampleKeepsEndsAndSpacing) {
  const Path2 p = resample({{0, 0}, {10, 0}, {10, 7}}, 1.0);
  EXPECT_EQ(p.front(), GroundPoint(0, 0));
  EXPECT_EQ(p.back(), GroundPoint(10, 7));
  EXPECT_EQ(p.size(), 18u);
  for (std::size_t k = 1; k < p.size(); ++k) EXPECT_LE((p[k] - p[k - 1]).norm(), 1.0 + 1e-9);
}

/// RRT*'s path on a terrain and its racing line smoothed at 2.9 m, verified at 2.8 m.
struct RacingLineCase {
  Fixture f;
  PlannerResult path;
  WallClearance verify;
  Path2 line;
  explicit RacingLineCase(const std::string& letter)
      : f(letter), path(InformedRrtStar().solve(f.problem, {60000, 0.0, 3000})), verify(f.world, 2.8) {
    const WallClearance smooth_walls(f.world, 2.9);
    RacingLineParams prm;
    prm.clearance_m = 2.9;
    if (path.status == PlannerStatus::kExactSolution) line = smooth_racing_line(path.path, smooth_walls, verify, prm);
  }
};

TEST(RacingLine, StaysClearAndIsNoSlowerThanThePath) {
  const RacingLineCase c("A");
  ASSERT_EQ(c.path.status, PlannerStatus::kExactSolution);
  const Path2& line = c.line;
  const WallClearance& verify = c.verify;
  ASSERT_GT(line.size(), 10u);
  expect_free(line, verify);
  EXPECT_EQ(line.front(), c.path.path.front());
  EXPECT_EQ(line.back(), c.path.path.back());
  const MotionLimits lim{15, 14};
  EXPECT_LT(time_parameterize(line, lim).duration_s(), time_parameterize(resample(c.path.path, 1.0), lim).duration_s());
}

/// Squared curvature integrated along a line (1/m): the energy the fairing lowers.
double bending_energy(const Path2& line) {
  const std::vector<double> k = curvature(line);
  double e = 0;
  for (std::size_t i = 1; i < line.size(); ++i)
    e += 0.5 * (k[i] * k[i] + k[i - 1] * k[i - 1]) * (line[i] - line[i - 1]).norm();
  return e;
}

TEST(RacingLine, CoarseToFineFairingStaysClearKeepsTheEndsAndBendsLessThanFineAlone) {
  const RacingLineCase c("A");
  ASSERT_EQ(c.path.status, PlannerStatus::kExactSolution);
  const WallClearance smooth_walls(c.f.world, 2.9);
  RacingLineParams prm;
  prm.clearance_m = 2.9;
  prm.coarse_iterations = 300;
  const Path2 line = smooth_racing_line(c.path.path, smooth_walls, c.verify, prm);
  ASSERT_GT(line.size(), 10u);
  expect_free(line, c.verify);
  EXPECT_EQ(line.front(), c.path.path.front());
  EXPECT_EQ(line.back(), c.path.path.back());
  for (std::size_t k = 1; k < line.size(); ++k) EXPECT_NEAR((line[k] - line[k - 1]).norm(), 1.0, 0.01);
  EXPECT_LT(bending_energy(line), bending_energy(c.line)) << "the same 300 iterations at 1 m, after 300 at 4 m";
}

TEST(MinimumTimeLine, ReachesTheGoalSoonerStaysClearAndIsDeterministic) {
  const RacingLineCase c("D");
  ASSERT_EQ(c.path.status, PlannerStatus::kExactSolution);
  const Path2& line = c.line;
  const WallClearance& verify = c.verify;
  const Fixture& f = c.f;
  ASSERT_GT(line.size(), 10u);
  const MotionLimits lim{15, 14.85};
  const Path2 fast = minimum_time_line(line, verify, f.problem.goal, lim);
  ASSERT_EQ(fast.size(), line.size());
  expect_free(fast, verify);
  EXPECT_EQ(fast.front(), line.front());
  EXPECT_EQ(fast.back(), line.back());
  const double before = time_to_goal_s(time_parameterize(line, lim), f.problem.goal);
  const double after = time_to_goal_s(time_parameterize(fast, lim), f.problem.goal);
  EXPECT_LT(after, before - 0.1) << "D's racing line has room to be reshaped for time";
  EXPECT_EQ(minimum_time_line(line, verify, f.problem.goal, lim), fast);
}

TEST(MinimumTimeLine, LeavesAStraightRunAtTopSpeedAsItIs) {
  Fixture f("A");
  const WallClearance none(f.world, 0.0);
  const GroundPoint a = f.world.start_ground();
  Path2 straight;
  for (int k = 0; k <= 40; ++k) straight.push_back(a + GroundPoint(0.0, k * 1.0));  // along +z, 40 m
  const GoalDisc goal{a + GroundPoint(0.0, 50.0), 10.0};                            // entered at the line's end
  const MotionLimits lim{15, 15};
  EXPECT_EQ(minimum_time_line(straight, none, goal, lim), straight);
}

TEST(LineTimer, RetimesMovesAsAWholeTimingWouldUndoesThemAndDependsOnlyOnThePoints) {
  const RacingLineCase c("D");
  ASSERT_GT(c.line.size(), 100u);
  const GoalDisc& goal = c.f.problem.goal;
  const MotionLimits lim{15, 14.85};
  LineTimer timer(c.line, lim, goal);
  const double start = timer.time_to_goal_s();
  EXPECT_NEAR(start, time_to_goal_s(time_parameterize(c.line, lim), goal), 1e-9);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::size_t> where(0, c.line.size() - 1), span(1, 40);
  std::uniform_real_distribution<double> shift(-1.5, 1.5);
  std::size_t work = 0;
  for (int m = 0; m < 300; ++m) {
    const std::size_t first = where(rng), count = std::min(span(rng), c.line.size() - first);
    std::vector<GroundPoint> moved(timer.line().begin() + first, timer.line().begin() + first + count);
    for (GroundPoint& q : moved) q += GroundPoint(shift(rng), shift(rng));
    if (m % 3 == 0) {  // a move undone leaves no trace
      const Path2 before = timer.line();
      const double t_before = timer.time_to_goal_s();
      timer.move(first, moved);
      timer.undo();
      ASSERT_EQ(timer.line(), before) << m;
      ASSERT_EQ(timer.time_to_goal_s(), t_before) << m;
    }
    work += timer.move(first, moved);
    ASSERT_NEAR(timer.time_to_goal_s(), time_to_goal_s(time_parameterize(timer.line(), lim), goal), 1e-9) << m;
    // The same points timed from scratch: the same number, bit for bit, whatever came before.
    ASSERT_EQ(timer.time_to_goal_s(), LineTimer(timer.line(), lim, goal).time_to_goal_s()) << m;
  }
  EXPECT_LT(work, 300 * c.line.size() / 2) << "moves retime what they change, not the whole line";
  timer.move(0, c.line);
  EXPECT_EQ(timer.time_to_goal_s(), start);
  EXPECT_THROW(timer.move(c.line.size() - 1, std::vector<GroundPoint>(2)), std::out_of_range);
  timer.undo();
  EXPECT_THROW(timer.undo(), std::logic_error) << "one undo per move";
}

TEST(Trajectory, CrestsCapTheSpeedAtTheirVerticalRadius) {
  // A straight 200 m line over a crest of vertical radius 20 m between s = 90 and 110.
  const Path2 line = resample({{0, 0}, {200, 0}}, 1.0);
  GroundProfile g;
  for (const GroundPoint& p : line) {
    g.grade.push_back(0.0);
    g.vertical_curvature_per_m.push_back(p.x() > 90 && p.x() < 110 ? -1.0 / 20 : 0.0);
  }
  const MotionLimits lim{40, 15, 8, 10};
  const TimedTrajectory traj = time_parameterize(line, lim, 0.0, std::nullopt, &g);
  const double cap = std::sqrt(rules::kGravityMps2 * 20);
  double over_crest = 0, elsewhere = 0;
  for (const TrajectorySample& k : traj.knots()) {
    double& fastest = k.p_m.x() > 90 && k.p_m.x() < 110 ? over_crest : elsewhere;
    fastest = std::max(fastest, k.v_mps.norm());
  }
  EXPECT_LE(over_crest, cap + 1e-9);
  EXPECT_GT(elsewhere, cap + 5);  // the cap is local
}

TEST(Trajectory, GravityAlongTheGradeSlowsTheClimbAndLengthensTheBraking) {
  const Path2 line = resample({{0, 0}, {100, 0}}, 1.0);
  const MotionLimits lim{40, 15, 6, 10};
  auto with_grade = [&](double grade) {
    GroundProfile g;
    g.grade.assign(line.size(), grade);
    g.vertical_curvature_per_m.assign(line.size(), 0.0);
    return time_parameterize(line, lim, 0.0, 0.0, &g);
  };
  const TimedTrajectory flat = time_parameterize(line, lim, 0.0, 0.0);
  const TimedTrajectory up = with_grade(0.3), down = with_grade(-0.3);
  EXPECT_NEAR(with_grade(0.0).duration_s(), flat.duration_s(), 1e-12);
  EXPECT_GT(up.duration_s(), flat.duration_s());
  // Downhill the car gathers speed faster but must brake earlier, less hard: the speed peaks
  // earlier along the line than on the flat.
  auto peak_at = [](const TimedTrajectory& t) {
    double best = 0, at = 0;
    for (const TrajectorySample& k : t.knots())
      if (k.v_mps.norm() > best) best = k.v_mps.norm(), at = k.p_m.x();
    return at;
  };
  EXPECT_LT(peak_at(down), peak_at(flat));
  EXPECT_GT(peak_at(up), peak_at(flat));
}

TEST(Trajectory, ThreeDProfileBoundsTheThreeDSpeedAndAcceleration) {
  // Up a 30 m rise and down again over 200 m: the 3D knots respect the limits.
  const Path2 line = resample({{0, 0}, {200, 0}}, 1.0);
  std::vector<double> y;
  for (const GroundPoint& p : line) y.push_back(30 * std::exp(-std::pow((p.x() - 100) / 30, 2)));
  const TimedTrajectory t = time_parameterize_3d(line, y, {15, 15});
  ASSERT_TRUE(t.vertical());
  for (const TrajectorySample& k : t.knots()) {
    EXPECT_LE(std::hypot(k.v_mps.norm(), k.vy_mps), 15 + 1e-9);
    EXPECT_LE(std::hypot(k.a_mps2.norm(), k.ay_mps2), 15 * 1.02);  // the discrete curvature's
  }
  EXPECT_GT(t.duration_s(), time_parameterize(line, {15, 15}).duration_s());  // longer in 3D
  const TrajectorySample mid = t.sample(t.duration_s() / 2);
  EXPECT_NEAR(mid.y_m, 30, 1.0);  // halfway in time is over the top
}

TEST(Trajectory, AltitudeStaysWithinItsBoundsAndStartsAtTheRelease) {
  const Path2 line = resample({{0, 0}, {100, 0}}, 1.0);
  std::vector<double> low, high;
  for (const GroundPoint& p : line) {
    low.push_back(p.x() > 40 && p.x() < 60 ? 20.0 : 3.0);  // a block to clear
    high.push_back(p.x() > 90 ? 5.0 : 1e9);                // come down near the end
  }
  const std::vector<double> y = fair_altitude(line, low, high, 3.0);
  ASSERT_EQ(y.size(), line.size());
  EXPECT_EQ(y.front(), 3.0);
  for (std::size_t i = 1; i < y.size(); ++i) {
    EXPECT_GE(y[i], low[i]);
    EXPECT_LE(y[i], high[i]);
  }
}

TEST(AnyAnglePath, GoesRoundTheWallFreeAndTaut) {
  Fixture f("C");
  const FreeSpaceGrid grid(f.world, f.clearance, 1.0);
  const AnyAnglePath p = any_angle_path(f.clearance, grid, f.problem.start_m, f.problem.goal);
  ASSERT_TRUE(p.found);
  expect_free(p.path, f.clearance);
  EXPECT_EQ(p.path.front(), f.problem.start_m);
  EXPECT_NEAR((p.path.back() - f.problem.goal.centre_m).norm(), f.problem.goal.radius_m, 1e-9);
  EXPECT_NEAR(p.length_m, path_length_m(p.path), 1e-9);
  // Never shorter than the exact shortest path for the bare radius and, pulled taut, within a few
  // percent of it.
  const double shortest = course_reference("terrainC")->drone_shortest_path_m;
  EXPECT_GE(p.length_m, shortest);
  EXPECT_LT(p.length_m, 1.05 * shortest);
}

TEST(AnyAnglePath, NotFoundWhereTheRasterHasNoWay) {
  Fixture f("C", 30.0);  // a disc wider than any passage
  const FreeSpaceGrid grid(f.world, f.clearance, 1.0);
  EXPECT_FALSE(any_angle_path(f.clearance, grid, f.problem.start_m, f.problem.goal).found);
}

TEST(RrtStar, AGuideIsItsFirstSolutionAndIsOnlyShortened) {
  Fixture f("B");
  const FreeSpaceGrid grid(f.world, f.clearance, 1.0);
  const AnyAnglePath guide = any_angle_path(f.clearance, grid, f.problem.start_m, f.problem.goal);
  ASSERT_TRUE(guide.found);
  f.problem.guide = guide.path;
  const PlannerResult r = InformedRrtStar(RrtStarParams{}).solve(f.problem, {60000, 0, 3000});
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
  EXPECT_EQ(r.iterations, 3000);  // solved before the first sample: the budget after it is all
  EXPECT_LE(r.path_length_m, guide.length_m + 1e-9);
  expect_free(r.path, f.clearance);
  // A guide that crosses a wall is ignored.
  f.problem.guide = {f.problem.start_m, f.problem.goal.centre_m};
  const PlannerResult blind = InformedRrtStar(RrtStarParams{}).solve(f.problem, {60000, 0, 3000});
  ASSERT_EQ(blind.status, PlannerStatus::kExactSolution);
  EXPECT_GT(blind.iterations, 3000);
}

TEST(RrtStarPlanner, FindsTheShortWayRoundOnCityAndRoomMaps) {
  // Queries where sampling alone settled for a way round 45-48% longer: the drone's planner is
  // within 2% of a reference for the bare sphere (an any-angle path on a 0.5 m raster).
  const std::string dir = std::string(VEHSIM_TEST_CORPUS) + "/movingai";
  if (!std::filesystem::exists(dir + "/Paris_1_256.map")) GTEST_SKIP();
  const struct {
    const char* map;
    GroundPoint start, goal;
  } queries[] = {{"Paris_1_256.map", {1084, 100}, {1700, 340}}, {"room-64-64-8.map", {308, 508}, {260, 340}}};
  for (const auto& q : queries) {
    WorldOverrides o;
    o.movingai_cell_size_m = 8;
    o.start_m = q.start;
    o.goal_m = q.goal;
    o.goal_tolerance_m = 4;
    const World w = load_world(dir + "/" + q.map, o);
    const GoalDisc goal{q.goal, std::sqrt(4.0 * 4.0 - 3.0 * 3.0)};  // 4 m reach from 3 m up
    PathRequest req;
    req.world = &w;
    req.start = {q.start.x(), q.start.y(), 0};
    req.goal = goal;
    req.budget = {60000, 0, 3000};
    const PlannedPath planned = make_rrt_star_planner(kDroneRadiusM, kMarginM)->solve(req);
    ASSERT_EQ(planned.status, PlannerStatus::kExactSolution) << q.map;
    const WallClearance bare(w, kDroneRadiusM);
    const FreeSpaceGrid fine(w, bare, 0.5);
    const AnyAnglePath reference = any_angle_path(bare, fine, q.start, goal);
    ASSERT_TRUE(reference.found) << q.map;
    EXPECT_LT(planned.length_m, 1.02 * reference.length_m) << q.map;
  }
}
