// What the car's measuring tools (vehsim_car_bound, vehsim_car_reference) drive on and with: a
// flat world without walls, and full throttle straight ahead.
#pragma once

#include "vehsim/core/control.hpp"
#include "vehsim/worlds/world.hpp"

#include <cstdio>

namespace vehsim::bench {

/// A flat world of one open cell over [x_low, x_high] x [z_low, z_high], with its start and goal
/// on the ground (the car is released at the start facing +z).
inline World open_ground(double x_low, double x_high, double z_low, double z_high, const GroundPoint& start,
                         const GroundPoint& goal) {
  char text[512];
  std::snprintf(text, sizeof text,
                R"({"x_low": %g, "x_high": %g, "x_N": 1, "z_low": %g, "z_high": %g, "z_N": 1,
                    "start_pos": {"x": %g, "y": 0, "z": %g}, "goal_pos": {"x": %g, "y": 0, "z": %g},
                    "traversability": [[0.0]]})",
                x_low, x_high, z_low, z_high, start.x(), start.y(), goal.x(), goal.y());
  return parse_course_terrain(text, "open_ground.json");
}

/// Full throttle, wheels straight, every step.
class FullThrottle final : public Controller {
 public:
  Command command(const Observation&) override { return CarCommand{0.0, 1.0, 0.0, 0.0}; }
};

}  // namespace vehsim::bench
