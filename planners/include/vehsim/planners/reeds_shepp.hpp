// Reeds–Shepp curves (Reeds & Shepp 1990): shortest paths for a car that drives forward and
// backward with a minimum turning radius. All 48 path types of the paper are searched (the
// families CSC, CCC, CCCC, CCSC and CCSCC under time-flip, reflection and reversal).
//
// Poses are (x, z, heading) on the ground plane; heading 0 points along +x and grows toward +z.
#pragma once

#include "vehsim/core/geometry.hpp"

#include <array>
#include <functional>
#include <vector>

namespace vehsim {

struct ReedsSheppPath {
  enum class Segment : char { kLeft, kStraight, kRight, kNone };
  std::array<Segment, 5> types{Segment::kNone, Segment::kNone, Segment::kNone, Segment::kNone, Segment::kNone};
  /// Signed segment lengths in units of the turning radius (negative: driven backwards).
  std::array<double, 5> lengths{0, 0, 0, 0, 0};
  double radius_m = 1.0;
  double length_m() const;  ///< total length in metres
};

/// The shortest Reeds–Shepp path from `from` to `to` for turning radius `radius_m`.
ReedsSheppPath reeds_shepp_shortest(const Pose2& from, const Pose2& to, double radius_m);

/// Length only, in metres.
double reeds_shepp_distance(const Pose2& from, const Pose2& to, double radius_m);

/// Pose reached after driving `s_m` metres of path length along `path` from `from`.
Pose2 reeds_shepp_pose_at(const Pose2& from, const ReedsSheppPath& path, double s_m);

/// Poses every `step_m` of path length from `from` to the end (ends included). The sign of
/// `directions[k]` tells whether pose k is reached driving forward (+1) or backward (-1).
std::vector<Pose2> reeds_shepp_sample(const Pose2& from, const ReedsSheppPath& path, double step_m,
                                      std::vector<int>* directions = nullptr);
/// The same poses, handed to `visit(pose, direction)` one by one until it returns false (a
/// collision test need not sample the rest of the path).
void reeds_shepp_visit(const Pose2& from, const ReedsSheppPath& path, double step_m,
                       const std::function<bool(const Pose2&, int)>& visit);

}  // namespace vehsim
