#include "vehsim/core/geometry.hpp"

#include <cmath>

namespace vehsim {

Pose2 Pose2::ahead(double distance_m) const {
  return {x_m + distance_m * std::cos(heading_rad), z_m + distance_m * std::sin(heading_rad), heading_rad};
}

Path2 shifted_along_tangent(const Path2& path, double distance_m) {
  Path2 out;
  out.reserve(path.size());
  for (std::size_t i = 0; i < path.size(); ++i)
    out.push_back(path[i] + distance_m * path_tangent(path, i).normalized());
  return out;
}

double path_length_m(const Path2& path) {
  double len = 0;
  for (std::size_t k = 1; k < path.size(); ++k) len += (path[k] - path[k - 1]).norm();
  return len;
}

double wrap_angle(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

}  // namespace vehsim
