// A snapshot scene from a race result: the result is plain data (vehsim/core/race_result.hpp).
#pragma once

#include "vehsim/core/race_result.hpp"
#include "vehsim/render/snapshot.hpp"

namespace vehsim {

/// Title, planned path, driven trajectory (speed, heading from the velocity), collision points.
SnapshotScene race_scene(const World& world, const RaceResult& result);

}  // namespace vehsim
