// The step API and the one race loop: a hand-written loop is the race.
#include "race_util.hpp"
#include "vehsim/sim/baseline.hpp"
#include "vehsim/sim/race_io.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <thread>

using namespace vehsim;

namespace {
/// A wall-free square world `size_m` across with the given start and goal on the ground.
World open_world(double size_m, const Eigen::Vector3d& start, const Eigen::Vector3d& goal) {
  World w;
  w.grid = {0, size_m, 0, size_m, 2, 2, std::vector<std::uint8_t>(4, 0)};
  w.start_m = start;
  w.goal_m = goal;
  finish_world(w);
  return w;
}
}  // namespace

TEST(Simulation, AHandWrittenStepLoopReproducesTheRace) {
  const World w = load_world(test::world_path("C"));
  const auto racer = make_drone_racer();
  const RaceOptions opt;
  const RaceResult raced = run_race(w, *racer, opt);
  const auto plan = racer->plan(w, opt);
  const auto ctrl = racer->controller(w, *plan);
  Simulation sim(w, racer->vehicle(), opt.simulation(w));
  long steps = 0;
  while (!sim.done()) {
    const Observation& o = sim.step(ctrl->command(sim.observation()));
    EXPECT_EQ(o.step, ++steps);
    EXPECT_DOUBLE_EQ(o.time_s, steps * 0.02);
  }
  const RaceResult mine = sim.take_result();
  EXPECT_TRUE(mine.finished);
  EXPECT_EQ(mine.race_time_s, raced.race_time_s);
  EXPECT_EQ(mine.trajectory_hash, raced.trajectory_hash);
  EXPECT_EQ(static_cast<long>(mine.steps.size()), steps + 1);  // the release, then every step
}

TEST(Simulation, StepAfterTheEndIsALogicError) {
  const World w = open_world(100, {50, 0, 50}, {52, 0, 50});  // within the tolerance at the release
  Simulation sim(w, *make_drone_vehicle());
  sim.step(DroneCommand{});
  EXPECT_TRUE(sim.done());
  EXPECT_TRUE(sim.result().finished);
  EXPECT_DOUBLE_EQ(sim.result().race_time_s, 0.02);
  EXPECT_THROW(sim.step(DroneCommand{}), std::logic_error);
}

TEST(Simulation, GivesUpAtTheGiveUpTime) {
  const World w = open_world(1000, {100, 0, 100}, {900, 0, 900});
  SimulationOptions o;
  o.give_up_s = 1.0;
  Simulation sim(w, *make_drone_vehicle(), o);
  int steps = 0;
  while (!sim.done()) sim.step(DroneCommand{{1, 0}}), ++steps;
  EXPECT_EQ(steps, 50);
  const RaceResult r = sim.take_result();
  EXPECT_FALSE(r.finished);
  EXPECT_DOUBLE_EQ(r.race_time_s, 1.0);
  // Constant 1 m/s^2 from rest along +x for 1 s: x = sum of k * 0.02^2 over 50 steps.
  EXPECT_NEAR(r.steps.back().p_m.x() - 100, 0.02 * 0.02 * 50 * 51 / 2, 1e-9);
  EXPECT_NEAR(r.steps.back().v_mps.x(), 1.0, 1e-9);
}

TEST(Simulation, TheDroneRefusesACarCommand) {
  const World w = open_world(100, {10, 0, 10}, {90, 0, 90});
  Simulation sim(w, *make_drone_vehicle());
  EXPECT_THROW(sim.step(CarCommand{}), std::invalid_argument);
}

TEST(Simulation, CarMetricsAreNamedInTheResult) {
  const World w = load_world(test::world_path("C"));
  const RaceResult r = run_race(w, *make_car_racer(), RaceOptions{});
  ASSERT_TRUE(r.metric("reversing_s"));
  ASSERT_TRUE(r.metric("min_turn_radius_m"));
  EXPECT_GE(*r.metric("reversing_s"), 0.0);
  EXPECT_GT(*r.metric("min_turn_radius_m"), CarParams{}.min_turn_radius_m() * 0.9);
  EXPECT_FALSE(run_race(w, *make_drone_racer(), RaceOptions{}).metric("reversing_s"));
}

TEST(Racers, RaceOnSeveralThreadsAtOnceAsOnOne) {
  // The Racer contract: plan() and controller() may be called from several threads at once.
  const World w = load_world(test::world_path("C"));
  const std::shared_ptr<const Racer> racers[] = {make_drone_racer(), make_car_racer()};
  std::string alone[2];
  for (int k = 0; k < 2; ++k) alone[k] = run_race(w, *racers[k], RaceOptions{}).trajectory_hash;
  std::string together[4];
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] { together[k] = run_race(w, *racers[k % 2], RaceOptions{}).trajectory_hash; });
  for (auto& t : threads) t.join();
  for (int k = 0; k < 4; ++k) EXPECT_EQ(together[k], alone[k % 2]) << k;
}

TEST(RaceIo, ASummaryReadBackWritesTheSameSummaryAndABaselineRunIsItsFields) {
  const World w = load_world(test::world_path("C"));
  const RaceResult r = run_race(w, *make_car_racer(), RaceOptions{});
  ASSERT_FALSE(r.metrics.empty());  // the car's reversing_s and min_turn_radius_m come along
  const RaceResult back = parse_summary_json(summary_json(r), "summary.json");
  // Every field but the step count (the steps themselves are not in a summary).
  std::vector<std::string> fields;
  const nlohmann::json all = nlohmann::json::parse(summary_json(r));
  for (auto it = all.begin(); it != all.end(); ++it)
    if (it.key() != "steps") fields.push_back(it.key());
  EXPECT_EQ(summary_json(back, fields), summary_json(r, fields));
  EXPECT_EQ(back.trajectory_hash, r.trajectory_hash);
  EXPECT_EQ(back.race_time_s, r.race_time_s);
  // A baseline keeps its fields of the same summary, byte for byte.
  EXPECT_EQ(baseline_run_json(baseline_run(r)), summary_json(r, kBaselineFields));
  EXPECT_THROW(parse_summary_json(R"({"world": "w"})", "x.json"), InputError);
  nlohmann::json negative_seed = nlohmann::json::parse(summary_json(r));
  negative_seed["seed"] = -1;
  try {
    parse_summary_json(negative_seed.dump(), "x.json");
    FAIL() << "a negative seed was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "seed");
  }
}
