// `vehsim replay`: saved runs raced against each other on one clock, as a video.
#pragma once

#include "cli_common.hpp"

#include <string>
#include <vector>

namespace vehsim {

struct ReplayArgs {
  std::vector<std::string> runs;  ///< `vehsim run --out` directories
  std::string world;              ///< the world they raced on
  double cell_size_m = 1.0;       ///< for a MovingAI map
  std::string video;
  cli::PictureOptions pic;
};

/// @throws InputError for a run that cannot be read, runs of another world, or bad video options.
int cmd_replay(const ReplayArgs& args);

}  // namespace vehsim
