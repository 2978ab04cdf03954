// Reference figures of the DD2438 race (see README): the course's best times and the physical
// bounds on the five shipped terrains. Data, used to print leaderboards beside our own times.
#pragma once

#include <optional>
#include <string>

namespace vehsim {

struct CourseReference {
  double best_car_s, best_drone_s;
  double drone_lower_bound_s;    ///< distance-only bound at 15 m/s, 15 m/s^2
  double drone_achievable_s;     ///< best verified exact-model drone time
  double drone_shortest_path_m;  ///< exact shortest path for the 2.7 m disc to the goal region
  double car_shortest_path_m;    ///< same for a 1.2 m disc, 10 m goal radius
};

/// Reference for "terrainA" … "terrainE"; nothing for other worlds.
std::optional<CourseReference> course_reference(const std::string& world_name);

}  // namespace vehsim
