// Properties over random inputs, against brute-force references: random valid worlds (walls,
// sizes, offsets, non-square cells) through the loader's cell indexing, the exact clearance query
// and the free-space raster; random trajectories through the files `run --out` writes and the
// reader `render` uses.
#include "test_util.hpp"
#include "vehsim/core/car.hpp"
#include "vehsim/planners/hybrid_a_star.hpp"
#include "vehsim/render/replay.hpp"
#include "vehsim/sim/race_io.hpp"
#include "vehsim/worlds/clearance.hpp"
#include "vehsim/worlds/free_space_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <queue>
#include <random>

namespace vehsim {
namespace {

constexpr int kWorlds = 40;
constexpr int kQueriesPerWorld = 400;
constexpr double kTieM = 1e-7;  // queries this close to a boundary are skipped (either answer is right)

/// A random valid course terrain and the cells it was written from.
struct RandomWorld {
  double x_low, x_high, z_low, z_high;
  int x_n, z_n;
  std::vector<std::vector<int>> wall;  // [i][j]
  World world;

  double dx() const { return (x_high - x_low) / x_n; }
  double dz() const { return (z_high - z_low) / z_n; }
  Box2 cell(int i, int j) const {
    return {{x_low + i * dx(), z_low + j * dz()}, {x_low + (i + 1) * dx(), z_low + (j + 1) * dz()}};
  }
};

RandomWorld random_world(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> offset(-5000, 5000), size(0.5, 25), u(0, 1);
  std::uniform_int_distribution<int> count(1, 14);
  RandomWorld r;
  r.x_n = count(rng);
  r.z_n = count(rng);
  r.x_low = offset(rng);
  r.z_low = offset(rng);
  r.x_high = r.x_low + r.x_n * size(rng);  // cells of different width and depth
  r.z_high = r.z_low + r.z_n * size(rng);
  const double density = u(rng) * 0.5;
  std::string rows;
  r.wall.assign(r.x_n, std::vector<int>(r.z_n, 0));
  for (int i = 0; i < r.x_n; ++i) {
    rows += i ? ",[" : "[";
    for (int j = 0; j < r.z_n; ++j) {
      r.wall[i][j] = u(rng) < density;
      if (j) rows += ',';
      rows += r.wall[i][j] ? "1.0" : "0.0";
    }
    rows += "]";
  }
  char head[400];
  std::snprintf(head, sizeof head,
                R"({"x_low": %.17g, "x_high": %.17g, "x_N": %d, "z_low": %.17g, "z_high": %.17g, "z_N": %d,
      "start_pos": {"x": %.17g, "y": 0, "z": %.17g}, "goal_pos": {"x": %.17g, "y": 0, "z": %.17g},
      "traversability": [)",
                r.x_low, r.x_high, r.x_n, r.z_low, r.z_high, r.z_n, r.x_low, r.z_low, r.x_high, r.z_high);
  std::string text = head;
  text.append(rows).append("]}");
  r.world = parse_course_terrain(text, "random.json");
  r.x_high = r.world.grid.x_high_m;  // the values as parsed (the text holds them exactly anyway)
  r.z_high = r.world.grid.z_high_m;
  return r;
}

/// Distance from p to the nearest wall cell or the outside of the map, by visiting every cell.
double brute_distance(const RandomWorld& r, const GroundPoint& p) {
  double d = std::min({p.x() - r.x_low, r.x_high - p.x(), p.y() - r.z_low, r.z_high - p.y()});
  if (d < 0) return 0;
  for (int i = 0; i < r.x_n; ++i)
    for (int j = 0; j < r.z_n; ++j)
      if (r.wall[i][j]) d = std::min(d, std::sqrt(distance_sq(p, r.cell(i, j))));
  return d;
}

GroundPoint random_point(const RandomWorld& r, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.05, 1.05);  // a few just outside the map
  return {r.x_low + u(rng) * (r.x_high - r.x_low), r.z_low + u(rng) * (r.z_high - r.z_low)};
}

TEST(Properties, TheLoadersCellIndexingMatchesTheCellsItWasGiven) {
  std::mt19937_64 rng(11);
  for (int k = 0; k < kWorlds; ++k) {
    const RandomWorld r = random_world(rng);
    const TerrainGrid& g = r.world.grid;
    for (int i = 0; i < r.x_n; ++i)
      for (int j = 0; j < r.z_n; ++j) {
        ASSERT_EQ(g.is_wall(i, j), r.wall[i][j] != 0) << k << ": cell " << i << "," << j;
        const GroundPoint c = g.cell_centre(i, j);
        EXPECT_EQ(g.index_x(c.x()), i);
        EXPECT_EQ(g.index_z(c.y()), j);
      }
    for (int q = 0; q < kQueriesPerWorld; ++q) {
      const GroundPoint p = random_point(r, rng);
      const int i = std::clamp(static_cast<int>(std::floor((p.x() - r.x_low) / r.dx())), 0, r.x_n - 1);
      const int j = std::clamp(static_cast<int>(std::floor((p.y() - r.z_low) / r.dz())), 0, r.z_n - 1);
      const Box2 c = r.cell(i, j);
      const double edge = std::min({std::abs(p.x() - c.min_m.x()), std::abs(p.x() - c.max_m.x()),
                                    std::abs(p.y() - c.min_m.y()), std::abs(p.y() - c.max_m.y())});
      if (edge < kTieM) continue;
      EXPECT_EQ(g.index_x(p.x()), i) << k;
      EXPECT_EQ(g.index_z(p.y()), j) << k;
      // The merged wall rectangles cover exactly the wall cells.
      const bool in_merged = std::any_of(r.world.walls.begin(), r.world.walls.end(),
                                         [&](const Box2& b) { return distance_sq(p, b) == 0; });
      EXPECT_EQ(in_merged, g.contains(p) && r.wall[i][j] != 0) << k << ": (" << p.x() << ", " << p.y() << ")";
    }
  }
}

TEST(Properties, ClearanceQueriesMatchAScanOfEveryCell) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> radius(0.0, 8.0);
  for (int k = 0; k < kWorlds; ++k) {
    const RandomWorld r = random_world(rng);
    const double rad = radius(rng), cap = 3 * rad + 1;
    const WallClearance clearance(r.world, rad);
    for (int q = 0; q < kQueriesPerWorld; ++q) {
      const GroundPoint p = random_point(r, rng);
      const double d = brute_distance(r, p);
      if (std::abs(d - rad) < kTieM) continue;
      EXPECT_EQ(clearance.point_free(p), d >= rad) << k << ": (" << p.x() << ", " << p.y() << ") r " << rad;
      if (r.world.grid.contains(p)) {
        EXPECT_NEAR(clearance.distance(p, cap), std::min(d, cap), 1e-9) << k;
      }
    }
  }
}

/// Distance from segment [a, b] to the nearest wall cell, by visiting every cell (infinity
/// when there is none).
double brute_segment_distance(const RandomWorld& r, const GroundPoint& a, const GroundPoint& b) {
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < r.x_n; ++i)
    for (int j = 0; j < r.z_n; ++j)
      if (r.wall[i][j]) d = std::min(d, std::sqrt(distance_sq(a, b, r.cell(i, j))));
  return d;
}

TEST(Properties, SegmentAndRectangleQueriesMatchAScanOfEveryCell) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> radius(0.0, 4.0), reach(0.0, 30.0), unit(0.0, 1.0), turn(-M_PI, M_PI);
  for (int k = 0; k < kWorlds; ++k) {
    const RandomWorld r = random_world(rng);
    const double rad = radius(rng);
    const WallClearance clearance(r.world, rad);
    auto inside = [&](const GroundPoint& p, double m) {
      return p.x() - r.x_low >= m + kTieM && r.x_high - p.x() >= m + kTieM && p.y() - r.z_low >= m + kTieM &&
             r.z_high - p.y() >= m + kTieM;
    };
    auto outside = [&](const GroundPoint& p, double m) {
      return p.x() - r.x_low < m - kTieM || r.x_high - p.x() < m - kTieM || p.y() - r.z_low < m - kTieM ||
             r.z_high - p.y() < m - kTieM;
    };
    for (int q = 0; q < kQueriesPerWorld; ++q) {
      // Segments: free when both ends are r inside the map and every wall cell is r away.
      const GroundPoint a = random_point(r, rng);
      const double ang = turn(rng), len = reach(rng) * unit(rng);
      const GroundPoint b = a + len * GroundPoint(std::cos(ang), std::sin(ang));
      const double d = brute_segment_distance(r, a, b);
      if (std::abs(d - rad) >= kTieM && (inside(a, rad) || outside(a, rad)) && (inside(b, rad) || outside(b, rad))) {
        const bool want = d >= rad && inside(a, rad) && inside(b, rad);
        EXPECT_EQ(clearance.segment_free(a, b), want) << k << ": segment " << q;
      }
      // Rectangles, inflated by r on every side as a rectangle: free when no wall cell overlaps
      // the inflated rectangle and its bounding box stays inside the map. Compared where the
      // answer is the same for an inflation kTieM smaller and kTieM larger.
      const GroundPoint c = random_point(r, rng);
      const double hl = 0.2 + 3 * unit(rng), hw = 0.2 + 2 * unit(rng), h = turn(rng);
      const GroundPoint u(std::cos(h), std::sin(h)), v(-u.y(), u.x());
      auto overlaps_wall = [&](double grow) {
        const double l = hl + rad + grow, w = hw + rad + grow;
        const GroundPoint corners[4] = {c + l * u + w * v, c - l * u + w * v, c - l * u - w * v, c + l * u - w * v};
        for (int e = 0; e < 4; ++e)
          if (brute_segment_distance(r, corners[e], corners[(e + 1) % 4]) == 0) return true;
        for (int i = 0; i < r.x_n; ++i)
          for (int j = 0; j < r.z_n; ++j) {
            const GroundPoint d = r.cell(i, j).centre() - c;
            if (r.wall[i][j] && std::abs(d.dot(u)) < l && std::abs(d.dot(v)) < w) return true;  // wholly inside
          }
        return false;
      };
      const double ex = std::abs(u.x()) * (hl + rad) + std::abs(v.x()) * (hw + rad);
      const double ez = std::abs(u.y()) * (hl + rad) + std::abs(v.y()) * (hw + rad);
      const double margin =
          std::min({c.x() - ex - r.x_low, r.x_high - c.x() - ex, c.y() - ez - r.z_low, r.z_high - c.y() - ez});
      const bool blocked = overlaps_wall(-kTieM);
      if (std::abs(margin) < kTieM || blocked != overlaps_wall(kTieM)) continue;
      const bool want = !blocked && margin > 0;
      EXPECT_EQ(clearance.rectangle_free(c, h, hl, hw), want) << k << ": rectangle " << q;
    }
  }
}

TEST(Properties, TheFreeSpaceRasterMarksExactlyTheCentresThatAreFree) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> radius(0.0, 6.0), cell(0.3, 4.0);
  for (int k = 0; k < kWorlds; ++k) {
    const RandomWorld r = random_world(rng);
    const double rad = radius(rng);
    const WallClearance clearance(r.world, rad);
    const FreeSpaceGrid grid(r.world, clearance, cell(rng));
    for (int ix = 0; ix < grid.nx(); ++ix)
      for (int iz = 0; iz < grid.nz(); ++iz) {
        const double d = brute_distance(r, grid.centre(ix, iz));
        if (std::abs(d - rad) < kTieM) continue;
        EXPECT_EQ(grid.free(ix, iz), d >= rad) << k << ": cell " << ix << "," << iz;
      }
  }
}

/// Textbook Dijkstra over the raster's steps with a binary heap: the reference for the bucket
/// queue of FreeSpaceGrid::distance_to_goal.
std::vector<double> heap_dijkstra(const FreeSpaceGrid& grid, const GroundPoint& goal, double radius_m) {
  std::vector<double> dist(static_cast<std::size_t>(grid.nx()) * grid.nz(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const double r = grid.goal_cells_radius_m(radius_m);
  for (int ix = 0; ix < grid.nx(); ++ix)
    for (int iz = 0; iz < grid.nz(); ++iz)
      if (grid.free(ix, iz) && (grid.centre(ix, iz) - goal).norm() <= r) {
        dist[static_cast<std::size_t>(ix) * grid.nz() + iz] = 0;
        open.push({0.0, ix * grid.nz() + iz});
      }
  while (!open.empty()) {
    const double d = open.top().first;
    const int k = open.top().second;
    open.pop();
    if (d > dist[k]) continue;
    const int ix = k / grid.nz(), iz = k % grid.nz();
    grid.for_each_step(ix, iz, [&](int jx, int jz) {
      const double step = jx != ix && jz != iz ? std::sqrt(2.0) * grid.resolution_m() : grid.resolution_m();
      const int j = jx * grid.nz() + jz;
      if (d + step < dist[j]) {
        dist[j] = d + step;
        open.push({dist[j], j});
      }
    });
  }
  return dist;
}

TEST(Properties, GoalDistancesEqualAHeapDijkstraBitForBit) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> radius(0.0, 3.0), cell(0.2, 3.0), unit(0.0, 1.0);
  for (int k = 0; k < kWorlds; ++k) {
    const RandomWorld r = random_world(rng);
    const WallClearance clearance(r.world, radius(rng));
    const FreeSpaceGrid grid(r.world, clearance, cell(rng));
    const GroundPoint goal{r.x_low + unit(rng) * (r.x_high - r.x_low), r.z_low + unit(rng) * (r.z_high - r.z_low)};
    const double goal_r = 5 * unit(rng);
    const std::vector<double> got = grid.distance_to_goal(goal, goal_r), want = heap_dijkstra(grid, goal, goal_r);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t c = 0; c < got.size(); ++c) ASSERT_EQ(got[c], want[c]) << k << ": cell " << c;
  }
}

/// Breadth-first over a built raster from the free cell nearest `start` (among the 5 x 5 around
/// its cell): the textbook reference for the reachability proofs.
bool bfs_reachable(const FreeSpaceGrid& grid, const GroundPoint& start, const GroundPoint& goal, double radius_m) {
  int cx = static_cast<int>(std::floor((start.x() - grid.centre(0, 0).x()) / grid.resolution_m() + 0.5));
  int cz = static_cast<int>(std::floor((start.y() - grid.centre(0, 0).y()) / grid.resolution_m() + 0.5));
  int s = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int ix = std::max(0, cx - 2); ix <= std::min(grid.nx() - 1, cx + 2); ++ix)
    for (int iz = std::max(0, cz - 2); iz <= std::min(grid.nz() - 1, cz + 2); ++iz)
      if (grid.free(ix, iz) && (grid.centre(ix, iz) - start).squaredNorm() < best) {
        best = (grid.centre(ix, iz) - start).squaredNorm();
        s = ix * grid.nz() + iz;
      }
  if (s < 0) return false;
  const double r = grid.goal_cells_radius_m(radius_m);
  std::vector<char> seen(static_cast<std::size_t>(grid.nx()) * grid.nz(), 0);
  std::queue<int> queue;
  queue.push(s);
  seen[s] = 1;
  while (!queue.empty()) {
    const int k = queue.front();
    queue.pop();
    const int ix = k / grid.nz(), iz = k % grid.nz();
    if ((grid.centre(ix, iz) - goal).norm() <= r) return true;
    grid.for_each_step(ix, iz, [&](int jx, int jz) {
      if (!seen[jx * grid.nz() + jz]) {
        seen[jx * grid.nz() + jz] = 1;
        queue.push(jx * grid.nz() + jz);
      }
    });
  }
  return false;
}

TEST(Properties, ReachabilityWithoutARasterAnswersAsBreadthFirstOverTheRaster) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> radius(0.0, 3.0), cell(0.2, 3.0), unit(0.0, 1.0);
  int yes = 0, no = 0;
  for (int k = 0; k < kWorlds; ++k) {
    const RandomWorld r = random_world(rng);
    const WallClearance clearance(r.world, radius(rng));
    const Box2 map = clearance.bounds();
    auto somewhere = [&] {
      return GroundPoint(map.min_m.x() + unit(rng) * map.size().x(), map.min_m.y() + unit(rng) * map.size().y());
    };
    const GroundPoint a = somewhere(), b = somewhere();
    const Box2 region = k % 2 ? map : Box2{a.cwiseMin(b), a.cwiseMax(b) + GroundPoint(1, 1)};
    auto inside = [&] {
      return GroundPoint(region.min_m.x() + unit(rng) * region.size().x(),
                         region.min_m.y() + unit(rng) * region.size().y());
    };
    const double res = cell(rng);
    const GroundPoint hole = somewhere();
    const double hole_r = map.size().maxCoeff() * unit(rng) / 6;
    const std::function<bool(const GroundPoint&)> blocked = [&](const GroundPoint& p) {
      return (p - hole).norm() < hole_r;
    };
    FreeSpaceGrid grid(r.world, clearance, res, region);
    grid.block(blocked);
    for (int q = 0; q < 20; ++q) {
      const GroundPoint start = inside(), goal = inside();
      const double goal_r = 4 * unit(rng);
      const bool want = bfs_reachable(grid, start, goal, goal_r);
      ASSERT_EQ(disc_reachable(clearance, region, res, blocked, start, goal, goal_r), want) << k << ": query " << q;
      ASSERT_EQ(grid.reachable(start, goal, goal_r), want) << k << ": query " << q;
      (want ? yes : no) += 1;
    }
  }
  EXPECT_GT(yes, kWorlds);  // both answers are a fair share
  EXPECT_GT(no, kWorlds);
}

TEST(Properties, TheCarPlannersFootprintTestIsTheExactRectangleTest) {
  // Hybrid A* answers from a raster where the footprint is surely free and falls back to the
  // exact rectangle test elsewhere: the answers must be the exact test's, everywhere.
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> unit(0.0, 1.0), heading(-M_PI, M_PI);
  const CarShape car = CarParams{}.shape();
  const HybridAStarParams params;
  long surely = 0;
  for (int k = 0; k < kWorlds; ++k) {
    const RandomWorld r = random_world(rng);
    const HybridAStar planner(r.world, car, params);
    const WallClearance exact(r.world, params.footprint_margin_m);
    for (int q = 0; q < kQueriesPerWorld; ++q) {
      const Pose2 p{r.x_low + unit(rng) * (r.x_high - r.x_low), r.z_low + unit(rng) * (r.z_high - r.z_low),
                    heading(rng)};
      const bool want = exact.rectangle_free(planner.centre_of(p), p.heading_rad, car.length_m / 2, car.width_m / 2);
      ASSERT_EQ(planner.pose_free(p), want) << k << ": pose " << p.x_m << ", " << p.z_m << ", " << p.heading_rad;
      surely += want;
    }
  }
  EXPECT_GT(surely, kWorlds * kQueriesPerWorld / 10);  // the free answers are a fair share of all
}

TEST(Properties, RandomTrajectoriesRoundTripExactlyThroughOutAndRender) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-300, 300), rows(1, 300);
  auto number = [&] { return std::ldexp(mantissa(rng), exponent(rng) / 10); };  // ~1e-9 .. 1e9
  const auto dir = test::scratch_dir("properties_roundtrip");
  for (int k = 0; k < 20; ++k) {
    RaceResult r;
    r.world = "random";
    int collisions = 0;
    for (int n = rows(rng); n > 0; --n) {
      StepRecord s;
      s.t_s = std::abs(number());
      s.p_m = {number(), number(), number()};
      s.v_mps = {number(), number(), number()};
      s.a_mps2 = {number(), number(), number()};
      collisions += mantissa(rng) > 0.8;
      s.collisions = collisions;
      s.ground_y_m = number();
      r.steps.push_back(s);
    }
    write_race_outputs(r, dir.string());
    const std::string csv = (dir / "trajectory.csv").string();
    SnapshotScene scene;
    read_trajectory_csv(csv, scene);
    ASSERT_EQ(scene.driven.size(), r.steps.size());
    std::size_t collision_points = 0;
    for (std::size_t n = 0; n < r.steps.size(); ++n) {
      const StepRecord& s = r.steps[n];
      const SnapshotScene::Sample& d = scene.driven[n];
      EXPECT_EQ(d.t_s, s.t_s) << n;
      EXPECT_EQ(d.p_m, GroundPoint(s.p_m.x(), s.p_m.z())) << n;
      EXPECT_EQ(d.y_m, s.p_m.y()) << n;
      EXPECT_EQ(d.speed_mps, std::hypot(s.v_mps.x(), s.v_mps.z())) << n;
      EXPECT_EQ(d.heading_rad, std::atan2(s.v_mps.z(), s.v_mps.x())) << n;
      if (s.collisions > (n ? r.steps[n - 1].collisions : 0)) ++collision_points;
    }
    EXPECT_EQ(scene.collisions_m.size(), collision_points);
  }
}

}  // namespace
}  // namespace vehsim
