// A snapshot scene from a race result: the result is plain data (vehsim/core/race_result.hpp).
#pragma once

#include "vehsim/render/snapshot.hpp"
#include "vehsim/core/race_result.hpp"

namespace vehsim {

/// Title, planned path, driven trajectory (speed, heading from the velocity), collision points.
SnapshotScene race_scene(const World& world, const RaceResult& result);

}  // namespace vehsim
