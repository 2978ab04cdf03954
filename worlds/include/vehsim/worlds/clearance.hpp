// Exact clearance queries of points and segments against a world's walls, for a disc-shaped
// vehicle footprint. Everything outside the map rectangle counts as wall.
#pragma once

#include "vehsim/worlds/world.hpp"

#include <algorithm>
#include <functional>
#include <vector>

namespace vehsim {

/// Squared distance from point p to the closed rectangle b (0 inside).
double distance_sq(const GroundPoint& p, const Box2& b);
/// Squared distance between segment [a, c] and the closed rectangle b (0 if they meet).
double distance_sq(const GroundPoint& a, const GroundPoint& c, const Box2& b);
/// Squared distance from point p to segment [a, c].
double distance_sq_point_segment(const GroundPoint& p, const GroundPoint& a, const GroundPoint& c);

/// Answers "is a disc of radius `radius_m` centred here (or swept along this segment) clear of every
/// wall?" exactly: a state is free when its distance to every wall rectangle is >= radius_m.
/// Walls are bucketed on a uniform grid so that a query only looks at nearby rectangles (buckets
/// of `bucket_size_m`, larger on maps over 8 km across: at most 1024 per side).
/// Not thread-safe: queries mark visited walls in a member; give each thread its own checker
/// (construction is cheap).
class WallClearance {
 public:
  WallClearance(const World& world, double radius_m, double bucket_size_m = 8.0);

  double radius_m() const { return radius_m_; }
  const Box2& bounds() const { return bounds_; }

  bool point_free(const GroundPoint& p) const;
  bool segment_free(const GroundPoint& a, const GroundPoint& b) const;
  /// Is the rectangle centred at `centre` with its length axis at `heading_rad` (0 = +x, toward
  /// +z positive), inflated by radius_m() on every side, clear of all walls and inside the map?
  /// Exact separating-axis test against every nearby wall box.
  bool rectangle_free(const GroundPoint& centre, double heading_rad, double half_length_m, double half_width_m) const;
  /// The same with the length axis given as its unit vector (cos, sin of the heading).
  bool rectangle_free(const GroundPoint& centre, const GroundPoint& axis, double half_length_m,
                      double half_width_m) const;
  /// Distance from p to the nearest wall, capped at `cap_m`; also the unit direction pointing
  /// away from that wall (zero when nothing is within the cap or p is inside a wall).
  double distance(const GroundPoint& p, double cap_m, GroundPoint* away = nullptr) const;
  /// Calls `visit` once for each wall that may lie within radius_m() of a point of `area`: every
  /// such wall, and maybe a few beyond (those sharing a bucket).
  void for_each_wall_near(const Box2& area, const std::function<void(const Box2&)>& visit) const;

 private:
  /// The bucket holding coordinate v along an axis of n buckets from origin_m, clamped to the
  /// grid. (Truncation is the floor here: anything below the first bucket clamps to it.)
  int bucket_along(double v, double origin_m, int n) const {
    return std::clamp(static_cast<int>((v - origin_m) * inv_bucket_m_), 0, n - 1);
  }
  template <class Each>
  void for_bucket_ranges(const TerrainGrid& grid, Each&& each) const;
  template <class Visit>
  void for_buckets_near_segment(const GroundPoint& a, const GroundPoint& b, double pad_m, Visit&& visit) const;

  std::vector<Box2> boxes_;  // the walls
  Box2 bounds_;
  double radius_m_;
  double bucket_m_, inv_bucket_m_;
  int nbx_ = 0, nbz_ = 0;
  // Box indices whose inflated rectangle meets bucket b: bucket_boxes_[bucket_start_[b] .. [b + 1]).
  std::vector<std::size_t> bucket_start_;
  std::vector<int> bucket_boxes_;
  mutable std::vector<unsigned> stamp_;  // per-box visit mark, avoids testing a box twice
  mutable unsigned stamp_now_ = 0;
};

}  // namespace vehsim
