// Race results on disk and on stdout: summary JSON, per-step trajectory CSV, plan JSON.
#pragma once

#include "vehsim/sim/simulation.hpp"

#include <string>
#include <vector>

namespace vehsim {

/// The summary object printed by `vehsim run --json` and written to summary.json, as one line
/// of JSON: world, racer, vehicle, seed, finished, race_time_s, planning_time_s, collisions,
/// path_length_m, max_speed_mps, max_accel_mps2, steps, trajectory_hash and every metric.
std::string summary_json(const RaceResult& r);
/// The same object with only `fields` (in the summary's own key order), as a baseline keeps it.
std::string summary_json(const RaceResult& r, const std::vector<std::string>& fields, int indent = -1);
/// A summary read back: every field summary_json() writes, into a RaceResult (steps, paths and
/// collision points empty; "steps" is checked, not kept; the other numbers are metrics).
/// summary_json(parse_summary_json(summary_json(r))) == summary_json(r).
/// @throws InputError(path, field, ...) for a field missing or of the wrong type.
RaceResult parse_summary_json(const std::string& text, const std::string& path);
/// Planned path, racing line and timed trajectory, as indented JSON.
std::string plan_json(const RaceResult& r);
/// Writes DIR/trajectory.csv, DIR/plan.json and DIR/summary.json (DIR is created).
/// @throws std::runtime_error naming the file that could not be written.
void write_race_outputs(const RaceResult& r, const std::string& dir);
void write_trajectory_csv(const RaceResult& r, const std::string& path);

}  // namespace vehsim
