// Worlds made from an occupancy grid (MovingAI maps, ROS map_server maps). Private to
// vehsim_worlds.
#pragma once

#include "vehsim/worlds/world.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace vehsim {

/// The flat world of a `width` x `height` grid of `cell_m` cells whose corner of least x and z is
/// `low_m`; `wall` flags the cells (index column * height + row, row r at z = low + r cell). Start
/// and goal at the map's centre until overridden. @throws InputError naming `cell_field` for a
/// map too large.
World grid_map_world(const std::string& path, int width, int height, const GroundPoint& low_m, double cell_m,
                     std::vector<std::uint8_t> wall, const std::string& cell_field);

/// Refuses a grid of more than kMaxGridCells, before anything is allocated for it; `product`
/// names the two counts as the file gives them ("x_N * z_N").
void check_grid_cells(int a, int b, const std::string& path, const std::string& field, const std::string& product);

}  // namespace vehsim
