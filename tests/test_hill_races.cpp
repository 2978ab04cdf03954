// Racing over heightfield ground: the drone in 3D, the car on slopes and crests.
#include "test_util.hpp"
#include "vehsim/sim/physics_world.hpp"
#include "vehsim/sim/race.hpp"
#include "vehsim/vehicles/drone.hpp"
#include "vehsim/worlds/ground.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <sstream>

using namespace vehsim;

namespace {

/// A course terrain `length_m` along x and 60 m wide, open but for its border, with heights
/// h(x) sampled every 2 m along x (constant across z); start and goal on the centre line.
World ridge_world(const std::string& name, double length_m, const std::function<double(double)>& h, double start_x,
                  double goal_x) {
  const int nx = static_cast<int>(length_m / 2) + 1;
  std::ostringstream heights;
  heights << "[";
  for (int i = 0; i < nx; ++i) {
    const double y = h(length_m * i / (nx - 1));
    heights << (i ? "," : "") << "[" << y << "," << y << "," << y << "]";
  }
  heights << "]";
  const int cells_x = static_cast<int>(length_m / 10);
  std::ostringstream trav;
  trav << "[";
  for (int i = 0; i < cells_x; ++i) {
    trav << (i ? "," : "") << "[";
    for (int j = 0; j < 6; ++j) trav << (j ? "," : "") << ((i == 0 || i == cells_x - 1 || j == 0 || j == 5) ? 1 : 0);
    trav << "]";
  }
  trav << "]";
  std::ostringstream doc;
  doc << R"({"x_low": 0, "x_high": )" << length_m << R"(, "x_N": )" << cells_x
      << R"(, "z_low": 0, "z_high": 60, "z_N": 6, "traversability": )" << trav.str() << R"(, "start_pos": {"x": )"
      << start_x << R"(, "y": 0, "z": 30}, "goal_pos": {"x": )" << goal_x
      << R"(, "y": 0, "z": 30}, "heightfield": {"heights": )" << heights.str() << "}}";
  return load_world(test::write_file(test::scratch_dir("hill_races"), name + ".json", doc.str()));
}

double bump(double x, double centre_m, double height_m, double width_m) {
  const double u = (x - centre_m) / width_m;
  return height_m * std::exp(-u * u);
}

}  // namespace

TEST(HillDrone, FliesOverARidgeHigherThanItsReleaseWithoutTouchingTheGround) {
  const World w = ridge_world(
      "ridge", 300, [](double x) { return bump(x, 150, 20, 25); }, 20, 280);
  const RaceResult r = run_race(w, *RacerRegistry::global().find("drone"), RaceOptions{});
  ASSERT_TRUE(r.finished);
  EXPECT_EQ(r.collisions, 0);
  double top = 0;
  for (const StepRecord& s : r.steps) top = std::max(top, s.p_m.y());
  EXPECT_GT(top, 20 + 2.7);  // over the ridge, not through it
  EXPECT_GT(r.min_ground_clearance_m, 0.0);
  EXPECT_GT(r.climb_m, 15.0);
  EXPECT_LE(r.max_speed_mps, 15 + 1e-9);  // the course's limits on the 3D vectors
  EXPECT_LE(r.max_accel_mps2, 15 + 1e-6);
}

TEST(HillDrone, FliesDownIntoAValleyToReachAGoalOnItsFloor) {
  // Start on a 25 m plateau, goal at the bottom of a 25 m deep valley: the 10 m rule needs a descent.
  const World w = ridge_world(
      "valley", 300, [](double x) { return 25 - bump(x, 220, 25, 40); }, 20, 220);
  const RaceResult r = run_race(w, *RacerRegistry::global().find("drone"), RaceOptions{});
  ASSERT_TRUE(r.finished);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.steps.back().p_m.y(), 10.0);
  EXPECT_GT(r.min_ground_clearance_m, 0.0);
}

TEST(HillDrone, SameWorldAndSeedGiveTheSameTrajectory) {
  const World w = ridge_world(
      "ridge2", 300, [](double x) { return bump(x, 150, 12, 25); }, 20, 280);
  const Racer& drone = *RacerRegistry::global().find("drone");
  EXPECT_EQ(run_race(w, drone, RaceOptions{}).trajectory_hash, run_race(w, drone, RaceOptions{}).trajectory_hash);
}

TEST(HillDrone, TouchingTheGroundIsACollision) {
  const World w = ridge_world(
      "slope", 300, [](double x) { return 0.1 * x; }, 20, 280);
  Simulation sim(w, *make_drone_vehicle());
  for (int k = 0; k < 50 && !sim.done(); ++k) sim.step(DroneCommand{{0, 0}, -15});
  EXPECT_GE(sim.result().collisions, 1);
  EXPECT_LT(sim.result().min_ground_clearance_m, 0.01);
}

TEST(HillDrone, BulletReproducesTheCourseUpdateInThreeD) {
  const World w = ridge_world(
      "flat3d", 400, [](double) { return 0.0; }, 20, 380);
  PhysicsWorld physics(w);
  const DroneParams params;
  BulletDrone drone(physics.dynamics(), params, {200, 40.0, 30}, /*hold_altitude=*/false);
  DroneState ref{{200, 30}, {0, 0}, 40.0, 0};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-25, 25);
  for (int k = 0; k < 300; ++k) {
    const DroneCommand c{{u(rng), u(rng)}, 0.3 * u(rng)};
    drone.command(c, rules::kStepS);
    physics.step();
    ref = step_course_drone_3d(ref, c, params.max_accel_mps2, params.max_speed_mps, rules::kStepS);
    const DroneState s = drone.state();
    ASSERT_NEAR(s.vy_mps, ref.vy_mps, 1e-12) << k;
    ASSERT_NEAR(s.v_mps.x(), ref.v_mps.x(), 1e-12) << k;
    ASSERT_NEAR(s.y_m, ref.y_m, 1e-9) << k;
    ASSERT_NEAR(s.p_m.y(), ref.p_m.y(), 1e-9) << k;
  }
}
