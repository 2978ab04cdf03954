// The course car on Bullet against its parameters, and the car race on the course terrains.
#include "race_util.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/physics_world.hpp"
#include "vehsim/vehicles/car.hpp"
#include "vehsim/worlds/course_reference.hpp"

#include <gtest/gtest.h>

#include <cctype>

#include <cmath>

using namespace vehsim;

namespace {

/// `text` holds `before`, a whole number, then `after`.
bool says_a_count_between(const std::string& text, const std::string& before, const std::string& after) {
  const std::size_t at = text.find(before);
  if (at == std::string::npos) return false;
  std::size_t end = at + before.size();
  const std::size_t digits = end;
  while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
  return end > digits && text.compare(end, after.size(), after) == 0;
}

}  // namespace

namespace {

World arena() {
  World w;
  w.grid = {0, 3000, 0, 3000, 4, 4, std::vector<std::uint8_t>(16, 0)};
  finish_world(w);
  return w;
}

/// Drives `steps` physics steps with `input(car)` from rest on an empty arena.
template <class Input, class Watch>
void drive(double heading, int steps, Input&& input, Watch&& watch) {
  const World w = arena();
  PhysicsWorld physics(w);
  BulletCar car(physics.dynamics(), CarParams{}, {1500, 0.3, 1500}, heading);
  for (int k = 1; k <= steps; ++k) {
    car.move(input(car), rules::kStepS);
    physics.step();
    watch(k, car);
  }
}

}  // namespace

TEST(Car, StraightLineAccelerationMatchesTheDrive) {
  // 2500 N m over four wheels of 0.335/0.37 m radius push 1000 kg at about 7.1 m/s^2, less drag.
  double t5 = -1, t15 = -1;
  drive(
      0.0, 600,
      [](const BulletCar&) {
        return CarCommand{0, 1, 0, 0};
      },
      [&](int k, const BulletCar& car) {
        const double v = car.forward_speed_mps();
        if (t5 < 0 && v >= 5) t5 = k * 0.02;
        if (t15 < 0 && v >= 15) t15 = k * 0.02;
        EXPECT_NEAR(car.heading_rad(), 0.0, 1e-3);  // straight
      });
  ASSERT_GT(t5, 0);
  ASSERT_GT(t15, 0);
  const double a = 10.0 / (t15 - t5);
  EXPECT_GT(a, 5.0);
  EXPECT_LT(a, 7.2);
}

TEST(Car, TopSpeedIsCapped) {
  double v_max = 0;
  drive(
      0.0, 3500,
      [](const BulletCar&) {
        return CarCommand{0, 1, 0, 0};
      },
      [&](int, const BulletCar& car) { v_max = std::max(v_max, car.velocity_mps().norm()); });
  EXPECT_LE(v_max, CarParams{}.top_speed_mps + 0.5);  // capped before each step, gains < a dt after
  EXPECT_GT(v_max, 60.0);
}

TEST(Car, MinimumTurningCircleAndSteeringSign) {
  double min_x = 1e9, max_x = -1e9, min_z = 1e9, max_z = -1e9, first_turn = 0;
  drive(
      M_PI / 2, 2500,
      [](const BulletCar& car) {
        return CarCommand{1.0, car.forward_speed_mps() < 3 ? 0.3 : 0.0, 0, 0};
      },
      [&](int k, const BulletCar& car) {
        const Pose2 p = car.rear_axle_pose();
        if (k == 300) first_turn = wrap_angle(car.heading_rad() - M_PI / 2);
        if (k > 1000) {
          min_x = std::min(min_x, p.x_m), max_x = std::max(max_x, p.x_m);
          min_z = std::min(min_z, p.z_m), max_z = std::max(max_z, p.z_m);
        }
      });
  EXPECT_LT(first_turn, -0.1);  // the course's +1 steers right: heading shrinks
  const double radius = (max_x - min_x + max_z - min_z) / 4;
  const double expected = CarParams{}.min_turn_radius_m();  // wheelbase / tan(25 deg) = 6.15 m
  EXPECT_NEAR(radius, expected, 0.05 * expected);
}

TEST(Car, HoldsACircleAtSpeed) {
  // Lateral grip used by the speed profile: a 30 m circle at 16 m/s (8.5 m/s^2) holds its radius.
  const CarParams p;
  const double R = 30, steer = std::atan(p.wheelbase_m() / R) / p.max_steer_rad;
  double yaw_rate = 0, speed = 0;
  double prev = 0;
  drive(
      M_PI / 2, 2000,
      [&](const BulletCar& car) {
        const double v = car.forward_speed_mps();
        // Left (-steer), throttle below 16.8 m/s, footbrake (negative) above.
        return CarCommand{-steer, std::clamp(0.3 * (16.8 - v), 0.0, 1.0), -std::clamp(0.3 * (v - 16.8), 0.0, 1.0), 0};
      },
      [&](int k, const BulletCar& car) {
        if (k > 1500) {
          yaw_rate += wrap_angle(car.heading_rad() - prev) / 0.02 / 500;
          speed += car.forward_speed_mps() / 500;
        }
        prev = car.heading_rad();
      });
  EXPECT_GT(speed, 15.5);
  EXPECT_NEAR(speed / yaw_rate, R, 0.03 * R);
}

TEST(Car, ObservesWheelSpinAndSteering) {
  // Rolling forward at v, a wheel of radius r spins at v / r; the observation reports the steering applied.
  World w = arena();
  w.start_m = {1500, 0, 1500};
  w.goal_m = {100, 0, 100};
  const auto vehicle = make_car_vehicle();
  Simulation sim(w, *vehicle);
  for (int k = 0; k < 300; ++k) sim.step(CarCommand{0.5, 0.5, 0, 0});
  const Observation& o = sim.observation();
  EXPECT_DOUBLE_EQ(o.steering, 0.5);
  EXPECT_TRUE(o.grounded);
  const CarParams p;
  EXPECT_GT(o.forward_speed_mps, 3.0);
  EXPECT_NEAR(o.wheel_speeds_radps[2], o.forward_speed_mps / p.rear_wheel_radius_m,
              0.1 * o.forward_speed_mps / p.rear_wheel_radius_m);
  EXPECT_NEAR(o.wheel_speeds_radps[0], o.forward_speed_mps / p.front_wheel_radius_m,
              0.15 * o.forward_speed_mps / p.front_wheel_radius_m);
}

TEST(Car, RefusesADroneCommand) {
  World w = arena();
  w.goal_m = {100, 0, 100};
  Simulation sim(w, *make_car_vehicle());
  EXPECT_THROW(sim.step(DroneCommand{}), std::invalid_argument);
}

TEST(Car, FootbrakeAtRestReverses) {
  double v_min = 0;
  drive(
      0.0, 200,
      [](const BulletCar&) {
        return CarCommand{0, 0, -1, 0};  // the course's full footbrake
      },
      [&](int, const BulletCar& car) { v_min = std::min(v_min, car.forward_speed_mps()); });
  EXPECT_LT(v_min, -1.0);
}

class CarRaceOnTerrain : public ::testing::TestWithParam<const char*> {};

TEST_P(CarRaceOnTerrain, BeatsTheCourseWithoutCollisions) {
  const World w = load_world(test::world_path(GetParam()));
  const auto ref = course_reference(w.name);
  ASSERT_TRUE(ref);
  const RaceResult r = run_race(w, *make_car_racer(), RaceOptions{});
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.race_time_s, ref->best_car_s) << w.name;
  EXPECT_LT((r.steps.back().p_m - w.goal_m).norm(), w.goal_tolerance_m);
  EXPECT_GE(r.path_length_m, ref->car_shortest_path_m - 0.1);
  // Same input, same trajectory, whatever number of threads the racer may plan on.
  for (int threads : {1, 2, 3}) {
    RaceOptions opt;
    opt.planner_threads = threads;
    EXPECT_EQ(run_race(w, *make_car_racer(), opt).trajectory_hash, r.trajectory_hash) << threads << " threads";
  }
}

INSTANTIATE_TEST_SUITE_P(Course, CarRaceOnTerrain, ::testing::Values("A", "B", "C", "D", "E"));

TEST(CarRace, StartInAWallIsRefused) {
  const World w = load_world(test::world_path("A"), {GroundPoint(55, 155), std::nullopt, std::nullopt});
  EXPECT_THROW(run_race(w, *make_car_racer(), RaceOptions{}), InputError);
}

TEST(CarRace, ARouteEveryDriveOfWhichTouchesAWallIsRefusedNotRaced) {
  // room-32-32-4 at 8 m cells, its scenario line 42: Hybrid A* finds ways out of the start room,
  // and the car clips a door post on each of them at every speed scale in Bullet.
  const std::filesystem::path map = std::filesystem::path(VEHSIM_TEST_CORPUS) / "movingai" / "room-32-32-4.map";
  if (!std::filesystem::exists(map)) GTEST_SKIP() << "no corpus map " << map;
  WorldOverrides o;
  o.movingai_cell_size_m = 8;
  o.start_m = GroundPoint(18.5 * 8, 17.5 * 8);
  o.goal_m = GroundPoint(2.5 * 8, 10.5 * 8);
  o.goal_tolerance_m = 4;
  const World w = load_world(map.string(), o);
  try {
    const RaceResult r = run_race(w, *make_car_racer(), RaceOptions{});
    ADD_FAILURE() << "raced: finished " << r.finished << ", " << r.collisions << " collisions";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "goal");  // the overridden goal (the command line calls it --goal)
    EXPECT_TRUE(
        says_a_count_between(e.problem(), "touched a wall or the ground on every one of its ", " simulated drives"))
        << e.what();
  }
}

TEST(CarRace, CorpusTerrainsFinishOrAreRefusedCleanly) {
  test::expect_corpus_races_clean([](const World& w) { return run_race(w, *make_car_racer(), RaceOptions{}); });
}

namespace {

/// The car racer's own race on a course terrain, and its winning line given back to
/// car_racer_line_plan as a line of one's own, raced.
struct OwnLineGivenBack {
  explicit OwnLineGivenBack(const char* terrain)
      : w(load_world(test::world_path(terrain))),
        own(make_race_plan(w, *racer, RaceOptions{})),
        own_race(race_plan(w, *racer, *own, RaceOptions{})),
        line(car_racer_line_plan(w, own->racing_line)),
        line_race(race_plan(w, *racer, line, RaceOptions{})) {}
  World w;
  std::shared_ptr<const Racer> racer = make_car_racer();
  std::unique_ptr<RacePlan> own;
  RaceResult own_race;
  CarRacePlan line;
  RaceResult line_race;
};

}  // namespace

TEST(CarRace, ALineOfOnesOwnIsDrivenAsTheRacerDrivesItsOwn) {
  // The racer's own winning line on C, given back as a line of one's own: the same drive.
  const OwnLineGivenBack c("C");
  ASSERT_TRUE(c.line.verified);
  EXPECT_EQ(c.line.status, PlannerStatus::kExactSolution);
  EXPECT_TRUE(c.line_race.finished);
  EXPECT_EQ(c.line_race.collisions, 0);
  EXPECT_NEAR(c.line_race.race_time_s, c.own_race.race_time_s, rules::kStepS);
  EXPECT_EQ(c.line.speed_scale, static_cast<const CarRacePlan&>(*c.own).speed_scale);
  EXPECT_EQ(race_plan(c.w, *c.racer, car_racer_line_plan(c.w, c.own->racing_line), RaceOptions{}).trajectory_hash,
            c.line_race.trajectory_hash);
}

TEST(CarRace, ALineOfOnesOwnThroughAWallIsDrivenButNotVerified) {
  // Straight from A's start to its goal: through the walls between them.
  const World w = load_world(test::world_path("A"));
  const GroundPoint from(w.start_m.x(), w.start_m.z() + CarParams{}.rear_wheel_z_m), to = w.goal_ground();
  Path2 straight;
  for (int k = 0; k <= 100; ++k) straight.push_back(from + (to - from) * (k / 100.0));
  const CarRacePlan plan = car_racer_line_plan(w, straight);
  EXPECT_FALSE(plan.verified);
  EXPECT_FALSE(plan.reference.empty());
  EXPECT_EQ(plan.status, PlannerStatus::kNotDrivable);
  EXPECT_TRUE(says_a_count_between(plan.failure, "on every one of its ", " simulated drives of the line"))
      << plan.failure;
  const CarRacePlan point = car_racer_line_plan(w, Path2{from});
  EXPECT_EQ(point.status, PlannerStatus::kNoSolution);
  EXPECT_EQ(point.failure, "the line has fewer than two points");
  const CarRacePlan nan = car_racer_line_plan(w, Path2{from, GroundPoint(NAN, 0)});
  EXPECT_EQ(nan.status, PlannerStatus::kNoSolution);
  EXPECT_EQ(nan.failure, "the line has a point that is not finite");
}

TEST(CarRace, ALineOfOnesOwnThatTouchesAtFullSpeedIsSlowedUntilItDrivesClean) {
  // B's winning line, given back without the slow-downs its plan found: driven at the profile's
  // full speed it touches a wall, and only the ladder makes it clean.
  const OwnLineGivenBack b("B");
  ASSERT_TRUE(b.line.verified) << b.line.failure;
  EXPECT_TRUE(b.line_race.finished);
  EXPECT_EQ(b.line_race.collisions, 0);
  EXPECT_LT(b.line_race.race_time_s, 1.1 * b.own_race.race_time_s);
}
