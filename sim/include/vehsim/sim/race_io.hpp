// Race results on disk and on stdout: summary JSON, per-step trajectory CSV, plan JSON.
#pragma once

#include "vehsim/sim/simulation.hpp"

#include <string>

namespace vehsim {

/// The summary object printed by `vehsim run --json` and written to summary.json, as one line
/// of JSON: world, racer, vehicle, seed, finished, race_time_s, planning_time_s, collisions,
/// path_length_m, max_speed_mps, max_accel_mps2, steps, trajectory_hash and every metric.
std::string summary_json(const RaceResult& r);
/// Planned path, racing line and timed trajectory, as indented JSON.
std::string plan_json(const RaceResult& r);
/// Writes DIR/trajectory.csv, DIR/plan.json and DIR/summary.json (DIR is created).
/// @throws std::runtime_error naming the file that could not be written.
void write_race_outputs(const RaceResult& r, const std::string& dir);
void write_trajectory_csv(const RaceResult& r, const std::string& path);

}  // namespace vehsim
