// Planning time per terrain and simulation speed of the drone and car races.
//   build/bin/vehsim_bench                      all benchmarks
//   build/bin/vehsim_bench --benchmark_filter=Sim   just the physics
#include "vehsim/planners/hybrid_a_star.hpp"
#include "vehsim/planners/rrt_star.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/render/race_snapshot.hpp"
#include "vehsim/sim/bound.hpp"
#include "vehsim/sim/physics_world.hpp"

#include <benchmark/benchmark.h>
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <filesystem>
#include <map>

using namespace vehsim;

namespace {

// The course's five terrains, then a heightfield world, then two circuits of 2 laps (the shortest
// track and a 5.8 km one).
const char* const kTerrains[] = {"terrainA",
                                 "terrainB",
                                 "terrainC",
                                 "terrainD",
                                 "terrainE",
                                 "../heightfield/wm_hills",
                                 "../circuits/Norisring",
                                 "../circuits/Monza"};

const World& terrain(int index) {
  static std::map<int, World> cache;
  auto it = cache.find(index);
  if (it == cache.end())
    it = cache.emplace(index, load_world(std::string(VEHSIM_WORLDS_DIR) + "/" + kTerrains[index] + ".json")).first;
  return it->second;
}

// RRT* alone, with the race's problem and budget.
void BM_RrtStar(benchmark::State& state) {
  const World& w = terrain(static_cast<int>(state.range(0)));
  const WallClearance cc(w, 3.0);
  DiscPlanningProblem pb;
  pb.clearance = &cc;
  pb.start_m = w.start_ground();
  pb.goal = {w.goal_ground(), goal_radius_in_plane_m(w, w.start_m.y() + 3.0) - 0.05};
  pb.sample_bounds = cc.bounds();
  const RaceOptions opt;
  const long after_solution = 3000;  // RRT* alone, unguided: the budget of the OMPL comparison
  std::uint64_t seed = 1;
  double length = 0, first = 0;
  for (auto _ : state) {
    RrtStarParams p;
    p.seed = seed++;
    const PlannerResult r = InformedRrtStar(p).solve(pb, {opt.planner_iterations, 0, after_solution});
    length += r.path_length_m;
    first += r.first_solution_s;
  }
  state.counters["path_m"] = length / state.iterations();
  state.counters["first_solution_ms"] = 1e3 * first / state.iterations();
  state.SetLabel(w.name);
}

// Everything before the release: RRT*, racing lines, speed profiles and their rollouts.
void BM_DronePlan(benchmark::State& state) {
  const World& w = terrain(static_cast<int>(state.range(0)));
  double predicted = 0;
  for (auto _ : state) {
    const auto plan = make_drone_racer()->plan(w, RaceOptions{});
    predicted = static_cast<const DroneRacePlan&>(*plan).predicted_time_s;
  }
  state.counters["race_s"] = predicted;
  state.SetLabel(w.name);
}

// The race after the release: Bullet physics, contact checks, control and recording.
void BM_DroneSim(benchmark::State& state) {
  const World& w = terrain(static_cast<int>(state.range(0)));
  const RaceOptions opt;
  const auto racer = make_drone_racer();
  const auto plan = racer->plan(w, opt);
  double simulated_s = 0;
  long steps = 0;
  for (auto _ : state) {
    const RaceResult r = race_plan(w, *racer, *plan, opt);
    simulated_s += r.race_time_s;
    steps += static_cast<long>(r.steps.size()) - 1;
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.SetLabel(w.name);
}

// The proof before any planning that the drone's sphere can get from the start into the goal.
void BM_ReachabilityProof(benchmark::State& state) {
  const World& w = terrain(static_cast<int>(state.range(0)));
  const auto drone_racer = make_drone_racer();
  const Racer& drone = *drone_racer;
  for (auto _ : state) drone.check(w);
  state.SetLabel(w.name);
}

// Hybrid A* for the car, first solve of a fresh planner (goal field included) and warm solves.
void BM_HybridAStar(benchmark::State& state) {
  const World& w = terrain(static_cast<int>(state.range(0)));
  const CarShape car = CarParams{}.shape();
  const Pose2 start{w.start_m.x(), w.start_m.z() - car.rear_axle_to_centre_m, M_PI / 2};
  const GoalDisc goal{w.goal_ground(), 9.9};
  long expansions = 0;
  double length = 0;
  for (auto _ : state) {
    HybridAStar planner(w, car);
    const HybridAStarResult r = planner.solve(start, goal);
    expansions = r.expansions;
    length = r.length_m;
  }
  state.counters["expansions"] = static_cast<double>(expansions);
  state.counters["path_m"] = length;
  state.SetLabel(w.name);
}

// Everything before the car's release: Hybrid A*, smoothing, profiles, verifying drives, on
// one thread and on two (its two routes searched and smoothed at once).
void BM_CarPlan(benchmark::State& state) {
  const World& w = terrain(static_cast<int>(state.range(0)));
  RaceOptions opt;
  opt.planner_threads = static_cast<int>(state.range(1));
  double scale = 0;
  const auto racer = make_car_racer();
  for (auto _ : state) scale = static_cast<const CarRacePlan&>(*racer->plan(w, opt)).speed_scale;
  state.counters["speed_scale"] = scale;
  state.SetLabel(w.name + (opt.planner_threads == 1 ? " 1 thread" : " 2 threads"));
}

// The car race after the release: raycast vehicle, contacts, control, recording.
void BM_CarSim(benchmark::State& state) {
  const World& w = terrain(static_cast<int>(state.range(0)));
  const RaceOptions opt;
  const auto racer = make_car_racer();
  const auto plan = racer->plan(w, opt);
  double simulated_s = 0;
  long steps = 0;
  for (auto _ : state) {
    const RaceResult r = race_plan(w, *racer, *plan, opt);
    simulated_s += r.race_time_s;
    steps += static_cast<long>(r.steps.size()) - 1;
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.SetLabel(w.name);
}

// A 1600 x 1200 top-down snapshot of a terrain with its drone trajectory, PNG file included.
void BM_Snapshot(benchmark::State& state) {
  const World& w = terrain(static_cast<int>(state.range(0)));
  const RaceResult r = run_race(w, *make_drone_racer(), RaceOptions{});
  const SnapshotScene s = race_scene(w, r);
  const std::string path = (std::filesystem::temp_directory_path() / "vehsim_bench_snapshot.png").string();
  SnapshotOptions opt;
  opt.view = state.range(1) ? SnapshotView::kOblique : SnapshotView::kTop;
  write_png(render_snapshot(s, opt), path);  // warm-up: llvmpipe compiles its shaders on first use
  for (auto _ : state) write_png(render_snapshot(s, opt), path);
  state.SetLabel(w.name + (state.range(1) ? " oblique" : " top"));
}

// Baseline: a bare Bullet sphere in an empty world at the same step.
void BM_BareBulletSphere(benchmark::State& state) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  btSphereShape shape(2.7);
  btDefaultMotionState motion;
  btRigidBody body(btRigidBody::btRigidBodyConstructionInfo(1.0, &motion, &shape));
  body.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&body);
  long steps = 0;
  for (auto _ : state) {
    world.stepSimulation(0.02, 0, 0.02);
    ++steps;
  }
  state.counters["real_time_factor"] = benchmark::Counter(0.02 * steps, benchmark::Counter::kIsRate);
  world.removeRigidBody(&body);
}

// The certified lower bound (race_bound()) of the drone (vehicle 0) or the car (1) on a terrain.
void BM_RaceBound(benchmark::State& state) {
  const World& w = terrain(static_cast<int>(state.range(0)));
  const auto racer = state.range(1) == 0 ? make_drone_racer() : make_car_racer();
  double bound_s = 0;
  for (auto _ : state) bound_s = race_bound(w, racer->vehicle()).lower_bound_s.value_or(NAN);
  state.counters["bound_s"] = bound_s;
  state.SetLabel(w.name + " " + racer->name());
}

// The same on a 2 km MovingAI city map (8 m cells, 4 m goal tolerance): the longest queries of
// Paris_1_256 (0) and Boston_0_256 (1) that the corpus's scenario files hold.
void BM_RaceBoundCity(benchmark::State& state) {
  static const char* const kMaps[] = {"Paris_1_256", "Boston_0_256"};
  const std::string map = std::string(VEHSIM_CORPUS_DIR) + "/movingai/" + kMaps[state.range(0)] + ".map";
  if (!std::filesystem::exists(map)) {
    state.SkipWithError("no corpus");
    return;
  }
  const std::vector<MovingAiScenario> queries = load_movingai_scenarios(map + ".scen");
  const MovingAiScenario& q = *std::max_element(queries.begin(), queries.end(), [](const auto& a, const auto& b) {
    return a.optimal_length_cells < b.optimal_length_cells;
  });
  WorldOverrides ov;
  ov.movingai_cell_size_m = 8;
  ov.start_m = q.start_m(8), ov.goal_m = q.goal_m(8), ov.goal_tolerance_m = 4;
  const World w = load_world(map, ov);
  const auto racer = state.range(1) == 0 ? make_drone_racer() : make_car_racer();
  RaceBound b;
  for (auto _ : state) b = race_bound(w, racer->vehicle());
  state.counters["walls"] = static_cast<double>(w.walls.size());
  state.counters["path_m"] = b.path_m;
  state.counters["exact"] = b.path_exact ? 1 : 0;
  state.SetLabel(w.name + " " + racer->name());
}

}  // namespace

BENCHMARK(BM_RaceBound)->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RaceBoundCity)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RrtStar)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DronePlan)->DenseRange(0, 4)->Arg(6)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReachabilityProof)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HybridAStar)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CarPlan)->ArgsProduct({{0, 1, 2, 3, 4, 6, 7}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
// The bare sphere right before the two simulations, so that the ratios to it compare steps
// taken within a few seconds of each other (this machine's speed drifts over minutes).
BENCHMARK(BM_BareBulletSphere)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DroneSim)->DenseRange(0, 4)->Arg(6)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CarSim)->DenseRange(0, 4)->Arg(6)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Snapshot)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({5, 0})
    ->Args({5, 1})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
