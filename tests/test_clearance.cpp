#include "test_util.hpp"
#include "vehsim/worlds/clearance.hpp"
#include "vehsim/worlds/free_space_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace vehsim;

TEST(SegmentBoxDistance, ExactAtTheBoundary) {
  const Box2 b{{0, 0}, {10, 4}};
  // Horizontal segment 2.7 m above the top face: distance exactly 2.7.
  EXPECT_DOUBLE_EQ(std::sqrt(distance_sq(GroundPoint(-5, 6.7), GroundPoint(15, 6.7), b)), 2.7);
  // Passing a corner diagonally: closest approach is the corner's distance to the line.
  // Line x + z = 18 past the corner (10, 4), whose x + z = 14: distance 4 / sqrt(2).
  EXPECT_NEAR(std::sqrt(distance_sq(GroundPoint(14, 4), GroundPoint(10, 8), b)), 4 / std::sqrt(2.0), 1e-12);
  // Beyond a face the endpoint decides: (12, 0) is 2 m from the face x = 10.
  EXPECT_DOUBLE_EQ(std::sqrt(distance_sq(GroundPoint(12, 0), GroundPoint(16, -4), b)), 2.0);
  // Crossing and touching give zero.
  EXPECT_EQ(distance_sq(GroundPoint(-1, 2), GroundPoint(11, 2), b), 0.0);
  EXPECT_EQ(distance_sq(GroundPoint(10, 5), GroundPoint(10, 7), b) > 0, true);
  EXPECT_EQ(distance_sq(GroundPoint(10, 4), GroundPoint(12, 9), b), 0.0);
}

TEST(WallClearance, FreeIffDistanceAtLeastRadius) {
  World w;
  w.grid = {0, 40, 0, 40, 4, 4, std::vector<std::uint8_t>(16, 0)};
  w.grid.wall[1 * 4 + 1] = 1;  // cell (1, 1): [10, 20] x [10, 20]
  finish_world(w);
  const WallClearance cc(w, 2.0);
  // Exactly 2 m from the box's right face, and 2 m + a hair from it.
  EXPECT_TRUE(cc.point_free({22.0, 15.0}));
  EXPECT_FALSE(cc.point_free({21.999999, 15.0}));
  EXPECT_TRUE(cc.segment_free({22.0, 5.0}, {22.0, 35.0}));
  EXPECT_FALSE(cc.segment_free({21.99, 5.0}, {21.99, 35.0}));
  // Corner: distance to (20, 20) along the diagonal.
  const double s = 2.0 / std::sqrt(2.0);
  EXPECT_TRUE(cc.point_free({20 + s + 1e-12, 20 + s + 1e-12}));
  EXPECT_FALSE(cc.point_free({20 + s - 1e-9, 20 + s - 1e-9}));
  // The map edge counts as wall.
  EXPECT_TRUE(cc.point_free({2.0, 30.0}));
  EXPECT_FALSE(cc.point_free({1.99, 30.0}));
  EXPECT_FALSE(cc.segment_free({30, 30}, {30, 41}));
}

TEST(WallClearance, AgreesWithBruteForce) {
  for (const char* letter : {"A", "B", "E"}) {
    const World w = load_world(test::world_path(letter));
    const double r = 2.7;
    const WallClearance cc(w, r);
    const Box2 bb = cc.bounds();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> ux(bb.min_m.x(), bb.max_m.x()), uz(bb.min_m.y(), bb.max_m.y());
    std::uniform_real_distribution<double> len(0, 60);
    int free_count = 0;
    for (int k = 0; k < 20000; ++k) {
      const GroundPoint a(ux(rng), uz(rng));
      const double ang = len(rng), l = len(rng);
      const GroundPoint b = a + l * GroundPoint(std::cos(ang), std::sin(ang));
      bool brute = true;
      for (const GroundPoint* p : {&a, &b})
        brute &= p->x() >= bb.min_m.x() + r && p->x() <= bb.max_m.x() - r && p->y() >= bb.min_m.y() + r &&
                 p->y() <= bb.max_m.y() - r;
      for (const Box2& box : w.walls) brute &= distance_sq(a, b, box) >= r * r;
      ASSERT_EQ(cc.segment_free(a, b), brute) << letter << " " << a.transpose() << " -> " << b.transpose();
      free_count += brute;
      // Distance query against brute force too.
      double best = std::min({a.x() - bb.min_m.x(), bb.max_m.x() - a.x(), a.y() - bb.min_m.y(), bb.max_m.y() - a.y()});
      for (const Box2& box : w.walls) best = std::min(best, std::sqrt(distance_sq(a, box)));
      best = std::max(best, 0.0);
      ASSERT_NEAR(cc.distance(a, 1e9), best, 1e-9);
      // Capped as the fairing asks (the clearance, a band and a step): the nearer of the two.
      ASSERT_NEAR(cc.distance(a, 4.5), std::min(best, 4.5), 1e-9);
    }
    EXPECT_GT(free_count, 1000);  // the sample was not trivially all blocked
  }
}

TEST(FreeSpaceGrid, ReachabilityAndDistances) {
  const World w = load_world(test::world_path("A"));
  const WallClearance cc(w, 2.7);
  const FreeSpaceGrid grid(w, cc, 0.5);
  EXPECT_TRUE(grid.reachable(w.start_ground(), w.goal_ground(), 9.5));
  const auto dist = grid.distance_to_goal(w.goal_ground(), 9.5);
  int ix, iz;
  ASSERT_TRUE(grid.cell_of(w.start_ground(), &ix, &iz));
  const double d = dist[static_cast<std::size_t>(ix) * grid.nz() + iz];
  // Grid distance is within octile distortion (<= 8.3%) of the exact 352.8 m, and above the
  // straight-line gap.
  EXPECT_GT(d, 352.8 * 0.97);
  EXPECT_LT(d, 352.8 * 1.09);
}
