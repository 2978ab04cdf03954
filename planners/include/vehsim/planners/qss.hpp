// Quasi-steady-state (QSS) speed profiles: the fastest a point mass goes along a fixed line when
// its grip depends on its speed, the lap-time simulation of racing: each point's speed held to
// what its curvature allows, then raised no faster than the drive and lowered no faster than
// the brakes allow, with what the corner leaves of the grip (a friction ellipse).
#pragma once

#include "vehsim/core/geometry.hpp"

#include <functional>
#include <vector>

namespace vehsim {

/// A vehicle's grip by speed (m/s -> m/s^2), and its top speed.
struct QssLimits {
  std::function<double(double)> drive_mps2, brake_mps2, lateral_mps2;
  double top_speed_mps = 0;
};

/// The fastest speed the lateral limit allows on a curvature: the greatest v (in steps of
/// 0.25 m/s, up to the top speed) with v^2 * curvature <= lateral(v).
double qss_corner_speed(const QssLimits& limits, double curvature_per_m);

/// The grip left for driving or braking while `lateral_mps2` of `limit_mps2` is in use.
double qss_share_left(double lateral_mps2, double limit_mps2);

/// The QSS speeds at the points `p` with their curvatures, stopping where `stops` says (a cusp).
/// Open (`closed` false): from rest at the first point to the last. Closed: a lap of the loop
/// that the last point closes to the first, the same speed each time round (a flying lap).
std::vector<double> qss_speeds(const std::vector<GroundPoint>& p, const std::vector<double>& curvature,
                               const QssLimits& limits, const std::vector<bool>& stops, bool closed);

/// The time at each point along `p` at the speeds `v`, from 0; closed, one more entry: the lap's
/// time back at the first point.
std::vector<double> qss_times(const std::vector<GroundPoint>& p, const std::vector<double>& v, bool closed);

/// Curvature at each point from the circle through it and the points `base` indices either side
/// (around the loop when closed).
std::vector<double> circle_curvature(const std::vector<GroundPoint>& p, std::size_t base, bool closed);

}  // namespace vehsim
