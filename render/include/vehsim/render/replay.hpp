// Saved runs read back for a snapshot: the trajectory.csv and plan.json that `run --out` writes.
#pragma once

#include "vehsim/core/rules.hpp"
#include "vehsim/render/snapshot.hpp"

#include <optional>
#include <string>

namespace vehsim {

/// Most rows a trajectory.csv may have: a race of rules::kMaxGiveUpS, one row a step.
constexpr std::size_t kMaxTrajectoryRows = static_cast<std::size_t>(rules::kMaxGiveUpS * rules::kStepHz) + 1;
/// Largest plan.json read (a plan of kMaxPlanPoints in each list is under 300 MB). It is read as
/// it is parsed, holding its path only.
constexpr unsigned long long kMaxPlanFileBytes = 512ull << 20;

/// Appends the rows of trajectory.csv text to `scene` (driven samples, and a collision point
/// wherever the collision count rises). Every row must hold all eleven fields t, x, y, z, vx, vy,
/// vz, ax, ay, az, collisions (a twelfth, ground_y, may follow), each a finite number; at most
/// kMaxTrajectoryRows rows. @throws InputError naming `path` and the header or row.
void parse_trajectory_csv(const std::string& text, const std::string& path, SnapshotScene& scene);
/// parse_trajectory_csv() of the file at `path`, read a row at a time.
void read_trajectory_csv(const std::string& path, SnapshotScene& scene);

/// Reads plan.json text: its "path" ([x, z] pairs, finite, at most kMaxPlanPoints) into `scene`.
/// Returns its "vehicle" (none when it names none). @throws InputError naming `path` and the
/// field.
std::optional<VehicleKind> parse_plan_json(const std::string& text, const std::string& path, SnapshotScene& scene);
/// parse_plan_json() of the file at `path` (at most kMaxPlanFileBytes), parsed as it is read.
std::optional<VehicleKind> read_plan_json(const std::string& path, SnapshotScene& scene);

}  // namespace vehsim
