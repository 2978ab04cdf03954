#include "vehsim/worlds/clearance.hpp"

#include "vehsim/worlds/region.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vehsim {

double distance_sq(const GroundPoint& p, const Box2& b) {
  const double ex = std::max(std::max(b.min_m.x() - p.x(), p.x() - b.max_m.x()), 0.0);
  const double ez = std::max(std::max(b.min_m.y() - p.y(), p.y() - b.max_m.y()), 0.0);
  return ex * ex + ez * ez;
}

double distance_sq_point_segment(const GroundPoint& p, const GroundPoint& a, const GroundPoint& c) {
  const GroundPoint d = c - a;
  const double len_sq = d.squaredNorm();
  double t = len_sq > 0 ? (p - a).dot(d) / len_sq : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * d - p).squaredNorm();
}

namespace {

constexpr int kMaxBucketsPerSide = 1024;  // wall buckets per map side: bounds their count on large maps

/// Squared distance between two boxes (0 when they meet).
double distance_sq(const Box2& b, const Box2& c) {
  const double ex = std::max(std::max(b.min_m.x() - c.max_m.x(), c.min_m.x() - b.max_m.x()), 0.0);
  const double ez = std::max(std::max(b.min_m.y() - c.max_m.y(), c.min_m.y() - b.max_m.y()), 0.0);
  return ex * ex + ez * ez;
}

// Liang–Barsky: does segment [a, c] meet the closed rectangle b?
bool segment_meets_box(const GroundPoint& a, const GroundPoint& c, const Box2& b) {
  double t0 = 0.0, t1 = 1.0;
  const GroundPoint d = c - a;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (a[k] < b.min_m[k] || a[k] > b.max_m[k]) return false;
      continue;
    }
    double ta = (b.min_m[k] - a[k]) / d[k];
    double tb = (b.max_m[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

double distance_sq(const GroundPoint& a, const GroundPoint& c, const Box2& b) {
  if (segment_meets_box(a, c, b)) return 0.0;
  // Disjoint convex sets: the closest pair has an endpoint of the segment or a corner of the box.
  double best = std::min(distance_sq(a, b), distance_sq(c, b));
  const GroundPoint corners[4] = {b.min_m, {b.max_m.x(), b.min_m.y()}, b.max_m, {b.min_m.x(), b.max_m.y()}};
  for (const auto& q : corners) best = std::min(best, distance_sq_point_segment(q, a, c));
  return best;
}

WallClearance::WallClearance(const World& world, double radius_m, double bucket_size_m)
    : boxes_(world.walls), radius_m_(radius_m) {
  const TerrainGrid& g = world.grid;
  bounds_ = {{g.x_low_m, g.z_low_m}, {g.x_high_m, g.z_high_m}};
  bucket_m_ = raster_cell_m(bounds_, bucket_size_m, kMaxBucketsPerSide);
  inv_bucket_m_ = 1 / bucket_m_;
  nbx_ = std::max(1, static_cast<int>(std::ceil((g.x_high_m - g.x_low_m) / bucket_m_)));
  nbz_ = std::max(1, static_cast<int>(std::ceil((g.z_high_m - g.z_low_m) / bucket_m_)));
  stamp_.assign(boxes_.size(), 0);
  // Two passes over the same bucket ranges: count, then fill (one flat array, box order kept).
  bucket_start_.assign(static_cast<std::size_t>(nbx_) * nbz_ + 1, 0);
  for_bucket_ranges(g, [&](std::size_t bucket, int) { ++bucket_start_[bucket + 1]; });
  for (std::size_t b = 1; b < bucket_start_.size(); ++b) bucket_start_[b] += bucket_start_[b - 1];
  bucket_boxes_.resize(bucket_start_.back());
  std::vector<std::size_t> fill(bucket_start_.begin(), bucket_start_.end() - 1);
  for_bucket_ranges(g, [&](std::size_t bucket, int k) { bucket_boxes_[fill[bucket]++] = k; });
}

template <class Each>
void WallClearance::for_bucket_ranges(const TerrainGrid& g, Each&& each) const {
  for (int k = 0; k < static_cast<int>(boxes_.size()); ++k) {
    const Box2& b = boxes_[k];
    const int i0 = bucket_along(b.min_m.x() - radius_m_, g.x_low_m, nbx_);
    const int j0 = bucket_along(b.min_m.y() - radius_m_, g.z_low_m, nbz_);
    const int i1 = bucket_along(b.max_m.x() + radius_m_, g.x_low_m, nbx_);
    const int j1 = bucket_along(b.max_m.y() + radius_m_, g.z_low_m, nbz_);
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) each(static_cast<std::size_t>(i) * nbz_ + j, k);
  }
}

template <class Visit>
void WallClearance::for_buckets_near_segment(const GroundPoint& a, const GroundPoint& b, double pad_m,
                                             Visit&& visit) const {
  const int i0 = bucket_along(std::min(a.x(), b.x()) - pad_m, bounds_.min_m.x(), nbx_);
  const int i1 = bucket_along(std::max(a.x(), b.x()) + pad_m, bounds_.min_m.x(), nbx_);
  const int j0 = bucket_along(std::min(a.y(), b.y()) - pad_m, bounds_.min_m.y(), nbz_);
  const int j1 = bucket_along(std::max(a.y(), b.y()) + pad_m, bounds_.min_m.y(), nbz_);
  if (++stamp_now_ == 0) {  // wrapped: clear marks
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stamp_now_ = 1;
  }
  const bool is_point = pad_m > 0;  // distance queries look at the whole padded square
  for (int i = i0; i <= i1; ++i) {
    for (int j = j0; j <= j1; ++j) {
      if (!is_point) {
        const Box2 cell_box{{bounds_.min_m.x() + i * bucket_m_, bounds_.min_m.y() + j * bucket_m_},
                            {bounds_.min_m.x() + (i + 1) * bucket_m_, bounds_.min_m.y() + (j + 1) * bucket_m_}};
        if (!segment_meets_box(a, b, cell_box)) continue;
      }
      const std::size_t bucket = static_cast<std::size_t>(i) * nbz_ + j;
      for (std::size_t n = bucket_start_[bucket]; n < bucket_start_[bucket + 1]; ++n) {
        const int k = bucket_boxes_[n];
        if (stamp_[k] == stamp_now_) continue;
        stamp_[k] = stamp_now_;
        if (!visit(boxes_[k])) return;
      }
    }
  }
}

void WallClearance::for_each_wall_near(const Box2& area, const std::function<void(const Box2&)>& visit) const {
  // A wall within radius_m() of a point is listed in that point's bucket (walls are bucketed
  // inflated by the radius): the buckets the area covers list them all.
  for_buckets_near_segment(area.min_m, area.max_m, std::numeric_limits<double>::min(), [&](const Box2& b) {
    visit(b);
    return true;
  });
}

bool WallClearance::point_free(const GroundPoint& p) const { return segment_free(p, p); }

bool WallClearance::segment_free(const GroundPoint& a, const GroundPoint& b) const {
  const double r = radius_m_;
  // The outside of the map is wall: both endpoints at least r inside the edge (convexity).
  for (const GroundPoint* p : {&a, &b}) {
    if (!(p->x() >= bounds_.min_m.x() + r && p->x() <= bounds_.max_m.x() - r && p->y() >= bounds_.min_m.y() + r &&
          p->y() <= bounds_.max_m.y() - r))
      return false;
  }
  const double r_sq = r * r;
  // A box at least r from the segment's bounding box is at least r from the segment: most boxes
  // a bucket lists are, and the exact distance is left for the rest.
  const Box2 span{a.cwiseMin(b), a.cwiseMax(b)};
  bool free = true;
  for_buckets_near_segment(a, b, 0.0, [&](const Box2& box) {
    if (distance_sq(box, span) >= r_sq) return true;
    if (distance_sq(a, b, box) < r_sq) free = false;
    return free;
  });
  return free;
}

bool WallClearance::rectangle_free(const GroundPoint& c, double heading, double half_len, double half_wid) const {
  return rectangle_free(c, GroundPoint(std::cos(heading), std::sin(heading)), half_len, half_wid);
}

bool WallClearance::rectangle_free(const GroundPoint& c, const GroundPoint& u, double half_len, double half_wid) const {
  const double hl = half_len + radius_m_, hw = half_wid + radius_m_;
  const GroundPoint v(-u.y(), u.x());
  // Extent of the rectangle along x and z.
  const double ex = std::abs(u.x()) * hl + std::abs(v.x()) * hw;
  const double ez = std::abs(u.y()) * hl + std::abs(v.y()) * hw;
  if (c.x() - ex < bounds_.min_m.x() || c.x() + ex > bounds_.max_m.x() || c.y() - ez < bounds_.min_m.y() ||
      c.y() + ez > bounds_.max_m.y())
    return false;
  bool free = true;
  for_buckets_near_segment(c, c, std::max(ex, ez), [&](const Box2& b) {
    const GroundPoint bc = b.centre(), bh = 0.5 * b.size(), d = bc - c;
    // Separating axes: x and z (the box's), u and v (the rectangle's). Touching counts as free.
    if (std::abs(d.x()) >= ex + bh.x() || std::abs(d.y()) >= ez + bh.y()) return true;
    if (std::abs(d.dot(u)) >= hl + std::abs(u.x()) * bh.x() + std::abs(u.y()) * bh.y()) return true;
    if (std::abs(d.dot(v)) >= hw + std::abs(v.x()) * bh.x() + std::abs(v.y()) * bh.y()) return true;
    free = false;
    return false;
  });
  return free;
}

double WallClearance::distance(const GroundPoint& p, double cap_m, GroundPoint* away) const {
  double best_sq = cap_m * cap_m;
  const Box2* nearest = nullptr;
  // The buckets under the square of half side cap_m around p. A wall in two of them is measured
  // twice, which leaves the minimum as it is: no visit marks, unlike the other queries.
  const int i0 = bucket_along(p.x() - cap_m, bounds_.min_m.x(), nbx_);
  const int i1 = bucket_along(p.x() + cap_m, bounds_.min_m.x(), nbx_);
  const int j0 = bucket_along(p.y() - cap_m, bounds_.min_m.y(), nbz_);
  const int j1 = bucket_along(p.y() + cap_m, bounds_.min_m.y(), nbz_);
  for (int i = i0; i <= i1; ++i) {
    const std::size_t row = static_cast<std::size_t>(i) * nbz_;
    for (std::size_t n = bucket_start_[row + j0]; n < bucket_start_[row + j1 + 1]; ++n) {
      const Box2& box = boxes_[bucket_boxes_[n]];
      const double d_sq = distance_sq(p, box);
      if (d_sq < best_sq) {
        best_sq = d_sq;
        nearest = &box;
      }
    }
  }
  double best = std::sqrt(best_sq);
  GroundPoint dir = GroundPoint::Zero();
  if (nearest) {
    const GroundPoint q{std::clamp(p.x(), nearest->min_m.x(), nearest->max_m.x()),
                        std::clamp(p.y(), nearest->min_m.y(), nearest->max_m.y())};
    if (best > 0) dir = (p - q) / best;
  }
  // Map edges.
  const double edges[4] = {p.x() - bounds_.min_m.x(), bounds_.max_m.x() - p.x(), p.y() - bounds_.min_m.y(),
                           bounds_.max_m.y() - p.y()};
  const GroundPoint normals[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int k = 0; k < 4; ++k) {
    const double e = std::max(edges[k], 0.0);
    if (e < best) {
      best = e;
      dir = e > 0 ? normals[k] : GroundPoint::Zero();
    }
  }
  if (away) *away = dir;
  return best;
}

}  // namespace vehsim
