// A snapshot scene from a race result: the result is plain data (vehsim/core/race_result.hpp).
#pragma once

#include "vehsim/core/race_result.hpp"
#include "vehsim/render/snapshot.hpp"
#include "vehsim/render/video.hpp"

namespace vehsim {

/// Title, planned path, driven trajectory (speed, heading from the velocity), collision points.
SnapshotScene race_scene(const World& world, const RaceResult& result);

/// The race as a video shows it: race_scene() under a short title (world, racer, seed), labelled
/// by its racer, with its finish.
VideoRun race_video_run(const World& world, const RaceResult& result);

}  // namespace vehsim
