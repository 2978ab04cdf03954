// Frames, units and the plain geometric vocabulary every part of vehsim shares.
//
// Frame: the course's (Unity) convention. The ground is the x–z plane, y points up, all lengths
// are metres, angles radians, times seconds. A point on the ground plane is a GroundPoint (x, z);
// GroundPoint::y() holds z. A heading is measured on the ground plane from +x toward +z.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace vehsim {

/// Ground-plane point or vector: (x, z) in metres.
using GroundPoint = Eigen::Vector2d;

/// Position and heading on the ground plane; heading 0 points along +x and grows toward +z.
struct Pose2 {
  double x_m = 0, z_m = 0;
  double heading_rad = 0;
  /// The pose at ground point `p` heading `heading_rad` (0 = +x, pi/2 = +z).
  static Pose2 at(const GroundPoint& p, double heading_rad) { return {p.x(), p.y(), heading_rad}; }
  GroundPoint position() const { return {x_m, z_m}; }
  /// The pose moved `distance_m` along its heading (backward for a negative distance).
  Pose2 ahead(double distance_m) const;
};

/// Axis-aligned rectangle on the ground plane, [min, max] in (x, z).
struct Box2 {
  GroundPoint min_m, max_m;
  GroundPoint centre() const { return 0.5 * (min_m + max_m); }
  GroundPoint size() const { return max_m - min_m; }
};

/// Polyline on the ground plane, start first.
using Path2 = std::vector<GroundPoint>;

/// Sum of the segment lengths, metres.
double path_length_m(const Path2& path);

/// Direction of `path` at vertex k (not normalised): from the previous vertex to the next, one-
/// sided at the ends.
inline GroundPoint path_tangent(const Path2& path, std::size_t k) {
  return path[std::min(k + 1, path.size() - 1)] - path[k == 0 ? 0 : k - 1];
}

/// Each vertex of `path` moved `distance_m` along the path's unit tangent there (backward when
/// negative): e.g. a car's rear-axle path to its body centre's and back.
Path2 shifted_along_tangent(const Path2& path, double distance_m);

/// Angle wrapped to [-pi, pi).
double wrap_angle(double a_rad);

}  // namespace vehsim
