// Lap-time baselines: what `vehsim race --write-baseline` (and vehsim.regression in Python)
// records and `--check` compares. The file is JSON: {"tolerance": 0.01, "runs": [{world, racer,
// vehicle, seed, finished, race_time_s, collisions, path_length_m, trajectory_hash}, ...]}.
#pragma once

#include "vehsim/sim/simulation.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace vehsim {

struct BaselineRun {
  std::string world;
  std::string racer;    ///< registered name ("vehicle" in files written before racers had names)
  std::string vehicle;  ///< kind, "drone" or "car"
  std::uint64_t seed = 1;
  bool finished = false;
  double race_time_s = 0;
  int collisions = 0;
  double path_length_m = 0;
  std::string trajectory_hash;
};

struct Baseline {
  double tolerance = 0.01;  ///< a run slower than its baseline by more than this share regresses
  std::vector<BaselineRun> runs;
};

/// Reads a lap-time baseline file (at most kMaxInputFileBytes). @throws InputError naming the file
/// and the field.
Baseline read_baseline(const std::string& path);
/// The same from baseline JSON text; `path` labels errors.
Baseline parse_baseline(const std::string& text, const std::string& path);
void write_baseline(const Baseline& b, const std::string& path);
BaselineRun baseline_run(const RaceResult& r);
/// The run as a RaceResult of those fields (the rest left as made), for the one serializer.
RaceResult as_result(const BaselineRun& run);
/// The fields of a race a baseline keeps, written by summary_json(r, kBaselineFields).
extern const std::vector<std::string> kBaselineFields;
/// One baseline run as a JSON object, as the baseline file holds it.
std::string baseline_run_json(const BaselineRun& run);

struct Comparison {
  bool regression = false;
  std::string verdict;  ///< "ok", "faster", "SLOWER", "DNF", "COLLIDED", plus notes
};

/// Compares a new run with its baseline. Slower by more than `tolerance`, not finishing or any
/// collision is a regression; faster passes; the same time with another trajectory is a note.
Comparison compare_run(const BaselineRun& old_run, const BaselineRun& new_run, double tolerance);

}  // namespace vehsim
