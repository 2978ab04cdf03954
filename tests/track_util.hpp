// Synthetic circuits for the tests: TUM track text of closed curves of known geometry.
#pragma once

#include "vehsim/core/geometry.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

namespace vehsim::test {

/// A TUM track file of the closed curve c(u), u in [0, 1), at `n` points, `right` and `left` wide.
inline std::string track_text(const std::function<GroundPoint(double)>& c, int n, double right = 5, double left = 5) {
  std::string out = "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";
  char row[160];
  for (int k = 0; k < n; ++k) {
    const GroundPoint p = c(static_cast<double>(k) / n);
    std::snprintf(row, sizeof row, "%.9f,%.9f,%.3f,%.3f\n", p.x(), p.y(), right, left);
    out += row;
  }
  return out;
}

/// An oval run counter-clockwise: straights of 100 m along y = -50 and y = 50, half circles of
/// radius 50 at x = 0 and x = 100, starting at (50, -50) heading +x.
inline GroundPoint oval(double u) {
  const double straight = 100, r = 50, length = 2 * straight + 2 * M_PI * r;
  double s = u * length;
  if (s < straight / 2) return {50 + s, -r};
  s -= straight / 2;
  if (s < M_PI * r) return {100 + r * std::sin(s / r), -r * std::cos(s / r)};
  s -= M_PI * r;
  if (s < straight) return {100 - s, r};
  s -= straight;
  if (s < M_PI * r) return {-r * std::sin(s / r), r * std::cos(s / r)};
  s -= M_PI * r;
  return {s, -r};
}

/// A figure of eight (a lemniscate of Gerono, 200 m across each lobe) whose centre line crosses
/// itself at the origin, starting at the right lobe's far end.
inline GroundPoint eight(double u) {
  const double t = M_PI / 2 + 2 * M_PI * u;
  return {200 * std::sin(t), 200 * std::sin(t) * std::cos(t)};
}

}  // namespace vehsim::test
