#include "vehsim/worlds/ground.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vehsim {

namespace {

using Eigen::Vector3d;

/// The heightfield's lattice in world coordinates.
struct Lattice {
  const World& w;
  double sx, sz;
  explicit Lattice(const World& world)
      : w(world),
        sx((world.grid.x_high_m - world.grid.x_low_m) / (world.ground.x_nodes - 1)),
        sz((world.grid.z_high_m - world.grid.z_low_m) / (world.ground.z_nodes - 1)) {}
  int nx() const { return w.ground.x_nodes; }
  int nz() const { return w.ground.z_nodes; }
  double h(int i, int j) const { return w.ground.height_m[static_cast<std::size_t>(i) * nz() + j]; }
  Vector3d node(int i, int j) const { return {w.grid.x_low_m + i * sx, h(i, j), w.grid.z_low_m + j * sz}; }
  /// Node index range [lo, hi] of the cells meeting [x - r, x + r] along x (or z).
  std::pair<int, int> range_x(double x, double r) const { return range(x - w.grid.x_low_m, r, sx, nx()); }
  std::pair<int, int> range_z(double z, double r) const { return range(z - w.grid.z_low_m, r, sz, nz()); }

 private:
  static std::pair<int, int> range(double offset, double r, double spacing, int nodes) {
    const int lo = static_cast<int>(std::floor((offset - r) / spacing));
    const int hi = static_cast<int>(std::ceil((offset + r) / spacing));
    return {std::clamp(lo, 0, nodes - 1), std::clamp(hi, 0, nodes - 1)};
  }
};

/// Closest point to p on triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
Vector3d closest_on_triangle(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

double max_ground_in_disc_m(const World& w, const GroundPoint& p, double radius_m) {
  return ground_span_in_disc(w, p, radius_m).high_m;
}

GroundSpan ground_span_in_disc(const World& w, const GroundPoint& p, double radius_m) {
  if (!w.has_heightfield) return {0.0, 0.0};
  const Lattice l(w);
  const auto [i0, i1] = l.range_x(p.x(), radius_m);
  const auto [j0, j1] = l.range_z(p.y(), radius_m);
  GroundSpan span{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (int i = i0; i <= i1; ++i)
    for (int j = j0; j <= j1; ++j)
      span.low_m = std::min(span.low_m, l.h(i, j)), span.high_m = std::max(span.high_m, l.h(i, j));
  return span;
}

double ground_distance_m(const World& w, const Vector3d& p, double search_m) {
  const double vertical = p.y() - ground_height_m(w, {p.x(), p.z()});
  if (!w.has_heightfield || vertical <= 0) return vertical;
  const double r = std::min(vertical, search_m);
  const Lattice l(w);
  const auto [i0, i1] = l.range_x(p.x(), r);
  const auto [j0, j1] = l.range_z(p.z(), r);
  double best_sq = vertical * vertical;
  for (int i = i0; i < i1; ++i)
    for (int j = j0; j < j1; ++j) {
      // Bullet's split of the cell, as ground_height_m.
      const Vector3d a = l.node(i, j), b = l.node(i, j + 1), c = l.node(i + 1, j), d = l.node(i + 1, j + 1);
      best_sq = std::min(best_sq, (p - closest_on_triangle(p, a, b, c)).squaredNorm());
      best_sq = std::min(best_sq, (p - closest_on_triangle(p, c, b, d)).squaredNorm());
    }
  return std::sqrt(best_sq);
}

Vector3d ground_normal(const World& w, const GroundPoint& p) {
  if (!w.has_heightfield) return Vector3d::UnitY();
  const Lattice l(w);
  const double fx = std::clamp((p.x() - w.grid.x_low_m) / l.sx, 0.0, l.nx() - 1.0);
  const double fz = std::clamp((p.y() - w.grid.z_low_m) / l.sz, 0.0, l.nz() - 1.0);
  const int i = std::min(static_cast<int>(fx), l.nx() - 2), j = std::min(static_cast<int>(fz), l.nz() - 2);
  const Vector3d a = l.node(i, j), b = l.node(i, j + 1), c = l.node(i + 1, j), d = l.node(i + 1, j + 1);
  // The triangle under p in Bullet's split; (b - a) x (c - a) points up for a (x, z) lattice.
  const bool lower = (fx - i) + (fz - j) <= 1;
  const Vector3d n = lower ? (b - a).cross(c - a) : (b - c).cross(d - c);
  return n.normalized();
}

double ground_grade(const World& w, const GroundPoint& p, double h) {
  if (!w.has_heightfield) return 0.0;
  const double gx = (ground_height_m(w, p + GroundPoint(h, 0)) - ground_height_m(w, p - GroundPoint(h, 0))) / (2 * h);
  const double gz = (ground_height_m(w, p + GroundPoint(0, h)) - ground_height_m(w, p - GroundPoint(0, h))) / (2 * h);
  return std::hypot(gx, gz);
}

namespace {

/// The point at arc length s along `path` (clamped to its ends); `cum` holds the arc length at
/// each vertex.
GroundPoint point_at(const Path2& path, const std::vector<double>& cum, double s) {
  if (s <= 0) return path.front();
  if (s >= cum.back()) return path.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin());
  const double len = cum[k] - cum[k - 1];
  const double u = len > 0 ? (s - cum[k - 1]) / len : 0.0;
  return path[k - 1] + u * (path[k] - path[k - 1]);
}

}  // namespace

GroundProfile ground_profile(const World& w, const Path2& path, double h) {
  GroundProfile out;
  out.grade.assign(path.size(), 0.0);
  out.vertical_curvature_per_m.assign(path.size(), 0.0);
  if (!w.has_heightfield || path.size() < 2) return out;
  std::vector<double> cum(path.size(), 0.0);
  for (std::size_t k = 1; k < path.size(); ++k) cum[k] = cum[k - 1] + (path[k] - path[k - 1]).norm();
  for (std::size_t k = 0; k < path.size(); ++k) {
    const double s0 = std::max(0.0, cum[k] - h), s1 = std::min(cum.back(), cum[k] + h);
    const double y_back = ground_height_m(w, point_at(path, cum, s0));
    const double y_here = ground_height_m(w, path[k]);
    const double y_ahead = ground_height_m(w, point_at(path, cum, s1));
    const double back = cum[k] - s0, ahead = s1 - cum[k];
    if (back + ahead <= 0) continue;
    out.grade[k] = (y_ahead - y_back) / (back + ahead);
    if (back > 0 && ahead > 0)  // second divided difference
      out.vertical_curvature_per_m[k] = 2 * ((y_ahead - y_here) / ahead - (y_here - y_back) / back) / (back + ahead);
  }
  return out;
}

GradeMap::GradeMap(const World& w, double resolution_m, double baseline_m)
    : x0_m_(w.grid.x_low_m), z0_m_(w.grid.z_low_m), res_m_(resolution_m) {
  if (!w.has_heightfield) return;
  nx_ = std::max(1, static_cast<int>(std::ceil((w.grid.x_high_m - w.grid.x_low_m) / res_m_)));
  nz_ = std::max(1, static_cast<int>(std::ceil((w.grid.z_high_m - w.grid.z_low_m) / res_m_)));
  grade_.resize(static_cast<std::size_t>(nx_) * nz_);
  for (int i = 0; i < nx_; ++i)
    for (int j = 0; j < nz_; ++j)
      grade_[static_cast<std::size_t>(i) * nz_ + j] =
          static_cast<float>(ground_grade(w, {x0_m_ + (i + 0.5) * res_m_, z0_m_ + (j + 0.5) * res_m_}, baseline_m));
}

double GradeMap::grade(const GroundPoint& p) const {
  if (grade_.empty()) return 0.0;
  const int i = std::clamp(static_cast<int>(std::floor((p.x() - x0_m_) / res_m_)), 0, nx_ - 1);
  const int j = std::clamp(static_cast<int>(std::floor((p.y() - z0_m_) / res_m_)), 0, nz_ - 1);
  return grade_[static_cast<std::size_t>(i) * nz_ + j];
}

}  // namespace vehsim
