// The car on rough ground: where its body meets the ground (worlds/chassis.hpp), and whole races
// over rough terrains of the kind real heightmaps hold, made here: fractal noise at 1 m, steps,
// a washboard and potholes.
#include "test_util.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/worlds/chassis.hpp"
#include "vehsim/worlds/ground.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>

using namespace vehsim;

namespace {

/// A square world `side_m` across with heights h(x, z) every metre, walls round it, the start
/// and goal given.
World rough_world(const std::string& name, int side_m, const std::function<double(double, double)>& h,
                  GroundPoint start, GroundPoint goal) {
  std::ostringstream heights;
  heights << "[";
  for (int i = 0; i <= side_m; ++i) {
    heights << (i ? "," : "") << "[";
    for (int j = 0; j <= side_m; ++j) heights << (j ? "," : "") << h(i, j);
    heights << "]";
  }
  heights << "]";
  const int cells = side_m / 10;
  std::ostringstream trav;
  trav << "[";
  for (int i = 0; i < cells; ++i) {
    trav << (i ? "," : "") << "[";
    for (int j = 0; j < cells; ++j)
      trav << (j ? "," : "") << ((i == 0 || i == cells - 1 || j == 0 || j == cells - 1) ? 1 : 0);
    trav << "]";
  }
  trav << "]";
  std::ostringstream doc;
  doc << R"({"x_low": 0, "x_high": )" << side_m << R"(, "x_N": )" << cells << R"(, "z_low": 0, "z_high": )" << side_m
      << R"(, "z_N": )" << cells << R"(, "traversability": )" << trav.str() << R"(, "start_pos": {"x": )" << start.x()
      << R"(, "y": 0, "z": )" << start.y() << R"(}, "goal_pos": {"x": )" << goal.x() << R"(, "y": 0, "z": )" << goal.y()
      << R"(}, "heightfield": {"heights": )" << heights.str() << "}}";
  return load_world(test::write_file(test::scratch_dir("rough_ground"), name + ".json", doc.str()));
}

/// Smooth value noise on a lattice `cell_m` apart, in [-1, 1], from a hash of the lattice point.
double value_noise(double x, double z, double cell_m, unsigned seed) {
  auto lattice = [&](long i, long j) {
    unsigned long n =
        static_cast<unsigned long>(i * 73856093L) ^ static_cast<unsigned long>(j * 19349663L) ^ (seed * 83492791UL);
    n = ((n ^ (n >> 13)) * 1274126177UL) & 0xFFFFFFFFUL;
    return static_cast<double>(n & 0xFFFF) / 32767.5 - 1.0;
  };
  const double u = x / cell_m, v = z / cell_m;
  const long i = static_cast<long>(std::floor(u)), j = static_cast<long>(std::floor(v));
  const double fu = u - i, fv = v - j, su = fu * fu * (3 - 2 * fu), sv = fv * fv * (3 - 2 * fv);
  const double a = lattice(i, j) + su * (lattice(i + 1, j) - lattice(i, j));
  const double b = lattice(i, j + 1) + su * (lattice(i + 1, j + 1) - lattice(i, j + 1));
  return a + sv * (b - a);
}

/// Fractal noise: octaves from 32 m down to 2 m, each half the last's wavelength and amplitude.
double fractal(double x, double z, double amplitude_m, unsigned seed) {
  double h = 0;
  for (int k = 0; k < 5; ++k) h += amplitude_m * std::pow(0.5, k) * value_noise(x, z, 32.0 / (1 << k), seed + k);
  return h;
}

/// The share of the samples of h steeper than `grade` to their neighbours along x and z.
double steep_share(int side_m, const std::function<double(double, double)>& h, double grade) {
  int steep = 0, all = 0;
  for (int i = 0; i < side_m; ++i)
    for (int j = 0; j < side_m; ++j, ++all) steep += std::hypot(h(i + 1, j) - h(i, j), h(i, j + 1) - h(i, j)) > grade;
  return static_cast<double>(steep) / all;
}

const CarUnderbody kBody = CarParams{}.underbody();

}  // namespace

TEST(Chassis, OnFlatGroundTheUndersideKeepsItsRestClearance) {
  const World w = rough_world("flat", 40, [](double, double) { return 1.5; }, {10, 20}, {30, 20});
  const ChassisFit fit = chassis_fit(w, kBody, {20, 20, 0.7});
  EXPECT_NEAR(fit.clearance_m, kBody.rest_clearance_m, 1e-9);
  EXPECT_NEAR(fit.compression_m, 0, 1e-9);
  EXPECT_NEAR(fit.twist_m, 0, 1e-9);
  // The course car's underside: 0.4 m above its body origin, the wheels 0.15 m below it at rest.
  EXPECT_NEAR(kBody.rest_clearance_m, 0.54, 0.01);
}

TEST(Chassis, ARidgeBetweenTheAxlesTakesItsHeightOffTheClearance) {
  // A ridge 0.3 m high and 2 m wide at x = 21.4, between the axles of a car whose rear axle is at x = 20.
  const World w = rough_world(
      "ridge", 40, [](double x, double) { return std::max(0.0, 0.3 - 0.3 * std::abs(x - 21.0)); }, {10, 20}, {30, 20});
  const ChassisFit fit = chassis_fit(w, kBody, {19.6, 20, 0});  // the wheels at 19.6 and 22.47, on the flat
  EXPECT_NEAR(fit.clearance_m, kBody.rest_clearance_m - 0.3, 0.02);
  EXPECT_NEAR(fit.lowest_m.x(), 21.0, 0.3);
  // A ridge higher than the clearance comes through the underside: breakover.
  const World high =
      rough_world("high_ridge", 40, [](double x, double) { return std::max(0.0, 0.8 - 0.8 * std::abs(x - 21.0)); },
                  {10, 20}, {30, 20});
  EXPECT_LT(chassis_fit(high, kBody, {19.6, 20, 0}).clearance_m, 0);
}

TEST(Chassis, AStepAheadMeetsTheNoseBeforeTheFrontWheels) {
  // A 1 m step from x = 23 to 24 (the samples are a metre apart): under the front overhang (to
  // 23.85) but ahead of the front wheels (22.87).
  const World w = rough_world("step", 40, [](double x, double) { return x >= 24 ? 1.0 : 0.0; }, {10, 20}, {35, 20});
  const ChassisFit fit = chassis_fit(w, kBody, {20, 20, 0});
  EXPECT_LT(fit.clearance_m, 0);
  EXPECT_GT(fit.lowest_m.x(), 23.0);
  // Backing onto it, the tail meets it the same way (departure); turned along it, the body is clear.
  EXPECT_LT(chassis_fit(w, kBody, {23.2, 20, M_PI}).clearance_m, 0);
  EXPECT_GT(chassis_fit(w, kBody, {21, 16, M_PI / 2}).clearance_m, 0.5);
}

TEST(Chassis, AWheelOnABumpCompressesAndTwistsTheSuspension) {
  // A 0.15 m bump under the front left wheel only.
  const World w =
      rough_world("bump", 40, [](double x, double z) { return std::hypot(x - 22.87, z - 21) < 0.8 ? 0.15 : 0.0; },
                  {10, 20}, {30, 20});
  const ChassisFit fit = chassis_fit(w, kBody, {20, 20, 0});
  EXPECT_NEAR(fit.twist_m, 0.15 / 4, 0.01);  // the plane through three wheels on the flat and one up
  EXPECT_NEAR(fit.compression_m, 0.15 / 4, 0.01);
}

TEST(RoughGround, TheCarFinishesRoughTerrainsWithItsChassisOffTheGround) {
  struct Terrain {
    const char* name;
    std::function<double(double, double)> h;
  };
  const Terrain terrains[] = {
      {"fractal", [](double x, double z) { return fractal(x, z, 2.0, 11); }},
      {"washboard_potholes",
       [](double x, double z) {
         double h = fractal(x, z, 1.5, 23) + 0.1 * std::sin(2 * M_PI * x / 2.5);
         for (const GroundPoint& c : {GroundPoint(50, 45), GroundPoint(70, 75), GroundPoint(90, 60)})
           if (const double d = (GroundPoint(x, z) - c).norm(); d < 1.5) h -= 0.4 * std::cos(0.5 * M_PI * d / 1.5);
         return h;
       }},
      {"steps",  // a 1 m step across the map with a ramp through it at z 70-82
       [](double x, double z) {
         const double step = std::abs(z - 76) < 6 ? std::clamp((x - 55) / 10, 0.0, 1.0) : (x >= 60 ? 1.0 : 0.0);
         return fractal(x, z, 1.5, 37) + step;
       }},
  };
  for (const Terrain& t : terrains) {
    EXPECT_GT(steep_share(120, t.h, 0.15), 0.1) << t.name << " is rough";
    const World w = rough_world(t.name, 120, t.h, {20, 20}, {100, 100});
    const RaceResult r = run_race(w, *make_car_racer(), RaceOptions{});
    EXPECT_TRUE(r.finished) << t.name;
    EXPECT_EQ(r.collisions, 0) << t.name;
    EXPECT_GT(r.min_ground_clearance_m, 0) << t.name;
  }
}

TEST(RoughGround, AGoalBehindAStepNoCarClearsIsRefusedSayingWhere) {
  // A 1.2 m step along x = 40 across the whole map, the goal beyond it: the drone flies it, the car
  // cannot cross it anywhere (its nose meets the step first).
  const auto h = [](double x, double z) { return fractal(x, z, 0.5, 5) + (x >= 40 ? 1.2 : 0.0); };
  const World w = rough_world("cliff", 80, h, {20, 40}, {62, 40});
  EXPECT_TRUE(test::refused_saying(test::refusal([&] { run_race(w, *make_car_racer(), RaceOptions{}); }),
                                   {"chassis would come down on the ground at (4"}));
  EXPECT_TRUE(run_race(w, *make_drone_racer(), RaceOptions{}).finished);
}

TEST(RoughGround, TheCarRacesTheRealHeightmapUnsmoothed) {
  // wm_hills.json's heightmap without its 1 m smoothing: 8-bit steps of 0.094 m every 0.5 m.
  const std::filesystem::path heightfield = std::filesystem::path(VEHSIM_TEST_WORLDS).parent_path() / "heightfield";
  std::string doc = test::read_file((heightfield / "wm_hills.json").string());
  const std::string smoothed = R"("file": "wm_height_out.png", "height_range_m": [0, 24], "smoothing_m": 1.0)";
  ASSERT_NE(doc.find(smoothed), std::string::npos);
  doc.replace(doc.find(smoothed), smoothed.size(),
              R"("file": ")" + (heightfield / "wm_height_out.png").string() + R"(", "height_range_m": [0, 24])");
  const World w = load_world(test::write_file(test::scratch_dir("rough_ground"), "wm_raw.json", doc));
  const RaceResult r = run_race(w, *make_car_racer(), RaceOptions{});
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.min_ground_clearance_m, 0);
}

TEST(RoughGround, TheShippedRoughWorldIsRoughAndTheCarCrossesItsStepsOnTheRamps) {
  const World w =
      load_world((std::filesystem::path(VEHSIM_TEST_WORLDS).parent_path() / "heightfield" / "rough.json").string());
  ASSERT_TRUE(w.has_heightfield);
  const auto h = [&](double x, double z) { return ground_height_m(w, {x, z}); };
  EXPECT_GT(steep_share(240, h, 0.15), 0.2);
  const RaceResult r = run_race(w, *make_car_racer(), RaceOptions{});
  ASSERT_TRUE(r.finished);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.min_ground_clearance_m, 0);
  // Its 1.5 m and 1 m steps are crossed only on their ramps, 12 m wide about x = 60 and z = 120.
  for (std::size_t k = 1; k < r.steps.size(); ++k) {
    const Eigen::Vector3d& a = r.steps[k - 1].p_m;
    const Eigen::Vector3d& b = r.steps[k].p_m;
    if ((a.z() < 80) != (b.z() < 80)) {
      EXPECT_NEAR(b.x(), 60, 6) << "the 1.5 m step crossed at x = " << b.x();
    }
    if ((a.x() < 120) != (b.x() < 120)) {
      EXPECT_NEAR(b.z(), 120, 6) << "the 1 m step crossed at z = " << b.z();
    }
  }
}
