#include "race_util.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/physics_world.hpp"
#include "vehsim/vehicles/drone.hpp"
#include "vehsim/worlds/course_reference.hpp"

#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

using namespace vehsim;

TEST(BulletDrone, FreeFlightIsTheCourseUpdate) {
  // An empty 400 m arena: nothing to touch within reach of 60 steps.
  World w;
  w.grid = {0, 400, 0, 400, 4, 4, std::vector<std::uint8_t>(16, 0)};
  finish_world(w);
  PhysicsWorld physics(w);
  const DroneParams params;
  BulletDrone drone(physics.dynamics(), params, {200, 3.0, 200});
  DroneState ref{{200, 200}, {0, 0}};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-25, 25);
  for (int k = 0; k < 500; ++k) {
    // Random commands, some beyond the limits, so both clips are exercised.
    const GroundPoint a(u(rng), u(rng));
    drone.command(DroneCommand{a}, rules::kStepS);
    physics.step();
    ref = step_course_drone(ref, a, params.max_accel_mps2, params.max_speed_mps, rules::kStepS);
    const DroneState s = drone.state();
    ASSERT_NEAR(s.v_mps.x(), ref.v_mps.x(), 1e-12) << k;
    ASSERT_NEAR(s.v_mps.y(), ref.v_mps.y(), 1e-12) << k;
    ASSERT_NEAR(s.p_m.x(), ref.p_m.x(), 1e-9) << k;
    ASSERT_NEAR(s.p_m.y(), ref.p_m.y(), 1e-9) << k;
    ASSERT_EQ(drone.position_m().y(), 3.0);  // altitude held exactly
  }
  EXPECT_TRUE(physics.obstacles_touching(drone.body()).empty());
}

TEST(BulletDrone, WallContactIsCountedAndPenalised) {
  // Fly straight at the border wall of terrain A (x = 60 is its inner face).
  World w = load_world(test::world_path("A"));
  PhysicsWorld physics(w);
  BulletDrone drone(physics.dynamics(), DroneParams{}, {70, 3.0, 150});
  bool touched = false;
  for (int k = 0; k < 100 && !touched; ++k) {
    drone.command(DroneCommand{{-15, 0}}, rules::kStepS);
    physics.step();
    touched = !physics.obstacles_touching(drone.body()).empty();
    if (touched) {
      EXPECT_LT(drone.position_m().x() - 60.0, 2.7 + 1e-6);
      drone.apply_collision_penalty();
    }
  }
  ASSERT_TRUE(touched);
  EXPECT_DOUBLE_EQ(drone.max_accel_mps2(), 7.5);
  EXPECT_EQ(drone.velocity_mps().norm(), 0.0);
}

class DroneRaceOnTerrain : public ::testing::TestWithParam<const char*> {};

TEST_P(DroneRaceOnTerrain, BeatsTheAchievableTimeWithoutCollisionsWithinLimits) {
  const World w = load_world(test::world_path(GetParam()));
  const auto ref = course_reference(w.name);
  ASSERT_TRUE(ref);
  for (std::uint64_t seed : {1, 2}) {
    RaceOptions opt;
    opt.seed = seed;
    const RaceResult r = run_race(w, *make_drone_racer(), opt);
    EXPECT_TRUE(r.finished);
    EXPECT_EQ(r.collisions, 0);
    EXPECT_LT(r.race_time_s, ref->best_drone_s) << w.name << " seed " << seed;
    EXPECT_GE(r.race_time_s, ref->drone_lower_bound_s) << "faster than physics allows";
    // At or below the best time known to satisfy the course's exact model.
    EXPECT_LE(r.race_time_s, ref->drone_achievable_s + 1e-9) << w.name << " seed " << seed;
    // The recorded motion obeys the course's limits at every step.
    for (const StepRecord& s : r.steps) {
      ASSERT_LE(s.v_mps.norm(), 15.0 + 1e-9) << "t " << s.t_s;
      ASSERT_LE(s.a_mps2.norm(), 15.0 + 1e-9) << "t " << s.t_s;
      ASSERT_EQ(s.p_m.y(), w.start_m.y() + 3.0);
    }
    // At the limit: the whole steps of the fastest flight leave it a hair below 15 m/s.
    EXPECT_GT(r.max_speed_mps, 0.99 * 15.0);
    // The finish is the 3D tolerance, crossed on the last step and not before.
    ASSERT_GE(r.steps.size(), 2u);
    EXPECT_LT((r.steps.back().p_m - w.goal_m).norm(), w.goal_tolerance_m);
    EXPECT_GE((r.steps[r.steps.size() - 2].p_m - w.goal_m).norm(), w.goal_tolerance_m);
    EXPECT_NEAR(r.race_time_s, (r.steps.size() - 1) * 0.02, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Course, DroneRaceOnTerrain, ::testing::Values("A", "B", "C", "D", "E"));

TEST(DroneRace, SameSeedIsBitIdentical) {
  const World w = load_world(test::world_path("E"));
  RaceOptions opt;
  opt.seed = 7;
  const RaceResult a = run_race(w, *make_drone_racer(), opt), b = run_race(w, *make_drone_racer(), opt);
  EXPECT_EQ(a.trajectory_hash, b.trajectory_hash);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.size(); ++k) ASSERT_EQ(a.steps[k].p_m, b.steps[k].p_m);
  opt.seed = 8;
  EXPECT_NE(run_race(w, *make_drone_racer(), opt).trajectory_hash, a.trajectory_hash);
}

TEST(DroneRace, CorpusTerrainsFinishOrAreRejectedCleanly) {
  test::expect_corpus_races_clean([](const World& w) { return run_race(w, *make_drone_racer(), RaceOptions{}); });
}

TEST(DroneRace, MovingAiScenariosFinishNoFasterThanTheirBoundOrAreRefused) {
  // Benchmark scenarios (start and goal cells) on a real game map at 8 m per cell: every one
  // either races without collisions into the goal or is refused before planning.
  const std::string dir = std::string(VEHSIM_TEST_CORPUS) + "/movingai";
  if (!std::filesystem::exists(dir + "/den201d.map")) GTEST_SKIP();
  const double cell_m = 8.0;
  std::ifstream scen(dir + "/den201d.map.scen");
  std::string line;
  std::getline(scen, line);  // version
  int finished = 0, refused = 0, n = 0;
  while (std::getline(scen, line) && n < 100) {
    if (line.empty() || ++n % 10 != 0) continue;  // every tenth scenario
    std::istringstream in(line);
    int bucket, w, h, sx, sy, gx, gy;
    std::string map;
    double optimal;
    in >> bucket >> map >> w >> h >> sx >> sy >> gx >> gy >> optimal;
    WorldOverrides ov;
    ov.movingai_cell_size_m = cell_m;
    ov.start_m = GroundPoint((sx + 0.5) * cell_m, (sy + 0.5) * cell_m);
    ov.goal_m = GroundPoint((gx + 0.5) * cell_m, (gy + 0.5) * cell_m);
    const World world = load_world(dir + "/den201d.map", ov);
    try {
      const RaceResult r = run_race(world, *make_drone_racer(), RaceOptions{});
      EXPECT_EQ(r.collisions, 0) << line;
      // Either at the goal no faster than its bound, or (long routes) still flying when the 150 s
      // are up.
      ASSERT_TRUE(r.lower_bound_s) << line;
      if (r.finished) {
        EXPECT_GE(r.race_time_s + 1e-9, *r.lower_bound_s) << line;  // a straight flight is at its bound
        ++finished;
      } else
        EXPECT_GT(r.path_length_m, 15.0 * 100) << line;
    } catch (const InputError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find("--"), std::string::npos) << e.what();  // names --start or --goal
    }
  }
  EXPECT_GE(finished, 5);
  RecordProperty("finished", finished);
  RecordProperty("refused", refused);
}
