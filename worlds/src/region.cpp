#include "vehsim/worlds/region.hpp"

#include <algorithm>

namespace vehsim {

Box2 race_region(const World& w, double margin_m) {
  const TerrainGrid& g = w.grid;
  const Box2 map{{g.x_low_m, g.z_low_m}, {g.x_high_m, g.z_high_m}};
  if (w.has_heightfield) return map;
  const GroundPoint reach(w.goal_tolerance_m, w.goal_tolerance_m);
  Box2 r{w.start_ground().cwiseMin(w.goal_ground() - reach), w.start_ground().cwiseMax(w.goal_ground() + reach)};
  for (const Box2& b : w.walls) {
    r.min_m = r.min_m.cwiseMin(b.min_m);
    r.max_m = r.max_m.cwiseMax(b.max_m);
  }
  const GroundPoint grow(margin_m, margin_m);
  return {(r.min_m - grow).cwiseMax(map.min_m), (r.max_m + grow).cwiseMin(map.max_m)};
}

double raster_cell_m(const Box2& region, double finest_m, int max_cells_per_side) {
  const GroundPoint size = region.size();
  return std::max(finest_m, std::max(size.x(), size.y()) / max_cells_per_side);
}

}  // namespace vehsim
