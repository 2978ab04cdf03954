// Certified lower bounds: the exact shortest path of a vehicle's disc among the walls, timed at
// the limits from rest (the drone) or by the car's own full-throttle run. Exact against closed
// forms, never above what a fine raster search finds, the course's published drone bounds on
// A-E, and never beaten by a built-in racer.
#include "test_util.hpp"
#include "vehsim/core/drone.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/bound.hpp"
#include "vehsim/sim/racer.hpp"
#include "vehsim/worlds/course_reference.hpp"
#include "vehsim/worlds/race_checks.hpp"
#include "vehsim/worlds/shortest_disc_path.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <queue>
#include <random>

namespace {

using vehsim::Box2;
using vehsim::GoalDisc;
using vehsim::GroundPoint;

TEST(DiscBound, InAnEmptyWorldTheWayIsStraightToTheGoalsEdge) {
  const vehsim::DiscPath p = vehsim::shortest_disc_path({}, 2.7, {0, 0}, GoalDisc{{100, 0}, 10});
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.length_m, 90, 1e-9);
}

TEST(DiscBound, TheLeastTimeIsTheStepsOfTheCourseDronesOwnUpdateAtFullAcceleration) {
  // The course's update straight ahead from rest, full acceleration every step: the first step
  // that has covered the length is the least time, whatever the length.
  const vehsim::DroneParams d;
  for (const double length : {0.5, 6.0, 7.65, 90.0, 352.8, 1000.0}) {
    vehsim::DroneState s;
    long steps = 0;
    while (s.p_m.x() < length - 1e-9) {
      s = vehsim::step_course_drone(s, {d.max_accel_mps2, 0}, d.max_accel_mps2, d.max_speed_mps, vehsim::rules::kStepS);
      ++steps;
    }
    EXPECT_NEAR(vehsim::least_time_s(length, d.max_speed_mps, d.max_accel_mps2), steps * vehsim::rules::kStepS, 1e-12)
        << length;
  }
}

TEST(DiscBound, AroundOneWallItIsTwoTangentsTwoArcsAndTheWallsWidth) {
  // A wall 10 m wide and 40 m tall between start and goal; the disc's centre goes over its top:
  // tangent to the corner circle, around it, along the top r above it, around, tangent down.
  const double r = 2;
  const vehsim::DiscPath p = vehsim::shortest_disc_path({Box2{{-5, -20}, {5, 20}}}, r, {-50, 0}, GoalDisc{{50, 0}, 0});
  ASSERT_TRUE(p.found);
  const double d = std::hypot(45, 20);
  const double climb = std::atan2(20, 45) + std::asin(r / d);  // the tangent's heading above level
  EXPECT_NEAR(p.length_m, 2 * (std::sqrt(d * d - r * r) + r * climb) + 10, 1e-6);
  for (const GroundPoint& q : p.points) {  // clear of the wall by the radius, everywhere
    const double dx = std::max({-5 - q.x(), 0.0, q.x() - 5}), dz = std::max({-20 - q.y(), 0.0, q.y() - 20});
    EXPECT_GE(std::hypot(dx, dz), r - 1e-6);
  }
}

TEST(DiscBound, AStartInsideAGrownWallHasNoPath) {
  EXPECT_FALSE(vehsim::shortest_disc_path({Box2{{0, 0}, {10, 10}}}, 2.7, {11, 5}, GoalDisc{{50, 50}, 5}).found);
}

/// The shortest 8-neighbour path over a raster of free cell centres, each step checked: a path
/// the disc can take, so never shorter than the exact shortest one.
double raster_path_m(const std::vector<Box2>& walls, double r, GroundPoint start, GoalDisc goal, double cell_m) {
  const int n = static_cast<int>(std::ceil(200 / cell_m));
  auto at = [&](int i, int j) { return GroundPoint(-100 + cell_m * i, -100 + cell_m * j); };
  auto free = [&](const GroundPoint& p) {
    for (const Box2& b : walls) {
      const double dx = std::max({b.min_m.x() - p.x(), 0.0, p.x() - b.max_m.x()});
      const double dz = std::max({b.min_m.y() - p.y(), 0.0, p.y() - b.max_m.y()});
      if (std::hypot(dx, dz) < r) return false;
    }
    return true;
  };
  std::vector<double> dist(static_cast<std::size_t>(n) * n, INFINITY);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int si = static_cast<int>(std::round((start.x() + 100) / cell_m)),
            sj = static_cast<int>(std::round((start.y() + 100) / cell_m));
  dist[si * n + sj] = (at(si, sj) - start).norm();
  open.push({dist[si * n + sj], si * n + sj});
  while (!open.empty()) {
    const auto [d, k] = open.top();
    open.pop();
    if (d > dist[k]) continue;
    const GroundPoint p = at(k / n, k % n);
    if ((p - goal.centre_m).norm() <= goal.radius_m) return d;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const int i = k / n + di, j = k % n + dj;
        if ((di == 0 && dj == 0) || i < 0 || j < 0 || i >= n || j >= n) continue;
        const GroundPoint q = at(i, j);
        if (!free(q) || !free(0.5 * (p + q))) continue;
        const double nd = d + (q - p).norm();
        if (nd < dist[i * n + j]) dist[i * n + j] = nd, open.push({nd, i * n + j});
      }
  }
  return INFINITY;
}

TEST(DiscBound, OnRandomWorldsItIsNeverLongerThanARasterSearchsPath) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-80, 80), size(2, 30);
  int compared = 0;
  for (int world = 0; world < 200; ++world) {
    std::vector<Box2> walls;
    for (int k = 0; k < 8; ++k) {
      const GroundPoint c(coord(rng), coord(rng));
      const GroundPoint half(size(rng) / 2, size(rng) / 2);
      walls.push_back({c - half, c + half});
    }
    const GroundPoint start(-90, coord(rng));
    const GoalDisc goal{{90, coord(rng)}, 5};
    const vehsim::DiscPath exact = vehsim::shortest_disc_path(walls, 2.0, start, goal);
    const double raster = raster_path_m(walls, 2.0, start, goal, 1.0);
    if (!exact.found) {
      EXPECT_FALSE(std::isfinite(raster)) << "world " << world;
      continue;
    }
    if (!std::isfinite(raster)) continue;  // the raster's cells can close a gap the disc fits through
    EXPECT_LE(exact.length_m, raster + 1.5) << "world " << world;  // the raster starts a cell away
    EXPECT_GE(exact.length_m, (goal.centre_m - start).norm() - goal.radius_m - 1e-9) << "world " << world;
    ++compared;
  }
  EXPECT_GE(compared, 130);
}

TEST(DiscBound, OnTheCourseTerrainsItIsThePublishedBound) {
  const vehsim::DroneParams drone;
  for (const char* letter : {"A", "B", "C", "D", "E"}) {
    const vehsim::World w = vehsim::load_world(vehsim::test::world_path(letter));
    const GoalDisc goal{w.goal_ground(),
                        vehsim::goal_radius_in_plane_m(w, vehsim::height_at_goal_m(w, vehsim::rules::kReleaseHeightM))};
    const vehsim::DiscPath p = vehsim::shortest_disc_path(w.walls, drone.radius_m, w.start_ground(), goal);
    ASSERT_TRUE(p.found) << letter;
    const double bound_s = vehsim::least_time_s(p.length_m, drone.max_speed_mps, drone.max_accel_mps2);
    const std::optional<vehsim::CourseReference> ref = vehsim::course_reference(w.name);
    ASSERT_TRUE(ref) << letter;
    EXPECT_NEAR(bound_s, ref->drone_lower_bound_s, 0.005 * ref->drone_lower_bound_s) << letter;
  }
}

/// A city of `n` x `n` blocks, each of 2 x 2 touching boxes (so that a block's inner corners are
/// not corners of the union), streets `street_m` wide between them, some blocks missing.
std::vector<Box2> city(int n, double block_m, double street_m, std::mt19937& rng) {
  std::vector<Box2> walls;
  std::bernoulli_distribution missing(0.15);
  const double half = block_m / 2;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (missing(rng)) continue;
      const GroundPoint corner(i * (block_m + street_m), j * (block_m + street_m));
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const GroundPoint lo = corner + GroundPoint(a * half, b * half);
          walls.push_back({lo, lo + GroundPoint(half, half)});
        }
    }
  return walls;
}

TEST(DiscBound, AmongManyWallsTheGrowingGraphFindsThePathOfTheGraphOverAllOfThem) {
  std::mt19937 rng(3);
  for (int world = 0; world < 6; ++world) {
    const std::vector<Box2> walls = city(9, 20, 8 + world, rng);  // 4 boxes a block: up to 324 walls
    const double far = 9 * (28 + world);
    const GroundPoint start(-10, 5 + 7 * world);
    const GoalDisc goal{{far + 5, far - 9 * world}, 4};
    vehsim::DiscPathOptions one_graph;
    one_graph.all_walls_at_once = walls.size();
    vehsim::DiscPathOptions growing;
    growing.all_walls_at_once = 0;
    const vehsim::DiscPath all = vehsim::shortest_disc_path(walls, 2.7, start, goal, one_graph);
    const vehsim::DiscPath grown = vehsim::shortest_disc_path(walls, 2.7, start, goal, growing);
    ASSERT_TRUE(all.found) << "world " << world;
    ASSERT_TRUE(grown.found) << "world " << world;
    EXPECT_TRUE(grown.exact) << "world " << world;
    EXPECT_NEAR(grown.length_m, all.length_m, 1e-9) << "world " << world;
    // Cut short, the path is among fewer walls: no longer, and said to be inexact.
    vehsim::DiscPathOptions small = growing;
    small.max_graph_walls = 8;
    const vehsim::DiscPath cut = vehsim::shortest_disc_path(walls, 2.7, start, goal, small);
    ASSERT_TRUE(cut.found) << "world " << world;
    EXPECT_FALSE(cut.exact) << "world " << world;
    EXPECT_LE(cut.length_m, all.length_m + 1e-9) << "world " << world;
  }
}

TEST(EnergyBound, FromRestWithoutADropItIsTheRampOfTheDriveAcceleration) {
  vehsim::VehicleLimits m;
  m.max_drive_accel_mps2 = 7, m.max_speed_mps = 1e9;
  const double t = vehsim::least_time_by_energy_s(300, m, 0);
  EXPECT_NEAR(t, std::sqrt(2 * 300 / 7.0) - vehsim::rules::kStepS, 1e-3);
  EXPECT_LE(t, std::sqrt(2 * 300 / 7.0) - vehsim::rules::kStepS);  // never above the closed form
}

TEST(EnergyBound, ADropAddsItsSpeedAndTheCapHoldsItBack) {
  vehsim::VehicleLimits m;
  m.max_drive_accel_mps2 = 7, m.max_speed_mps = 1e9;
  const double g = vehsim::rules::kGravityMps2, h = 20, a = 7, length = 300;
  // v^2 = 2 g h + 2 a s: t = (sqrt(2 g h + 2 a L) - sqrt(2 g h)) / a.
  const double closed = (std::sqrt(2 * g * h + 2 * a * length) - std::sqrt(2 * g * h)) / a;
  EXPECT_NEAR(vehsim::least_time_by_energy_s(length, m, h), closed - vehsim::rules::kStepS, 1e-3);
  m.max_speed_mps = 30;  // reached after (900 - 2 g h) / (2 a) m, then held
  const double ramp_m = (900 - 2 * g * h) / (2 * a);
  const double capped = (30 - std::sqrt(2 * g * h)) / a + (length - ramp_m) / 30;
  EXPECT_NEAR(vehsim::least_time_by_energy_s(length, m, h), capped - vehsim::rules::kStepS, 1e-3);
}

TEST(EnergyBound, OnFlatGroundTheCarsOwnRunIsNeverFasterThanItsEnergyAllows) {
  const auto car = vehsim::make_car_racer();
  const vehsim::VehicleLimits m = car->vehicle().vehicle_limits();
  const vehsim::StraightRun run = vehsim::full_throttle_run(car->vehicle(), 1500);
  const double release_drop_m = vehsim::rules::kReleaseHeightM + 2 * m.centre_slack_m;
  for (const double length : {5.0, 20.0, 100.0, 400.0, 1400.0})
    EXPECT_GE(run.time_to_cover_s(length), vehsim::least_time_by_energy_s(length, m, release_drop_m)) << length;
}

TEST(BoundCache, ABoundIsComputedOncePerWorldAndVehicle) {
  const auto drone = vehsim::make_drone_racer();
  const auto car = vehsim::make_car_racer();
  vehsim::World w = vehsim::load_world(vehsim::test::world_path("C"));
  vehsim::BoundCache cache;
  const vehsim::RaceBound first = cache.get(w, drone->vehicle());
  EXPECT_EQ(cache.get(w, drone->vehicle()).lower_bound_s, first.lower_bound_s);
  EXPECT_EQ(cache.computed(), 1u);
  cache.get(w, car->vehicle());
  EXPECT_EQ(cache.computed(), 2u);
  w.walls.push_back({{-1000, -1000}, {-999, -999}});  // another world: computed afresh
  cache.get(w, drone->vehicle());
  EXPECT_EQ(cache.computed(), 3u);
  EXPECT_EQ(vehsim::race_bound(w, drone->vehicle()).lower_bound_s, first.lower_bound_s);  // a wall far off
}

/// A course terrain of random size, cells (not square), offset and walls (border walls, then a
/// few random blocks), with its start and goal in opposite corners.
vehsim::World random_course_world(std::mt19937& rng) {
  std::uniform_int_distribution<int> cells(12, 24), blocks(2, 6), pick(1, 1000);
  std::uniform_real_distribution<double> cell_m(6, 14), offset(-200, 200);
  const int nx = cells(rng), nz = cells(rng);
  const double dx = cell_m(rng), dz = cell_m(rng), x0 = offset(rng), z0 = offset(rng);
  std::vector<std::vector<int>> t(nx, std::vector<int>(nz, 0));
  for (int i = 0; i < nx; ++i) t[i][0] = t[i][nz - 1] = 1;
  for (int j = 0; j < nz; ++j) t[0][j] = t[nx - 1][j] = 1;
  for (int b = blocks(rng); b > 0; --b) {
    const int i = 3 + pick(rng) % (nx - 6), j = 3 + pick(rng) % (nz - 6);
    for (int k = 0; k < 1 + pick(rng) % 4; ++k) t[i + (pick(rng) % 2)][j + k < nz - 3 ? j + k : j] = 1;
  }
  nlohmann::json doc = {{"x_low", x0}, {"x_high", x0 + nx * dx}, {"x_N", nx}, {"z_low", z0}, {"z_high", z0 + nz * dz},
                        {"z_N", nz},   {"traversability", t}};
  doc["start_pos"] = {{"x", x0 + 1.5 * dx}, {"y", 0}, {"z", z0 + 1.5 * dz}};
  doc["goal_pos"] = {{"x", x0 + (nx - 1.5) * dx}, {"y", 0}, {"z", z0 + (nz - 1.5) * dz}};
  return vehsim::parse_course_terrain(doc.dump(), "random.json");
}

TEST(DiscBound, OnRandomWorldsNoMinimumTimeFlightOfTheBuiltInDroneIsFasterThanItsBound) {
  std::mt19937 rng(11);
  const auto drone = vehsim::make_drone_racer();
  int planned = 0;
  for (int world = 0; world < 100; ++world) {
    const vehsim::World w = random_course_world(rng);
    vehsim::RaceOptions opt;
    opt.planner_threads = 1;
    std::unique_ptr<vehsim::RacePlan> plan;
    try {
      plan = vehsim::make_race_plan(w, *drone, opt);
    } catch (const vehsim::InputError&) {
      continue;  // a start in a wall, or no way
    }
    const vehsim::RaceBound b = vehsim::race_bound(w, drone->vehicle());
    ASSERT_TRUE(b.lower_bound_s) << "world " << world;
    ASSERT_FALSE(plan->trajectory.empty()) << "world " << world;
    EXPECT_GE(plan->trajectory.duration_s(), *b.lower_bound_s - vehsim::rules::kStepS) << "world " << world;
    ++planned;
  }
  EXPECT_GE(planned, 60);
}

TEST(DiscBound, OnTheCourseTerrainsTheCarsDiscPathIsThePublishedCarDistance) {
  // The course's car distances, behind vehsim_car_bound's table: a 1.2 m disc, 10 m goal radius.
  for (const char* letter : {"A", "B", "C", "D", "E"}) {
    const vehsim::World w = vehsim::load_world(vehsim::test::world_path(letter));
    const vehsim::DiscPath p =
        vehsim::shortest_disc_path(w.walls, 1.2, w.start_ground(), GoalDisc{w.goal_ground(), 10.0});
    ASSERT_TRUE(p.found) << letter;
    EXPECT_NEAR(p.length_m, vehsim::course_reference(w.name)->car_shortest_path_m, 0.1) << letter;
  }
}

}  // namespace

TEST(DiscBound, NoBuiltInRaceOfTheShippedWorldsBeatsItsBound) {
  const vehsim::test::CommandRun r = vehsim::test::run_command(vehsim::test::command_line(VEHSIM_BIN, "race --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json races = nlohmann::json::parse(r.out);
  ASSERT_GE(races.size(), 16u);  // the course terrains and the heightfield worlds, drone and car
  for (const auto& race : races) {
    const std::string what = race["world"].get<std::string>() + " " + race["racer"].get<std::string>();
    ASSERT_TRUE(race["lower_bound_s"].is_number()) << what;  // every world and vehicle has one
    EXPECT_GE(race["race_time_s"].get<double>(), race["lower_bound_s"].get<double>()) << what;
    EXPECT_GE(race["gap"].get<double>(), 1.0) << what;
  }
}

TEST(TimeSplit, ThePartsAddUpToTheRaceTimeForBothVehiclesAndAPluginRacer) {
  const std::string plugin = std::string(VEHSIM_TEST_PLUGIN_DIR) + "/libvehsim_test_good_plugin.so";
  for (const std::string racer : {"drone", "car", "test-soft-drone"}) {
    const vehsim::test::CommandRun r = vehsim::test::run_command(vehsim::test::command_line(
        VEHSIM_BIN,
        "run --world " + vehsim::test::world_path("C") + " --plugin " + plugin + " --racer " + racer + " --json"));
    ASSERT_EQ(r.status, 0) << racer << ": " << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j["time_tracking_s"].is_number()) << racer;
    if (racer != "test-soft-drone") {
      EXPECT_TRUE(j["time_plan_s"].is_number()) << racer;  // both built-in racers time their plans
    }
    const double plan = j["time_plan_s"].is_number() ? j["time_plan_s"].get<double>() : 0.0;
    EXPECT_NEAR(plan + j["time_tracking_s"].get<double>() + j["time_collisions_s"].get<double>(),
                j["race_time_s"].get<double>(), 1e-12)
        << racer;
    EXPECT_EQ(j["time_collisions_s"].get<double>(), 0.0) << racer;  // no collisions
  }
}
