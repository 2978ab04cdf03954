// A program that runs the race loop itself with the step API, as the course's FixedUpdate did:
// plan with the built-in drone racer, then step the simulation with its controller, printing
// the drone's state every second and the race's summary at the end.
//   step_loop WORLD.json [SEED]
#include <vehsim/racers/builtin.hpp>
#include <vehsim/sim/race_io.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s WORLD.json [SEED]\n", argv[0]);
    return 2;
  }
  try {
    const vehsim::World world = vehsim::load_world(argv[1]);
    vehsim::RaceOptions options;
    if (argc > 2) options.seed = std::strtoull(argv[2], nullptr, 10);
    const auto racer = vehsim::make_drone_racer();
    racer->check(world);
    const auto t0 = std::chrono::steady_clock::now();
    const auto plan = racer->plan(world, options);
    const double planning_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (plan->status != vehsim::PlannerStatus::kExactSolution) {
      std::fprintf(stderr, "step_loop: no plan: %s\n", vehsim::to_string(plan->status));
      return 3;
    }
    const auto controller = racer->controller(world, *plan);
    vehsim::Simulation sim(world, racer->vehicle(), options.simulation(world));
    while (!sim.done()) {
      const vehsim::Observation& o = sim.step(controller->command(sim.observation()));
      if (o.step % vehsim::rules::kStepHz == 0)
        std::fprintf(stderr, "t=%5.2f s  x=%7.2f z=%7.2f  speed=%5.2f m/s\n", o.time_s, o.position_m.x(),
                     o.position_m.z(), o.velocity_mps.norm());
    }
    vehsim::RaceResult r = sim.take_result();
    // What the loop does not know about: who raced, and the plan.
    r.racer = racer->name();
    r.seed = options.seed;
    r.planning_time_s = planning_s;
    r.path_length_m = plan->path_length_m;
    r.planned_path = plan->path;
    std::cout << vehsim::summary_json(r) << "\n";
    return r.finished ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "step_loop: error: %s\n", e.what());
    return 2;
  }
}
