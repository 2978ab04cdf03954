#include "sweep_command.hpp"

#include "flag_errors.hpp"
#include "vehsim/core/error.hpp"
#include "vehsim/core/output_file.hpp"
#include "vehsim/sweeps/sweep_runner.hpp"

#include <cstdio>
#include <iostream>

#ifndef VEHSIM_VERSION
#define VEHSIM_VERSION "unknown"
#endif
#include "vehsim_git_commit.hpp"  // VEHSIM_GIT_COMMIT, generated at build time (cmake/git_commit.cmake)

namespace vehsim {

namespace {

/// "K/N" with 1 <= K <= N.
std::pair<int, int> parse_shard(const std::string& text) {
  int k = 0, n = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || k < 1 || k > n)
    throw InputError("(command line)", "--shard", "expected K/N with 1 <= K <= N, got '" + text + "'");
  return {k, n};
}

}  // namespace

int cmd_sweep(const SweepArgs& a) {
  const SweepSpec spec = parse_sweep_spec(read_input_file(a.spec), a.spec, RacerRegistry::global());
  std::vector<SweepRun> runs = expand_sweep(spec);
  if (a.shard) {
    const auto [k, n] = parse_shard(*a.shard);
    runs = sweep_shard(runs, k, n);
  }
  if (a.list) {
    for (const SweepRun& r : runs) std::cout << sweep_run_json(spec, r) << "\n";
    return 0;
  }
  if (a.out.empty()) throw InputError("(command line)", "--out", "give the results file (or --list)");
  SweepRaceOptions options;
  options.jobs = a.jobs;
  options.build = {VEHSIM_VERSION, VEHSIM_GIT_COMMIT};
  options.log = &std::cerr;
  options.isolate = a.isolate;
  with_flag_names({{"results file", "--out"}},
                  [&] { return race_sweep(spec, runs, a.out, RacerRegistry::global(), options); });
  return 0;
}

}  // namespace vehsim
