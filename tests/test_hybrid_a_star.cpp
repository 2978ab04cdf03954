#include "test_util.hpp"
#include "vehsim/planners/hybrid_a_star.hpp"
#include "vehsim/worlds/clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace vehsim;

TEST(RectangleFree, SeparatingAxesAtTheBoundary) {
  World w;
  w.grid = {0, 40, 0, 40, 4, 4, std::vector<std::uint8_t>(16, 0)};
  w.grid.wall[1 * 4 + 1] = 1;  // [10, 20] x [10, 20]
  finish_world(w);
  const WallClearance cc(w, 0.0);
  // Axis-aligned 4 x 2 rectangle whose right edge touches x = 10 is free; a hair closer is not.
  EXPECT_TRUE(cc.rectangle_free({8.0, 15.0}, 0.0, 2.0, 1.0));
  EXPECT_FALSE(cc.rectangle_free({8.001, 15.0}, 0.0, 2.0, 1.0));
  // Rotated 45 degrees near the corner (10, 10): the rectangle's corner reaches
  // c + (2 + 1) / sqrt(2) along the diagonal.
  const double reach = 3.0 / std::sqrt(2.0);
  EXPECT_TRUE(cc.rectangle_free({10 - reach - 1e-6, 10 - reach - 1e-6}, M_PI / 4, 2.0, 1.0));
  // Diagonal reach toward the corner is the half-length along the axis (2 m): overlap when closer.
  EXPECT_FALSE(cc.rectangle_free({10 - 1.0, 10 - 1.0}, M_PI / 4, 2.0, 1.0));
  // Outside the map is wall.
  EXPECT_FALSE(cc.rectangle_free({1.0, 30.0}, 0.0, 2.0, 1.0));
  // Inflation by the checker's radius.
  const WallClearance inflated(w, 0.5);
  EXPECT_FALSE(inflated.rectangle_free({7.8, 15.0}, 0.0, 2.0, 1.0));
  EXPECT_TRUE(inflated.rectangle_free({7.5, 15.0}, 0.0, 2.0, 1.0));
}

class HybridAStarOnTerrain : public ::testing::TestWithParam<const char *> {};

TEST_P(HybridAStarOnTerrain, FeasibleForTheCar) {
  const World w = load_world(test::world_path(GetParam()));
  const CarShape car = CarParams{}.shape();
  HybridAStar planner(w, car);
  const Pose2 start{w.start_m.x(), w.start_m.z() - car.rear_axle_to_centre_m, M_PI / 2};
  const GoalDisc goal{w.goal_ground(), 9.9};
  const HybridAStarResult r = planner.solve(start, goal);
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.front().pose.x_m, start.x_m);
  EXPECT_TRUE(goal.contains(planner.centre_of(r.path.back().pose)));
  const double kappa_max = 1 / car.min_turn_radius_m();
  for (std::size_t k = 1; k < r.path.size(); ++k) {
    const Pose2 &a = r.path[k - 1].pose, &b = r.path[k].pose;
    ASSERT_TRUE(planner.pose_free(b)) << k;
    const double ds = std::hypot(b.x_m - a.x_m, b.z_m - a.z_m);
    ASSERT_GT(ds, 0.0);
    ASSERT_LE(ds, 0.25 + 1e-9);
    // The turning radius is respected: a chord ds of a circle of radius R turns the heading by
    // 2 asin(ds / 2R); no sample pair turns faster.
    ASSERT_LE(std::abs(wrap_angle(b.heading_rad - a.heading_rad)), 2 * std::asin(kappa_max * ds / 2) + 1e-9) << k;
    // Motion is along the heading (forward) or against it (reverse).
    const double along = ((b.x_m - a.x_m) * std::cos(a.heading_rad) + (b.z_m - a.z_m) * std::sin(a.heading_rad)) / ds;
    ASSERT_GT(along * r.path[k].direction, 0.9) << k;
  }
  // Determinism, and the cached goal field does not change the answer.
  const HybridAStarResult again = planner.solve(start, goal);
  ASSERT_EQ(again.path.size(), r.path.size());
  for (std::size_t k = 0; k < r.path.size(); ++k) ASSERT_EQ(again.path[k].pose.x_m, r.path[k].pose.x_m);
}

INSTANTIATE_TEST_SUITE_P(Course, HybridAStarOnTerrain, ::testing::Values("A", "B", "C", "D", "E"));

TEST(HybridAStar, ReportsInvalidStartAndUnreachableGoal) {
  const World w = load_world(test::world_path("A"));
  HybridAStar planner(w, CarParams{}.shape());
  EXPECT_EQ(planner.solve({55, 155, 0}, {w.goal_ground(), 9.9}).status, PlannerStatus::kInvalidStart);
  const Pose2 start{w.start_m.x(), w.start_m.z() - 1.6, M_PI / 2};
  EXPECT_EQ(planner.solve(start, {{55, 155}, 2.0}).status, PlannerStatus::kInvalidGoal);
}

TEST(HybridAStar, GroundSteeperThanTheCarsLimitIsClosed) {
  // 100 x 60 m: the ground rises along x at grade 1.5 between x = 40 and 46, gently elsewhere.
  World w;
  w.grid = {0, 100, 0, 60, 10, 6, std::vector<std::uint8_t>(60, 0)};
  w.has_heightfield = true;
  w.ground.x_nodes = 101;
  w.ground.z_nodes = 61;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 60; ++j) w.ground.height_m.push_back(i < 40 ? 0.1 * i : (i < 46 ? 4 + 1.5 * (i - 40) : 13.0));
  finish_world(w);
  const CarParams car;
  HybridAStar planner(w, car.shape());
  EXPECT_TRUE(planner.pose_free({20, 30, 0}));   // grade 0.1
  EXPECT_FALSE(planner.pose_free({41, 30, 0}));  // grade 1.5 under the rear axle
  EXPECT_TRUE(planner.pose_free({70, 30, 0}));   // the plateau
  const HybridAStarResult r = planner.solve({10, 30, 0}, {{80, 30}, 5});
  EXPECT_NE(r.status, PlannerStatus::kExactSolution);  // the face spans the map
}
