// Reading a course terrain's optional "heightfield" object (inline heights, a text grid or a
// greyscale PNG). Private to vehsim_worlds.
#pragma once

#include "vehsim/worlds/world.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace vehsim {

/// The heightfield that `spec` describes for the world file `world_path` (files are relative to
/// it). @throws InputError naming the file and the field.
/// The "heightfield" object of a course terrain over `grid`'s rectangle. Throws InputError.
HeightField read_heightfield(const nlohmann::json& spec, const std::string& world_path, const TerrainGrid& grid);

}  // namespace vehsim
