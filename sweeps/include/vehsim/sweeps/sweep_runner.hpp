// Racing a sweep: the runs of a spec (or one shard of them) raced into a JSON Lines results file,
// one line a race, resumable after a kill from the file's ".partial" beside it.
#pragma once

#include "vehsim/sim/racer.hpp"
#include "vehsim/sweeps/sweep.hpp"

#include <ostream>
#include <string>
#include <vector>

namespace vehsim {

/// What every results line records of the build that raced it.
struct SweepBuild {
  std::string vehsim_version = "unknown";
  std::string git_commit = "unknown";
};

struct SweepRaceOptions {
  int jobs = 1;                 ///< races at once; the results do not depend on it
  SweepBuild build;             ///< recorded in every line
  std::ostream* log = nullptr;  ///< progress lines ("N runs in this shard, K already done"), or none
  /// Each race in a child process of its own: a racer that crashes (a signal, exit(), abort())
  /// costs its run only, whose line says so under "refused". Off: races run in this process, and
  /// a racer that calls exit() ends it with status 2.
  bool isolate = false;
};

/// The run's coordinates in the grid as one JSON object (run, world_file, racer, seed, options),
/// as they name it in a results file.
std::string sweep_run_json(const SweepSpec& spec, const SweepRun& run);

/// Races `runs` (of `spec`) into `results_path`, whole in run order or not at all. Lines already in
/// RESULTS.partial for these runs are kept and not raced again; each batch of `jobs` races is
/// appended there as it finishes. A world a racer refuses is a result too (its line says why).
/// @return false when `results_path` already held exactly these runs (nothing raced), true when
///   they were raced now.
/// @throws InputError naming the file: field "results file" for an output that cannot be
///   written or holds other runs; a world, map or query that does not load.
bool race_sweep(const SweepSpec& spec, const std::vector<SweepRun>& runs, const std::string& results_path,
                const RacerRegistry& registry, const SweepRaceOptions& options = {});

}  // namespace vehsim
