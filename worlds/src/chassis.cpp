#include "vehsim/worlds/chassis.hpp"

#include "vehsim/worlds/ground.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vehsim {

namespace {

/// The plane height = c0 + c1 along + c2 across nearest the four wheel heights (rear left, rear
/// right, front left, front right) in the least-squares sense. The wheels stand symmetric about the
/// centre line, so the fit is the axles' mean heights joined by a straight line, rolled by the
/// mean difference between the left and the right wheels.
Eigen::Vector3d plane_fit(const CarUnderbody& b, const Eigen::Vector4d& h) {
  const double rear = 0.5 * (h[0] + h[1]), front = 0.5 * (h[2] + h[3]);
  return {rear, (front - rear) / b.front_wheel_along_m, (h[0] - h[1] + h[2] - h[3]) / (4 * b.wheel_across_m)};
}

/// The underside's centre, along from the rear axle.
double centre_along_m(const CarUnderbody& b) { return 0.5 * (b.rear_along_m + b.front_along_m); }

}  // namespace

ChassisFit chassis_fit(const World& world, const CarUnderbody& b, const Pose2& pose) {
  ChassisFit fit;
  fit.clearance_m = b.rest_clearance_m;
  fit.lowest_m = {pose.x_m, pose.z_m};
  if (!world.has_heightfield) return fit;
  const GroundPoint ahead(std::cos(pose.heading_rad), std::sin(pose.heading_rad));
  const GroundPoint left(-ahead.y(), ahead.x());
  const GroundPoint origin(pose.x_m, pose.z_m);
  auto at = [&](double along, double across) -> GroundPoint { return origin + along * ahead + across * left; };
  const double w = b.wheel_across_m, l = b.front_wheel_along_m;
  const double wheel_along[4] = {0, 0, l, l}, wheel_across[4] = {w, -w, w, -w};
  Eigen::Vector4d h;
  for (int k = 0; k < 4; ++k) h[k] = ground_height_m(world, at(wheel_along[k], wheel_across[k]));
  const Eigen::Vector3d c = plane_fit(b, h);
  for (int k = 0; k < 4; ++k) {
    const double off = h[k] - (c[0] + c[1] * wheel_along[k] + c[2] * wheel_across[k]);
    fit.compression_m = std::max(fit.compression_m, off);  // ground above the plane pushes the wheel up
    fit.twist_m = std::max(fit.twist_m, std::abs(off));
  }
  const int n_along =
      std::max(2, static_cast<int>(std::ceil((b.front_along_m - b.rear_along_m) / kChassisSampleM)) + 1);
  const int n_across = std::max(2, static_cast<int>(std::ceil(2 * b.half_width_m / kChassisAcrossSampleM)) + 1);
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_along; ++i) {
    const double along = b.rear_along_m + (b.front_along_m - b.rear_along_m) * i / (n_along - 1);
    for (int j = 0; j < n_across; ++j) {
      const double across = -b.half_width_m + 2 * b.half_width_m * j / (n_across - 1);
      const GroundPoint q = at(along, across);
      const double clear = c[0] + c[1] * along + c[2] * across + b.rest_clearance_m - ground_height_m(world, q);
      if (clear < lowest) lowest = clear, fit.lowest_m = q;
    }
  }
  fit.clearance_m = lowest;
  return fit;
}

bool chassis_blocked_at_every_heading(const World& world, const CarUnderbody& b, const GroundPoint& centre,
                                      double keep_m, int headings) {
  if (!world.has_heightfield) return false;
  // Between the wheels the fitted plane strays at most a quarter of the wheels' ground span beyond
  // it (a roll fitted to three wheels against the fourth), and beyond the axles it strays further by
  // the longer overhang's share of the wheelbase: an underside over ground spanning less than its
  // clearance allows, so stretched, cannot touch it.
  const double half_length_m = 0.5 * (b.front_along_m - b.rear_along_m);
  const double reach_m = std::hypot(half_length_m, std::max(b.half_width_m, b.wheel_across_m));
  const GroundSpan span = ground_span_in_disc(world, centre, reach_m);
  const double overhang_m = std::max(b.front_along_m - b.front_wheel_along_m, -b.rear_along_m);
  const double stretch = 2 + 2 * overhang_m / b.front_wheel_along_m;
  const double range_m = span.high_m - span.low_m;
  if (stretch * range_m < b.rest_clearance_m - keep_m && range_m <= b.suspension_travel_m) return false;
  const double back_m = centre_along_m(b);
  for (int k = 0; k < headings; ++k) {  // the first heading that holds the body ends it
    const double th = 2 * M_PI * k / headings;
    const Pose2 rear{centre.x() - back_m * std::cos(th), centre.y() - back_m * std::sin(th), th};
    const ChassisFit fit = chassis_fit(world, b, rear);
    if (fit.clearance_m >= keep_m && fit.compression_m <= b.suspension_travel_m) return false;
  }
  return true;
}

}  // namespace vehsim
