// Saved runs read back for a snapshot: the trajectory.csv and plan.json that `run --out` writes.
#pragma once

#include "vehsim/render/snapshot.hpp"

#include <optional>
#include <string>

namespace vehsim {

/// Appends the rows of trajectory.csv text to `scene` (driven samples, and a collision point
/// wherever the collision count rises). Every row must hold all eleven fields t, x, y, z, vx, vy,
/// vz, ax, ay, az, collisions (a twelfth, ground_y, may follow), each a finite number.
/// @throws InputError naming `path` and the header or row.
void parse_trajectory_csv(const std::string& text, const std::string& path, SnapshotScene& scene);

/// Reads plan.json text: its "path" ([x, z] pairs, finite) into `scene`. Returns its "vehicle"
/// (none when it names none). @throws InputError naming `path` and the field.
std::optional<VehicleKind> parse_plan_json(const std::string& text, const std::string& path, SnapshotScene& scene);

}  // namespace vehsim
