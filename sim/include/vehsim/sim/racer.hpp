// Racers: a named pairing of a vehicle, its planning and its controller, and the registry that
// the command line, the regression suite and plugins choose them from by name. The built-in
// "drone" and "car" are racers like any other, registered by register_builtin_racers()
// (vehsim/racers/builtin.hpp); the registry itself names none.
#pragma once

#include "vehsim/core/control.hpp"
#include "vehsim/sim/simulation.hpp"
#include "vehsim/vehicles/vehicle.hpp"
#include "vehsim/worlds/race_checks.hpp"
#include "vehsim/worlds/world.hpp"

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vehsim {

/// How one race is run; planner budgets for racers that plan by iterations.
struct RaceOptions {
  std::uint64_t seed = 1;
  bool collision_penalty = true;       ///< the course's: each collision halves the acceleration limit
  double give_up_s = rules::kGiveUpS;  ///< counted as did-not-finish
  long planner_iterations = 60000;     ///< deterministic budget (hard cap)
  /// Stop this long after the first solution. The drone's first solution is its any-angle guide,
  /// within a few percent of the shortest already: a thousand iterations refine it.
  long planner_iterations_after_solution = 1000;
  double planner_time_s = 0.0;  ///< optional wall-clock cap (breaks bit-identical replays)
  /// Threads a racer may plan on (0: the machine's); the plan is the same for any number.
  int planner_threads = 0;
  SimulationOptions simulation() const { return {collision_penalty, give_up_s, false}; }
  Termination planner_budget() const { return {planner_iterations, planner_time_s, planner_iterations_after_solution}; }
};

/// A vehicle with its planning and control. Implementations are immutable once registered:
/// check(), plan() and controller() may be called from several threads at once (each race gets
/// its own plan and controller).
class Racer {
 public:
  virtual ~Racer() = default;
  /// Registry name: letters, digits, '_', '-' and '.'; "drone" and "car" are the built-ins.
  virtual std::string name() const = 0;
  /// One line for `vehsim racers`.
  virtual std::string description() const = 0;
  virtual const Vehicle& vehicle() const = 0;
  /// Refuses a world this racer cannot race. The default is check_race_input() for the
  /// vehicle's footprint radius and ride height. @throws InputError naming the file and field.
  virtual void check(const World& world) const;
  /// Everything before the release. A plan whose status is not kExactSolution ends the race
  /// with an InputError that quotes plan->failure.
  virtual std::unique_ptr<RacePlan> plan(const World& world, const RaceOptions& options) const = 0;
  /// A fresh controller for one race of `plan` (made by this racer's plan()).
  virtual std::unique_ptr<Controller> controller(const World& world, const RacePlan& plan) const = 0;
};

/// A racer name the registry does not hold; what() lists the names it does.
class UnknownRacer : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Racers by name, in registration order. add() is not thread-safe; lookups are, once every
/// racer is added.
class RacerRegistry {
 public:
  /// The process's registry: the command line, Python and plugins share it. It starts empty; the
  /// programs register the built-in racers into it (register_builtin_racers()).
  static RacerRegistry& global();

  /// @throws std::invalid_argument for an empty or malformed name or one already registered.
  void add(std::shared_ptr<const Racer> racer);
  const Racer* find(std::string_view name) const;
  /// @throws UnknownRacer listing the known names.
  const Racer& get(std::string_view name) const;
  std::vector<const Racer*> racers() const;

 private:
  std::vector<std::shared_ptr<const Racer>> racers_;
};

/// Checks, plans (timed) and races. @throws InputError when the race cannot be run.
RaceResult run_race(const World& world, const Racer& racer, const RaceOptions& options);
/// Checks and plans, the planning timed into plan->planning_time_s.
/// @throws InputError when the race cannot be run or the plan's status is not kExactSolution.
std::unique_ptr<RacePlan> make_race_plan(const World& world, const Racer& racer, const RaceOptions& options);
/// Races a plan made by `racer`, from the release to the finish or the give-up time, with the
/// racer's controller or with `controller` (which must take the racer's vehicle's commands).
RaceResult race_plan(const World& world, const Racer& racer, const RacePlan& plan, const RaceOptions& options);
RaceResult race_plan(const World& world, const Racer& racer, const RacePlan& plan, Controller& controller,
                     const RaceOptions& options);
/// Fills a result's racer, seed and plan fields (planning time, path, racing line, trajectory).
void attach_plan(RaceResult& result, const Racer& racer, const RacePlan& plan, std::uint64_t seed);

}  // namespace vehsim
