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
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace vehsim {

/// A number a race can be given by name (vehsim/sim/options.hpp): a race option or a racer's
/// tuning parameter, with its kind, range, default and a line of help.
enum class OptionKind { kWhole, kNumber, kFlag };
struct OptionSpec {
  std::string name;  ///< carries the unit, as every field does ("slow_back_m")
  OptionKind kind = OptionKind::kNumber;
  double min = 0, max = 0;
  double default_value = 0;
  std::string help;
};

/// Largest seed, 2^63 - 1: the lap-time database stores seeds as SQLite's signed 64-bit
/// integers, so every seed vehsim takes is stored and compared as the number it is.
constexpr std::uint64_t kMaxSeed = 9'223'372'036'854'775'807ull;
/// Longest message of a racer's (an exception's what(), a plan's failure) a refusal repeats;
/// longer ones are cut, control characters escaped.
constexpr std::size_t kMaxRacerMessageBytes = 1000;

/// How one race is run; planner budgets for racers that plan by iterations.
class BoundCache;

struct RaceOptions {
  std::uint64_t seed = 1;              ///< 0 to kMaxSeed
  bool collision_penalty = true;       ///< the course's: each collision halves the acceleration limit
  double give_up_s = rules::kGiveUpS;  ///< counted as did-not-finish
  long planner_iterations = 60000;     ///< deterministic budget (hard cap)
  /// Stop this long after the first solution. The drone's first solution is its any-angle guide,
  /// within a few percent of the shortest already: a thousand iterations refine it.
  long planner_iterations_after_solution = 1000;
  double planner_time_s = 0.0;  ///< optional wall-clock cap (breaks bit-identical replays)
  /// Threads a racer may plan on (0: the machine's); the plan is the same for any number.
  int planner_threads = 0;
  /// The racer's tuning parameters by name (Racer::params()), over its defaults; checked before
  /// planning (an unknown name or a value out of range is refused).
  std::map<std::string, double> racer_params;
  /// Where the race's lower bound is kept for the next races on the world (a sweep's cache,
  /// say); none: it is computed for this race.
  BoundCache* bounds = nullptr;
  /// The simulation of a race of `world`: a circuit's give-up time scales with its laps
  /// (circuit_give_up_s), never below give_up_s.
  SimulationOptions simulation(const World& world) const;
  Termination planner_budget() const { return {planner_iterations, planner_time_s, planner_iterations_after_solution}; }
};

/// Thrown by a racer's plan() that cannot plan: the race is refused with `status` and what().
class PlanningFailed : public std::runtime_error {
 public:
  PlanningFailed(PlannerStatus status, const std::string& why) : std::runtime_error(why), status_(status) {}
  PlannerStatus status() const { return status_; }

 private:
  PlannerStatus status_;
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
  /// The tuning parameters it takes by name in RaceOptions::racer_params (none by default).
  virtual std::vector<OptionSpec> params() const { return {}; }
  /// Refuses a world this racer cannot race. The default is check_race_input() for the
  /// vehicle's footprint radius and ride height. @throws InputError naming the file and field.
  virtual void check(const World& world) const;
  /// Everything before the release. A plan whose status is not kExactSolution, or a
  /// PlanningFailed thrown, ends the race with an InputError that quotes the failure.
  virtual std::unique_ptr<RacePlan> plan(const World& world, const RaceOptions& options) const = 0;
  /// A fresh controller for one race of `plan` (made by this racer's plan()).
  virtual std::unique_ptr<Controller> controller(const World& world, const RacePlan& plan) const = 0;
};

/// A racer name the registry does not hold; what() lists the names it does.
class UnknownRacer : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A racer whose plans are of its own type `PlanT` (a RacePlan with what its controller needs):
/// it implements plan_for() and controller_for(), and gets its own plan back typed.
///
///   struct MyPlan : RacePlan { std::vector<Pose2> poses; };
///   class MyRacer final : public TypedRacer<MyPlan> {
///     std::unique_ptr<MyPlan> plan_for(const World&, const RaceOptions&) const override;
///     std::unique_ptr<Controller> controller_for(const World&, const MyPlan&) const override;
///     ...name(), description(), vehicle()
///   };
template <class PlanT>
class TypedRacer : public Racer {
  static_assert(std::is_base_of_v<RacePlan, PlanT>, "a racer's plan type derives from RacePlan");

 public:
  std::unique_ptr<RacePlan> plan(const World& world, const RaceOptions& options) const final {
    return plan_for(world, options);
  }
  /// @throws std::invalid_argument for a plan that is not a PlanT (another racer's).
  std::unique_ptr<Controller> controller(const World& world, const RacePlan& plan) const final {
    const auto* own = dynamic_cast<const PlanT*>(&plan);
    if (!own) throw std::invalid_argument("racer '" + name() + "' was given a plan of another racer");
    return controller_for(world, *own);
  }

 protected:
  virtual std::unique_ptr<PlanT> plan_for(const World& world, const RaceOptions& options) const = 0;
  virtual std::unique_ptr<Controller> controller_for(const World& world, const PlanT& plan) const = 0;
};

/// Where a race of a vehicle starts and must end, on the ground plane: the pose of the vehicle's
/// measured position at the release (the world's start, heading +z), and the disc that position
/// must enter to finish (the goal tolerance at the height the vehicle has at the goal). A car's
/// planner that plans the rear axle takes start.ahead(CarParams::rear_wheel_z_m).
struct RaceRegion {
  Pose2 start;
  GoalDisc goal;
};
RaceRegion race_region(const World& world, const Vehicle& vehicle);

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
