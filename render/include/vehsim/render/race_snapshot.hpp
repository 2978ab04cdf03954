// A snapshot scene from a race result (kept apart from vehsim_render, which needs no simulator).
#pragma once

#include "vehsim/render/snapshot.hpp"
#include "vehsim/sim/simulation.hpp"

namespace vehsim {

/// Title, planned path, driven trajectory (speed, heading from the velocity), collision points.
SnapshotScene race_scene(const World& world, const RaceResult& result);

}  // namespace vehsim
