// `vehsim sweep`: races the runs of a sweep spec (or one shard of them) into a JSON Lines file.
#pragma once

#include <optional>
#include <string>

namespace vehsim {

struct SweepArgs {
  std::string spec;                  ///< the spec file
  std::string out;                   ///< JSON Lines results; empty with `list`
  std::optional<std::string> shard;  ///< "K/N"; not given: all runs (given empty: refused)
  int jobs = 1;                      ///< races at once; results do not depend on it
  bool list = false;                 ///< print the runs instead of racing them
  bool isolate = false;              ///< each race in a child process (SweepRaceOptions::isolate)
};

/// Exit status 0 when every run of the shard has its line in `out` (raced now or before).
/// @throws InputError for a bad spec, shard, world or output file.
int cmd_sweep(const SweepArgs& args);

}  // namespace vehsim
