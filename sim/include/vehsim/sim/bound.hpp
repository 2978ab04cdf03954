// A certified lower bound on a race: no racer of the vehicle can finish the world faster.
#pragma once

#include "vehsim/vehicles/vehicle.hpp"
#include "vehsim/worlds/world.hpp"

#include <optional>
#include <string>

namespace vehsim {

/// Most walls a world may have for race_bound() to compute its bound (the tangent graph grows
/// with their square); beyond, the bound is none.
constexpr std::size_t kMaxBoundWalls = 150;

/// A race's lower bound and what it rests on.
struct RaceBound {
  std::optional<double> lower_bound_s;  ///< none where vehsim computes none (see `assumes`)
  double path_m = 0;                    ///< the shortest path of the vehicle's disc into the goal region
  std::string assumes;                  ///< one line: how it is computed and what it leaves out
};

/// The exact shortest path of the vehicle's footprint disc from the start into the goal region
/// among the walls (shortest_disc_path()), timed:
/// - drone: from rest at the course drone's speed and acceleration limits, turns free; over a
///   heightfield its ground track bounds its 3D path;
/// - car: by its own full-throttle run straight ahead from the release on flat ground, simulated
///   in Bullet for each race, turns and braking free; none over a heightfield, where a
///   downhill can beat that run.
/// None for worlds of more than kMaxBoundWalls walls. Thread-safe.
RaceBound race_bound(const World& world, const Vehicle& vehicle);

}  // namespace vehsim
