// `vehsim replay`: saved runs raced against each other on one clock, as a video.
#pragma once

#include "cli_common.hpp"
#include "vehsim/worlds/world.hpp"

#include <string>
#include <vector>

namespace vehsim {

struct ReplayArgs {
  /// `vehsim run --out` directories, RESULTS.jsonl:LINE (a line of a sweep's results) or
  /// DB.sqlite:ID (a race of the lap-time database); the last two are raced again.
  std::vector<std::string> runs;
  std::vector<std::string> plugins;  ///< for the racers of results lines
  std::string world;                 ///< the world they raced on
  WorldOverrides world_overrides;    ///< --start, --goal, --cell-size ... as on `run`
  std::string video;
  cli::PictureOptions pic;
};

/// @throws InputError for a run that cannot be read, runs of another world, or bad video options.
int cmd_replay(const ReplayArgs& args);

}  // namespace vehsim
