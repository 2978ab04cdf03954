// Race results on disk and on stdout: summary JSON, per-step trajectory CSV, plan JSON.
#pragma once

#include "vehsim/sim/race.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace vehsim {

/// The summary object printed by `vehsim run --json` and written to summary.json.
nlohmann::json summary_json(const RaceResult& r);
/// Planned path, racing line and timed trajectory.
nlohmann::json plan_json(const RaceResult& r);
/// Writes DIR/trajectory.csv, DIR/plan.json and DIR/summary.json (DIR is created).
void write_race_outputs(const RaceResult& r, const std::string& dir);
void write_trajectory_csv(const RaceResult& r, const std::string& path);

}  // namespace vehsim
