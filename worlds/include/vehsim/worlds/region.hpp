// The part of a map a race can use, and the rasters that cover it. Planning and proof grids
// cover this region instead of the whole map, so their memory and time follow what the race
// needs, not how far the map extends.
#pragma once

#include "vehsim/worlds/world.hpp"

namespace vehsim {

/// Margin around the start, the goal and the walls that a race region keeps: room to turn a car
/// and to smooth a racing line beyond the last wall a shortest path can bend around.
constexpr double kRaceRegionMarginM = 50.0;

/// The part of the map a race from start to goal can need: on a flat world, the bounding box of
/// the start, the goal region and every wall, grown by `margin_m` and clipped to the map. A
/// shortest path among obstacles bends only around their corners, so it stays in the convex hull
/// of its ends and the obstacles, which this box contains. Over a heightfield the ground itself
/// shapes the way (steep slopes close it, hills cost climbing): the whole map.
Box2 race_region(const World& world, double margin_m = kRaceRegionMarginM);

/// Side of the square cells of a raster over `region`: `finest_m`, or coarser so that no side
/// has more than `max_cells_per_side` cells.
double raster_cell_m(const Box2& region, double finest_m, int max_cells_per_side);

}  // namespace vehsim
