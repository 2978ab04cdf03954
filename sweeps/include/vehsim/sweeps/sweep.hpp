// Sweeps: a grid of races given by a JSON spec, expanded in a fixed order so that run k is the
// same race on every machine, and split into deterministic shards for a cluster.
#pragma once

#include "vehsim/sim/racer.hpp"
#include "vehsim/worlds/world.hpp"

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace vehsim {

/// One world of a sweep: a terrain or map file, or a query of a MovingAI scenario file on a map.
struct SweepWorld {
  std::string name;          ///< as the spec names the file; a query adds "#<scenario file>:<line>"
  std::string file;          ///< the path to open
  WorldOverrides overrides;  ///< a query's start, goal, goal tolerance and cell size
  /// A query's scenario file and line, and the map size the line states (checked on loading).
  std::string scenario_file;
  std::size_t scenario_line = 0;  ///< 0 for a terrain or map file given in `worlds`
  int map_width = 0, map_height = 0;
  bool is_query() const { return scenario_line != 0; }
};

/// A sweep spec, read from JSON:
///   {"worlds": ["worlds/dd2438/*.json", "my_maps/"], "racers": ["drone", "car"],
///    "seeds": [1, "3-5"], "options": {"planner_iterations_after_solution": [1000, 3000]},
///    "movingai": [{"map": "maps/room.map", "scen": "maps/room.map.scen", "buckets": "3-27",
///                  "count": 20, "cell_size_m": 8, "goal_tolerance_m": 4}]}
/// `worlds`: files, directories (their .json terrains, sorted) and globs (matches sorted), relative
/// to the spec's directory unless absolute. `movingai`: query sets, each the lines of a scenario
/// file (default: the map's name + ".scen") whose bucket is in `buckets` (a whole number or "A-B";
/// default all), `count` of them (default all) spread evenly over those lines in file order, on
/// the map at `cell_size_m` metres per cell (required: the format has no scale), each a world
/// named "<map>#<scenario file name>:<line>" after the `worlds`. At least one of `worlds` and
/// `movingai`.
/// `racers` (or `vehicles`): registered racer names. `seeds`: whole numbers and inclusive ranges
/// "A-B". `options` (may be left out): an option by name and the list of its values: a race
/// option (race_option_specs()) or a tuning parameter that every racer of the spec declares
/// (Racer::params()).
struct SweepSpec {
  std::vector<SweepWorld> worlds;  ///< expanded, in the spec's order
  std::vector<std::string> racers;
  std::vector<std::uint64_t> seeds;
  std::vector<std::pair<std::string, std::vector<double>>> options;  ///< sorted by name
  std::set<std::string> flags;  ///< the options that are true/false (their values are 1 and 0)
  bool is_flag(const std::string& option) const { return flags.count(option) != 0; }
};

/// One race of a sweep.
struct SweepRun {
  std::size_t index = 0;  ///< position in the expanded grid
  std::size_t world = 0;  ///< index into SweepSpec::worlds
  std::string racer;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, double>> options;  ///< one value per spec option
};

/// Most runs one spec may expand to.
constexpr std::size_t kMaxSweepRuns = 1'000'000;

/// Reads and checks a spec (racer names against `registry`).
/// @throws InputError naming `path` and the field ("seeds[2]", "options.give_up_s[0]").
SweepSpec parse_sweep_spec(const std::string& text, const std::string& path, const RacerRegistry& registry);

/// The runs in their fixed order: worlds outermost, then racers, then seeds, then the options'
/// values (options sorted by name, the last varying fastest).
std::vector<SweepRun> expand_sweep(const SweepSpec& spec);

/// Shard k of n (1 <= k <= n): the runs whose index is k - 1 modulo n (round-robin, so every shard
/// gets a share of every world and racer).
std::vector<SweepRun> sweep_shard(const std::vector<SweepRun>& runs, int k, int n);

/// `base` with the run's seed and option values.
RaceOptions sweep_race_options(const SweepRun& run, RaceOptions base = {});

}  // namespace vehsim
