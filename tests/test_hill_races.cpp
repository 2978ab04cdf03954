// Racing over heightfield ground: the drone in 3D, the car on slopes and crests.
#include "test_util.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/physics_world.hpp"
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
  const RaceResult r = run_race(w, *make_drone_racer(), RaceOptions{});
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
  const RaceResult r = run_race(w, *make_drone_racer(), RaceOptions{});
  ASSERT_TRUE(r.finished);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.steps.back().p_m.y(), 10.0);
  EXPECT_GT(r.min_ground_clearance_m, 0.0);
}

TEST(HillDrone, SameWorldAndSeedGiveTheSameTrajectory) {
  const World w = ridge_world(
      "ridge2", 300, [](double x) { return bump(x, 150, 12, 25); }, 20, 280);
  const auto drone_racer = make_drone_racer();
  const Racer& drone = *drone_racer;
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

namespace {

/// The shipped world made to test the limits (worlds/heightfield/generate.py).
World limits_world() { return load_world(std::string(VEHSIM_TEST_WORLDS) + "/../heightfield/limits.json"); }

/// A 60 m square walled world whose ground rises along x at `grade`, start and goal on its centre
/// line along z.
World side_slope_world(const std::string& name, double grade) {
  std::ostringstream heights;
  heights << "[";
  for (int i = 0; i <= 30; ++i) {
    heights << (i ? "," : "") << "[";
    for (int j = 0; j <= 30; ++j) heights << (j ? "," : "") << grade * 2 * i;
    heights << "]";
  }
  heights << "]";
  const std::string doc = R"({"x_low": 0, "x_high": 60, "x_N": 6, "z_low": 0, "z_high": 60, "z_N": 6,
    "traversability": [[1,1,1,1,1,1],[1,0,0,0,0,1],[1,0,0,0,0,1],[1,0,0,0,0,1],[1,0,0,0,0,1],[1,1,1,1,1,1]],
    "start_pos": {"x": 30, "y": 0, "z": 20}, "goal_pos": {"x": 30, "y": 0, "z": 45},
    "heightfield": {"heights": )" +
                          heights.str() + "}}";
  return load_world(test::write_file(test::scratch_dir("hill_races"), name + ".json", doc));
}

}  // namespace

TEST(HillCar, GradeLimitComesFromTyresEngineAndTrack) {
  const CarParams car;
  // The tyres hold mu = 1; the engine pulls 2500 N m / 0.37 m against 9810 N (sin 0.689, tan
  // 0.950); it tips at half track 1 m over a 0.47 m centre of mass (2.13). The engine binds.
  const double pull = 2500 / 0.37 / 9810;
  EXPECT_NEAR(car.max_grade(), CarParams::kGradeSafety * pull / std::sqrt(1 - pull * pull), 1e-9);
  CarParams slippery;
  slippery.tyre_friction = 0.5;
  EXPECT_NEAR(slippery.max_grade(), CarParams::kGradeSafety * 0.5, 1e-12);
  CarParams weak;
  weak.full_torque_nm = 1000;  // sin = 1000 / 0.37 / 9810 = 0.2755
  EXPECT_NEAR(weak.max_grade(), CarParams::kGradeSafety * 0.2755 / std::sqrt(1 - 0.2755 * 0.2755), 1e-3);
  EXPECT_EQ(car.shape().max_grade, car.max_grade());
}

TEST(HillCar, ClimbsTheGentleFaceAndLeavesTheSteepOneAlone) {
  const World w = limits_world();
  const RaceResult r = run_race(w, *make_car_racer(), RaceOptions{});
  ASSERT_TRUE(r.finished) << r.retired;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.climb_m, 9.0);  // up the 10 m ridge
  EXPECT_GT(r.min_ground_clearance_m, 0.0);
  int on_ramp = 0, within_travel = 0, after_landing = 0;
  const CarParams car;
  for (const StepRecord& s : r.steps) {
    if (s.p_m.x() > 62 && s.p_m.x() < 88) {
      EXPECT_GT(s.p_m.z(), 60.0) << "on the south face at t = " << s.t_s;  // the wall splits the lanes at z 50-60
      ++on_ramp;
    }
    if (s.t_s < 3) continue;  // the release drop
    ++after_landing;
    // The body origin rides about 0.15 m above the ground; the suspension moves it by its travel.
    within_travel += std::abs(s.p_m.y() - s.ground_y_m - 0.15) <= car.suspension_travel_m;
  }
  EXPECT_GT(on_ramp, 10);
  EXPECT_GE(within_travel, 0.97 * after_landing);
}

TEST(HillCar, SlowsForTheCrest) {
  // The crest of the limits world has a vertical radius of 15 m from x = 150: sqrt(g R) = 12.1 m/s.
  const RaceResult r = run_race(limits_world(), *make_car_racer(), RaceOptions{});
  ASSERT_TRUE(r.finished);
  double crest_speed = 0, top_speed = 0;
  for (const StepRecord& s : r.steps) {
    const double v = std::hypot(s.v_mps.x(), s.v_mps.z());
    if (s.p_m.x() > 150 && s.p_m.x() < 154) crest_speed = std::max(crest_speed, v);
    top_speed = std::max(top_speed, v);
  }
  EXPECT_LE(crest_speed, std::sqrt(rules::kGravityMps2 * 15) * 1.05);
  EXPECT_GT(top_speed, 25.0);  // and is fast where the ground allows
}

TEST(HillCar, AGoalRingedByCliffsIsRefusedBeforePlanning) {
  // A 12 m mesa with grade-3 sides around the goal; the drone flies up to it.
  auto mesa = [](double x) { return std::clamp(3.0 * (x - 200), 0.0, 12.0); };
  const World w = ridge_world("mesa", 300, mesa, 20, 280);
  try {
    make_car_racer()->check(w);
    FAIL() << "planned into a cliff-ringed goal";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "heightfield");
    EXPECT_NE(std::string(e.what()).find("steeper than 57%"), std::string::npos) << e.what();
  }
  const RaceResult r = run_race(w, *make_drone_racer(), RaceOptions{});
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(r.collisions, 0);
}

TEST(HillCar, ACarOnItsRoofIsOutOfTheRace) {
  // Released across a grade-2 side slope (63 degrees), it tips over.
  const World w = side_slope_world("side", 2.0);
  Simulation sim(w, *make_car_vehicle());
  while (!sim.done()) sim.step(CarCommand{});
  const RaceResult r = sim.result();
  EXPECT_EQ(r.retired, "rolled over");
  EXPECT_FALSE(r.finished);
  EXPECT_LT(r.steps.back().t_s, 20.0);  // ended when it rolled, not at the give-up time
}

TEST(HillCar, ChassisTouchingTheGroundIsACollision) {
  // Driven at a 12 m, grade-3 face: the nose hits the ground before the wheels can climb.
  const World w = ridge_world(
      "face", 300, [](double x) { return std::clamp(3.0 * (x - 80), 0.0, 12.0); }, 20, 280);
  Simulation sim(w, *make_car_vehicle());
  while (!sim.done() && sim.observation().time_s < 12) {
    const Observation& o = sim.observation();
    sim.step(CarCommand{std::clamp(2.0 * o.heading_rad, -1.0, 1.0), 1.0, 0, 0});  // hold heading +x
  }
  EXPECT_GE(sim.result().collisions, 1);
}
