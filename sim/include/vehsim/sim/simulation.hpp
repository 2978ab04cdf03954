// The step-by-step simulation: one vehicle in a Bullet world built from a World, advanced one
// 0.02 s physics step per command, the way the course's FixedUpdate ran a controller. Every race
// vehsim runs goes through this one loop (release, step, contacts, goal test, give-up, recording,
// trajectory hash).
//
//   Simulation sim(world, *make_drone_vehicle());
//   while (!sim.done()) sim.step(my_controller.command(sim.observation()));
//   RaceResult r = sim.take_result();
#pragma once

#include "vehsim/core/control.hpp"
#include "vehsim/core/race_result.hpp"
#include "vehsim/core/rules.hpp"
#include "vehsim/vehicles/vehicle.hpp"
#include "vehsim/worlds/world.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vehsim {

struct SimulationOptions {
  bool collision_penalty = true;         ///< the course's: each collision halves the drone's acceleration limit
  double give_up_s = rules::kGiveUpS;    ///< the race ends unfinished after this long
  bool stop_at_first_collision = false;  ///< end at the first wall or ground contact (for checking plans)
  /// Room for the steps of a race this long is reserved up front (the plan's duration, say), so
  /// that the record does not grow by copying; 0: none.
  double expected_duration_s = 0;
};

/// One vehicle racing in one world. Not thread-safe; separate simulations may run on separate
/// threads at once, and give bit-identical results for the same commands.
class Simulation {
 public:
  /// Builds the physics world and releases the vehicle at rest 3 m above start_pos, heading +z.
  /// `world` and `vehicle` must outlive the simulation.
  Simulation(const World& world, const Vehicle& vehicle, const SimulationOptions& options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// The state after the last step (at the release before the first).
  const Observation& observation() const;
  /// Holds `command` for one physics step, then records and tests for the goal and the give-up.
  /// A command with a number that is not finite is not applied: the vehicle retires (retired()
  /// says so) and the race ends unfinished.
  /// @throws std::logic_error when done(); std::invalid_argument for another vehicle's command.
  const Observation& step(const Command& command);
  /// Finished, given up, retired, or stopped at a collision.
  bool done() const;
  /// The goal rule has been met.
  bool finished() const;
  /// Why the vehicle left the race early (RaceResult::retired), else empty.
  const std::string& retired() const;
  /// The result so far (hash included); the whole race once done().
  RaceResult result() const;
  /// As result(), moving the recorded steps out; the simulation is done afterwards.
  RaceResult take_result();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs `controller` from the release until the simulation is done.
RaceResult drive(const World& world, const Vehicle& vehicle, Controller& controller,
                 const SimulationOptions& options = {});

}  // namespace vehsim
