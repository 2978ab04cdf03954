// Queries on a world's ground surface: the heightfield's triangles (vehsim/worlds/world.hpp), or
// the plane y = 0 of a flat world. Pure functions of an immutable World: thread-safe.
#pragma once

#include "vehsim/worlds/world.hpp"

#include <Eigen/Core>

#include <vector>

namespace vehsim {

/// The baseline over which grades that limit a vehicle are measured, either side of a point
/// (about half a car's wheelbase: the slope its wheels feel, not the ripple of single samples).
constexpr double kGradeBaselineM = 1.5;

/// An upper bound on the ground height within horizontal distance `radius_m` of `p`: the highest
/// sample of every heightfield cell that meets the square around the disc (each triangle is
/// highest at a corner), so a sphere of that radius centred above it by its radius is clear.
double max_ground_in_disc_m(const World& world, const GroundPoint& p, double radius_m);
/// Bounds on the ground height within horizontal distance `radius_m` of `p`, as
/// max_ground_in_disc_m: the lowest and the highest sample of the cells that meet the disc's square.
struct GroundSpan {
  double low_m, high_m;
};
GroundSpan ground_span_in_disc(const World& world, const GroundPoint& p, double radius_m);

/// Distance from `p_m` (x, y, z) to the ground surface: exact when it is at most `search_m` (the
/// triangles within that horizontal distance are searched), at least `search_m` otherwise; the
/// negative height below the ground for a point under it.
double ground_distance_m(const World& world, const Eigen::Vector3d& p_m, double search_m);

/// Upward unit normal of the ground triangle under `p` (clamped to the map).
Eigen::Vector3d ground_normal(const World& world, const GroundPoint& p);

/// Grade of the ground at p (rise over run: the norm of the height gradient), from central
/// differences `baseline_m` apart along x and z: the slope a vehicle about twice that long feels,
/// without the ripple of single samples.
double ground_grade(const World& world, const GroundPoint& p, double baseline_m);

/// The ground along a path, per point: its grade in the direction of travel (rise over run) and
/// its vertical curvature (1/m, < 0 over a crest), from the ground `baseline_m` before and after
/// the point along the path (clamped at the ends).
struct GroundProfile {
  std::vector<double> grade;
  std::vector<double> vertical_curvature_per_m;
};
GroundProfile ground_profile(const World& world, const Path2& path, double baseline_m);

/// ground_grade on a raster of cell centres, for constant-time lookups. Immutable: thread-safe.
class GradeMap {
 public:
  GradeMap(const World& world, double resolution_m, double baseline_m);
  /// The grade of the cell containing p (clamped to the map); 0 on a flat world.
  double grade(const GroundPoint& p) const;

 private:
  double x0_m_, z0_m_, res_m_;
  int nx_ = 0, nz_ = 0;
  std::vector<float> grade_;  // empty on a flat world
};

}  // namespace vehsim
