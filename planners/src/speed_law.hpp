// The speed law every timing of a curve shares, one place for it: the friction-circle cap at a
// point, one step of the forward (traction) and backward (braking) passes, a segment's time.
// Internal to the planners library.
#pragma once

#include "vehsim/core/geometry.hpp"
#include "vehsim/planners/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace vehsim::speed_law {

/// Signed Menger curvature at interior point i of p from its two neighbours (0 when degenerate).
inline double curvature_at(const Path2& p, std::size_t i) {
  const GroundPoint a = p[i] - p[i - 1], b = p[i + 1] - p[i], c = p[i + 1] - p[i - 1];
  const double den = a.norm() * b.norm() * c.norm();
  return den > 1e-12 ? 2.0 * (a.x() * b.y() - a.y() * b.x()) / den : 0.0;
}

/// Highest speed on curvature kappa: the speed limit, or where the centripetal part alone uses
/// the whole friction circle.
inline double curvature_cap_mps(double kappa, const MotionLimits& lim) {
  const double k = std::abs(kappa);
  return k > 1e-9 ? std::min(lim.max_speed_mps, std::sqrt(lim.max_accel_mps2 / k)) : lim.max_speed_mps;
}

/// What the friction circle leaves for the tangential direction at `speed` on curvature k,
/// capped at `cap_mps2` when it is positive.
inline double tangential_mps2(double speed, double k, double a_max, double cap_mps2) {
  const double lat = speed * speed * std::abs(k);
  const double t = std::sqrt(std::max(0.0, a_max * a_max - lat * lat));
  return cap_mps2 > 0 ? std::min(t, cap_mps2) : t;
}

/// Speed after `ds` metres of full traction from `v` (plus gravity's `along_mps2`).
inline double accelerated_mps(double v, double kappa, double ds, const MotionLimits& lim, double along_mps2 = 0.0) {
  const double a = tangential_mps2(v, kappa, lim.max_accel_mps2, lim.max_drive_accel_mps2) + along_mps2;
  return std::sqrt(std::max(0.0, v * v + 2 * a * ds));
}

/// Highest speed `ds` metres before a point passed at `v_next` on curvature `kappa_next`, braking
/// fully (gravity's `along_mps2` at that point helps or hinders).
inline double braked_mps(double v_next, double kappa_next, double ds, const MotionLimits& lim,
                         double along_mps2 = 0.0) {
  const double d = tangential_mps2(v_next, kappa_next, lim.max_accel_mps2, lim.max_brake_decel_mps2) - along_mps2;
  return std::sqrt(std::max(0.0, v_next * v_next + 2 * d * ds));
}

/// Time over a segment of length ds between speeds v0 and v1 at constant tangential acceleration.
inline double segment_time_s(double ds, double v0, double v1) {
  const double vs = v0 + v1;
  return vs > 1e-12 ? 2 * ds / vs : 0.0;
}

}  // namespace vehsim::speed_law
