#include "vehsim/core/geometry.hpp"

#include <cmath>

namespace vehsim {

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
