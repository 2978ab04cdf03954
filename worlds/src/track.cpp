#include "vehsim/worlds/track.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/input_file.hpp"
#include "vehsim/core/parse_number.hpp"
#include "vehsim/worlds/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

namespace vehsim {

namespace {

/// A barrier piece whose midpoint lies this far inside another piece of the track is covered
/// by it, and left out.
constexpr double kCoverInsetM = 0.05;
/// A circuit world's map reaches this far beyond the track's edges, in cells of this size.
constexpr double kCircuitMapPadM = 20.0;
constexpr double kCircuitCellM = 5.0;
/// A closing gap this many times the longest spacing elsewhere is an open centre line.
constexpr double kOpenGapFactor = 3.0;
/// Cross-sections this much further apart along the track than the track is wide are far: if
/// they meet, the track overlaps itself there.
constexpr double kFarWidths = 2.0;

struct Row {
  TrackPoint point;
  std::size_t line = 0;
};

std::vector<Row> read_rows(const std::string& text, const std::string& path) {
  std::vector<Row> rows;
  std::istringstream in(text);
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const std::string where = "row " + std::to_string(number);
    std::vector<double> v;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      cell.erase(0, cell.find_first_not_of(" \t"));
      cell.erase(cell.find_last_not_of(" \t") + 1);
      double x = 0;
      if (!parse_number_exact(cell, &x) || !std::isfinite(x))
        throw InputError(path, where, "expected x_m,y_m,w_tr_right_m,w_tr_left_m as four numbers");
      v.push_back(x);
    }
    if (v.size() != 4) throw InputError(path, where, "expected x_m,y_m,w_tr_right_m,w_tr_left_m as four numbers");
    if (!(v[2] > 0)) throw InputError(path, where, "w_tr_right_m must be above 0 m, got " + std::to_string(v[2]));
    if (!(v[3] > 0)) throw InputError(path, where, "w_tr_left_m must be above 0 m, got " + std::to_string(v[3]));
    for (int k = 2; k < 4; ++k)
      if (v[k] > kMaxTrackSideWidthM)
        throw InputError(path, where,
                         std::string(k == 2 ? "w_tr_right_m" : "w_tr_left_m") + " is over " +
                             std::to_string(static_cast<int>(kMaxTrackSideWidthM)) + " m");
    if (std::abs(v[0]) > kMaxMapCoordinateM || std::abs(v[1]) > kMaxMapCoordinateM)
      throw InputError(path, where, "the point lies beyond 1000 km from the origin");
    if (rows.size() >= kMaxTrackPoints)
      throw InputError(path, where, "more than " + std::to_string(kMaxTrackPoints) + " points");
    rows.push_back({{{v[0], v[1]}, v[2], v[3], number}, number});
  }
  return rows;
}

/// Refuses a centre line of fewer than 4 points, with two consecutive points in one place, or
/// whose last point is far from its first (an open line).
void check_closed(const std::vector<Row>& rows, const std::string& path) {
  if (rows.size() < 4)
    throw InputError(path, "rows", "a closed centre line needs at least 4 points, got " + std::to_string(rows.size()));
  double longest = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double d = (rows[i].point.centre_m - rows[i - 1].point.centre_m).norm();
    if (d == 0) throw InputError(path, "row " + std::to_string(rows[i].line), "the same point as the row before");
    if (d > kMaxTrackSpacingM)
      throw InputError(path, "row " + std::to_string(rows[i].line),
                       "the point is " + std::to_string(d) + " m from the one before; at most " +
                           std::to_string(static_cast<int>(kMaxTrackSpacingM)) + " m are taken");
    longest = std::max(longest, d);
  }
  // A point's direction of travel runs from the point before it to the one after.
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const GroundPoint before = rows[(i + rows.size() - 1) % rows.size()].point.centre_m;
    const GroundPoint after = rows[(i + 1) % rows.size()].point.centre_m;
    if ((after - before).norm() < 1e-6 * longest)
      throw InputError(path, "row " + std::to_string(rows[i].line),
                       "the line turns straight back here (the points either side are in one place)");
  }
  const double gap = (rows.front().point.centre_m - rows.back().point.centre_m).norm();
  if (gap == 0)
    throw InputError(path, "row " + std::to_string(rows.back().line),
                     "the same point as the first row (the line closes by itself: leave the last point out)");
  if (gap > kOpenGapFactor * longest) {
    char what[200];
    std::snprintf(what, sizeof what,
                  "the centre line is open: its last point is %.1f m from its first, and its points are at most %.1f "
                  "m apart elsewhere",
                  gap, longest);
    throw InputError(path, "row " + std::to_string(rows.back().line), what);
  }
}

/// Whether segments ab and cd cross (or touch).
bool segments_meet(const GroundPoint& a, const GroundPoint& b, const GroundPoint& c, const GroundPoint& d) {
  auto orient = [](const GroundPoint& p, const GroundPoint& q, const GroundPoint& r) {
    const double v = (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
    return (v > 0) - (v < 0);
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  auto on = [](const GroundPoint& p, const GroundPoint& q, const GroundPoint& r) {  // r on pq, collinear
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) && std::min(p.y(), q.y()) <= r.y() &&
           r.y() <= std::max(p.y(), q.y());
  };
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}

/// The track's geometry for its checks: arc length and cross-section of each point.
class TrackShape {
 public:
  explicit TrackShape(const Track& t) : t_(t), n_(t.points.size()), at_(n_, 0) {
    for (std::size_t i = 1; i < n_; ++i) at_[i] = at_[i - 1] + (t.points[i].centre_m - t.points[i - 1].centre_m).norm();
    for (std::size_t i = 0; i < n_; ++i) width_max_ = std::max(width_max_, t.points[i].left_m + t.points[i].right_m);
    // Cells as large as the widest cross-section or the longest piece: a piece's box covers a
    // few cells at most.
    double longest = 0;
    for (std::size_t i = 0; i < n_; ++i)
      longest = std::max(longest, (t.points[(i + 1) % n_].centre_m - t.points[i].centre_m).norm());
    cell_ = std::max({width_max_, longest, 1.0});
    for (std::size_t i = 0; i < n_; ++i) {
      const auto [lo, hi] = box(i);
      for (long x = cell_of(lo.x()); x <= cell_of(hi.x()); ++x)
        for (long y = cell_of(lo.y()); y <= cell_of(hi.y()); ++y) cells_[{x, y}].push_back(i);
    }
  }
  double at(std::size_t i) const { return at_[i]; }
  /// Distance along the closed line between points i and j, the shorter way round.
  double apart_m(std::size_t i, std::size_t j) const {
    const double d = std::abs(at_[i] - at_[j]);
    return std::min(d, t_.length_m - d);
  }
  /// The first point j whose cross-section meets point i's though far along the track from it.
  std::optional<std::size_t> far_section_meeting(std::size_t i) const {
    const auto [lo, hi] = box(i);
    for (long x = cell_of(lo.x()); x <= cell_of(hi.x()); ++x)
      for (long y = cell_of(lo.y()); y <= cell_of(hi.y()); ++y) {
        const auto it = cells_.find({x, y});
        if (it == cells_.end()) continue;
        for (const std::size_t j : it->second)
          if (far(i, j) && section_meets_piece(i, j)) return j;
      }
    return std::nullopt;
  }
  /// Whether p lies inside the piece of track from point j to the next for some piece j at least
  /// two pieces from piece i (whose edge p is on), by more than kCoverInsetM.
  bool covered_by_other_piece(const GroundPoint& p, std::size_t i) const {
    const auto it = cells_.find({cell_of(p.x()), cell_of(p.y())});
    if (it == cells_.end()) return false;
    for (const std::size_t j : it->second) {
      const std::size_t d = (j + n_ - i) % n_;
      if (d <= 1 || d >= n_ - 1) continue;
      if (inside_piece(p, j)) return true;
    }
    return false;
  }
  /// Whether the centre line near point i crosses the centre line near point j.
  bool centre_crosses_near(std::size_t i, std::size_t j) const {
    const double reach = kFarWidths * (width(i) + width(j));
    std::vector<std::size_t> near_i, near_j;
    for (std::size_t a = 0; a < n_; ++a) {
      if (apart_m(a, i) <= reach) near_i.push_back(a);
      if (apart_m(a, j) <= reach) near_j.push_back(a);
    }
    for (const std::size_t a : near_i)
      for (const std::size_t b : near_j)
        if (far(a, b) && segments_meet(t_.points[a].centre_m, t_.points[(a + 1) % n_].centre_m, t_.points[b].centre_m,
                                       t_.points[(b + 1) % n_].centre_m))
          return true;
    return false;
  }

 private:
  double width(std::size_t i) const { return t_.points[i].left_m + t_.points[i].right_m; }
  bool far(std::size_t i, std::size_t j) const { return apart_m(i, j) > kFarWidths * (width(i) + width(j)); }
  /// Whether point i's cross-section meets the piece of track from point j to the next: its
  /// cross-section or either edge.
  bool section_meets_piece(std::size_t i, std::size_t j) const {
    const std::size_t k = (j + 1) % n_;
    const GroundPoint a = t_.left_edge(i), b = t_.right_edge(i);
    return segments_meet(a, b, t_.left_edge(j), t_.right_edge(j)) ||
           segments_meet(a, b, t_.left_edge(j), t_.left_edge(k)) ||
           segments_meet(a, b, t_.right_edge(j), t_.right_edge(k));
  }
  /// Whether p lies inside the quadrilateral of piece j (its edges and cross-sections) by more
  /// than kCoverInsetM from each of its sides (crossing number; a piece may be a bow tie).
  bool inside_piece(const GroundPoint& p, std::size_t j) const {
    const std::size_t k = (j + 1) % n_;
    const GroundPoint q[4] = {t_.left_edge(j), t_.left_edge(k), t_.right_edge(k), t_.right_edge(j)};
    bool inside = false;
    for (int a = 0, b = 3; a < 4; b = a++) {
      if (distance_sq_point_segment(p, q[a], q[b]) < kCoverInsetM * kCoverInsetM) return false;
      if ((q[a].y() > p.y()) != (q[b].y() > p.y()) &&
          p.x() < (q[b].x() - q[a].x()) * (p.y() - q[a].y()) / (q[b].y() - q[a].y()) + q[a].x())
        inside = !inside;
    }
    return inside;
  }
  /// The box around the piece of track from point i to the next.
  std::pair<GroundPoint, GroundPoint> box(std::size_t i) const {
    const std::size_t k = (i + 1) % n_;
    GroundPoint lo = t_.left_edge(i), hi = lo;
    for (const GroundPoint& p : {t_.right_edge(i), t_.left_edge(k), t_.right_edge(k)})
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    return {lo, hi};
  }
  long cell_of(double v) const { return static_cast<long>(std::floor(v / cell_)); }

  const Track& t_;
  std::size_t n_;
  std::vector<double> at_;
  double width_max_ = 0, cell_ = 1;
  std::map<std::pair<long, long>, std::vector<std::size_t>> cells_;
};

/// Refuses edges that overlap where the centre line does not cross, naming both rows.
void check_not_folded(const Track& t, const TrackShape& shape, const std::vector<Row>& rows) {
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const std::optional<std::size_t> j = shape.far_section_meeting(i);
    if (!j || shape.centre_crosses_near(i, *j)) continue;
    throw InputError(t.source_path, "row " + std::to_string(rows[i].line),
                     "the track's edges overlap those at row " + std::to_string(rows[*j].line) +
                         " where its centre line does not cross (a track folded onto itself)");
  }
}

TrackGate gate_at(const Track& t, const TrackShape& shape, std::size_t i) {
  return {i, shape.at(i), t.left_edge(i), t.right_edge(i), t.forward(i)};
}

/// Gate 0 at the first point; sector gates evenly along the track, each moved on past any
/// stretch where the track overlaps itself (a figure of eight's crossing), so that a gate is
/// crossed only by the stretch it stands across.
void place_gates(Track& t, const TrackShape& shape) {
  const std::size_t n = t.points.size();
  const int sectors = std::max(2, static_cast<int>(std::lround(t.length_m / kSectorSpacingM)));
  t.gates = {gate_at(t, shape, 0)};
  std::size_t i = 0;
  for (int k = 1; k <= sectors; ++k) {
    const double target = t.length_m * k / (sectors + 1);
    while (i + 1 < n && shape.at(i) < target) ++i;
    std::size_t g = i;
    while (g + 1 < n && shape.far_section_meeting(g)) ++g;
    if (g > t.gates.back().point) t.gates.push_back(gate_at(t, shape, g));
  }
}

/// Both edges piece by piece, each left out where its midpoint lies inside another piece.
void place_barriers(Track& t, const TrackShape& shape) {
  const std::size_t n = t.points.size();
  t.barriers.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = (i + 1) % n;
    const GroundPoint f = t.points[k].centre_m - t.points[i].centre_m;
    const GroundPoint left_normal = GroundPoint(-f.y(), f.x()).normalized();
    const TrackBarrier edges[2] = {{t.left_edge(i), t.left_edge(k), left_normal, i, true},
                                   {t.right_edge(i), t.right_edge(k), -left_normal, i, false}};
    for (const TrackBarrier& b : edges)
      if ((b.b_m - b.a_m).norm() > 0 && !shape.covered_by_other_piece(0.5 * (b.a_m + b.b_m), i))
        t.barriers.push_back(b);
  }
}

/// Which side of gate g's line p lies on: > 0 beyond it, along the direction of travel.
double side_of(const TrackGate& g, const GroundPoint& p) { return (p - (g.left_m + g.right_m) / 2).dot(g.forward); }

/// Whether the motion from `a` to `b` crosses gate g within its ends, and which way: +1 forward
/// (from behind the line to on or beyond it), -1 backward, 0 not at all.
int crossing(const TrackGate& g, const GroundPoint& a, const GroundPoint& b) {
  const double sa = side_of(g, a), sb = side_of(g, b);
  const int way = sa < 0 && sb >= 0 ? 1 : (sa >= 0 && sb < 0 ? -1 : 0);
  if (way == 0) return 0;
  const GroundPoint q = a + (b - a) * (sa / (sa - sb));
  const GroundPoint across = g.left_m - g.right_m;
  const double u = (q - g.right_m).dot(across) / across.squaredNorm();
  return u >= 0 && u <= 1 ? way : 0;
}

}  // namespace

GroundPoint Track::forward(std::size_t i) const {
  const std::size_t n = points.size();
  const GroundPoint d = points[(i + 1) % n].centre_m - points[(i + n - 1) % n].centre_m;
  return d / d.norm();
}
GroundPoint Track::left_edge(std::size_t i) const {
  const GroundPoint f = forward(i);
  return points[i].centre_m + points[i].left_m * GroundPoint(-f.y(), f.x());
}
GroundPoint Track::right_edge(std::size_t i) const {
  const GroundPoint f = forward(i);
  return points[i].centre_m - points[i].right_m * GroundPoint(-f.y(), f.x());
}

Track parse_tum_track(const std::string& text, const std::string& path) {
  const std::vector<Row> rows = read_rows(text, path);
  check_closed(rows, path);
  Track t;
  t.source_path = path;
  t.name = std::filesystem::path(path).stem().string();
  for (const Row& r : rows) t.points.push_back(r.point);
  for (std::size_t i = 0; i < t.points.size(); ++i)
    t.length_m += (t.points[(i + 1) % t.points.size()].centre_m - t.points[i].centre_m).norm();
  const TrackShape shape(t);
  check_not_folded(t, shape, rows);
  place_gates(t, shape);
  place_barriers(t, shape);
  return t;
}

SectionRoom section_room(const Track& t, std::size_t i, double reach_m, const std::vector<Box2>& walls) {
  const std::size_t n = t.points.size();
  const TrackPoint& p = t.points[i];
  const GroundPoint f = t.forward(i), left(-f.y(), f.x());
  SectionRoom room{p.right_m - reach_m, p.left_m - reach_m, false, walls.size()};
  // Offsets along the section run from -right (lo) to +left (hi); each wall cuts an interval out.
  std::vector<std::pair<double, double>> cuts;
  const double grow = reach_m + 0.5 * std::max((t.points[(i + 1) % n].centre_m - p.centre_m).norm(),
                                               (p.centre_m - t.points[(i + n - 1) % n].centre_m).norm());
  for (std::size_t k = 0; k < walls.size(); ++k) {
    double lo = -room.right_m, hi = room.left_m;  // the slab method, on the grown box
    bool meets = true;
    for (int a = 0; a < 2 && meets; ++a) {
      const double o = p.centre_m[a], d = left[a];
      const double b0 = walls[k].min_m[a] - grow, b1 = walls[k].max_m[a] + grow;
      if (std::abs(d) < 1e-12) {
        meets = o >= b0 && o <= b1;
        continue;
      }
      const double t0 = std::min((b0 - o) / d, (b1 - o) / d), t1 = std::max((b0 - o) / d, (b1 - o) / d);
      lo = std::max(lo, t0), hi = std::min(hi, t1);
      meets = lo <= hi;
    }
    if (meets) {
      cuts.emplace_back(lo, hi);
      if (room.wall == walls.size()) room.wall = k;
    }
  }
  // The widest stretch of [-right, left] that no cut covers.
  std::sort(cuts.begin(), cuts.end());
  double best_lo = 0, best_hi = -1, from = -room.right_m;
  for (const auto& [lo, hi] : cuts) {
    if (lo - from > best_hi - best_lo) best_lo = from, best_hi = lo;
    from = std::max(from, hi);
  }
  if (room.left_m - from > best_hi - best_lo) best_lo = from, best_hi = room.left_m;
  room.blocked = !(best_hi > best_lo);
  if (!cuts.empty() && !room.blocked) room.right_m = -best_lo, room.left_m = best_hi;
  if (cuts.empty()) room.blocked = room.right_m + room.left_m < 0;
  return room;
}

double least_laps_distance_m(const Track& t, int laps, double radius_m) {
  const std::size_t n = t.points.size();
  std::vector<char> left(n, 0), right(n, 0);  // which pieces keep their barrier on each edge
  for (const TrackBarrier& b : t.barriers) (b.left ? left : right)[b.piece] = 1;
  std::vector<char> gate(n, 0);
  for (const TrackGate& g : t.gates) gate[g.point] = 1;
  struct Cut {
    GroundPoint a, b;
  };
  std::vector<Cut> cuts;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t before = (i + n - 1) % n;
    const bool walled = left[before] && left[i] && right[before] && right[i];
    if (!walled && !gate[i]) continue;
    Cut c{t.left_edge(i), t.right_edge(i)};
    if (walled) {  // the position passes radius_m inside the barriers
      const double w = (c.b - c.a).norm();
      const GroundPoint across = (c.b - c.a) / w, mid = 0.5 * (c.a + c.b);
      if (w > 2 * radius_m)
        c = {c.a + radius_m * across, c.b - radius_m * across};
      else
        c = {mid, mid};
    }
    if (!cuts.empty() && segments_meet(cuts.back().a, cuts.back().b, c.a, c.b)) continue;
    cuts.push_back(c);
  }
  while (cuts.size() > 1 && segments_meet(cuts.back().a, cuts.back().b, cuts.front().a, cuts.front().b))
    cuts.pop_back();
  double lap_m = 0;
  for (std::size_t k = 0; cuts.size() > 1 && k < cuts.size(); ++k) {
    const Cut &g = cuts[k], &h = cuts[(k + 1) % cuts.size()];
    lap_m += std::sqrt(std::min({distance_sq_point_segment(g.a, h.a, h.b), distance_sq_point_segment(g.b, h.a, h.b),
                                 distance_sq_point_segment(h.a, g.a, g.b), distance_sq_point_segment(h.b, g.a, g.b)}));
  }
  return laps * lap_m;
}

double circuit_give_up_s(const Track& track, int laps) {
  return std::clamp(laps * track.length_m / kCircuitGiveUpSpeedMps, rules::kGiveUpS, rules::kMaxGiveUpS);
}

World circuit_world(std::shared_ptr<const Track> track, int laps) {
  const Track& t = *track;
  if (laps < 1 || laps > kMaxLaps)
    throw InputError(t.source_path, "laps",
                     "must be from 1 to " + std::to_string(kMaxLaps) + ", got " + std::to_string(laps));
  if (laps * t.length_m / kCircuitGiveUpSpeedMps > rules::kMaxGiveUpS)
    throw InputError(t.source_path, "laps",
                     std::to_string(laps) + " laps of " + std::to_string(static_cast<long>(t.length_m)) +
                         " m are more than an hour at " + std::to_string(static_cast<int>(kCircuitGiveUpSpeedMps)) +
                         " m/s, the longest race vehsim runs");
  World w;
  w.name = t.name;
  w.source_path = t.source_path;
  GroundPoint lo = t.points[0].centre_m, hi = lo;
  for (std::size_t i = 0; i < t.points.size(); ++i)
    for (const GroundPoint& p : {t.left_edge(i), t.right_edge(i)}) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  lo.array() -= kCircuitMapPadM;
  hi.array() += kCircuitMapPadM;
  TerrainGrid& g = w.grid;
  g.x_n = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / kCircuitCellM)));
  g.z_n = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / kCircuitCellM)));
  g.x_low_m = lo.x(), g.z_low_m = lo.y();
  g.x_high_m = lo.x() + g.x_n * kCircuitCellM, g.z_high_m = lo.y() + g.z_n * kCircuitCellM;
  g.wall.assign(static_cast<std::size_t>(g.x_n) * g.z_n, 0);
  w.start_m = {t.points[0].centre_m.x(), 0, t.points[0].centre_m.y()};
  w.goal_m = w.start_m;
  const GroundPoint f = t.forward(0);
  w.start_heading_rad = std::atan2(f.y(), f.x());
  w.start_field = w.goal_field = "row 1";
  w.track = std::move(track);
  w.laps = laps;
  finish_world(w);
  return w;
}

Track load_tum_track(const std::string& path) { return parse_tum_track(read_input_file(path), path); }

LapCounter::LapCounter(const Track& track) : track_(track) {}

std::size_t LapCounter::next_gate() const {
  const long g = static_cast<long>(track_.gates.size());
  return static_cast<std::size_t>(((passed_ + 1) % g + g) % g);
}

bool LapCounter::step(const GroundPoint& from, const GroundPoint& to, double t_s) {
  const long g = static_cast<long>(track_.gates.size());
  if (crossing(track_.gates[next_gate()], from, to) > 0) {
    ++passed_;
    if (passed_ == g * static_cast<long>(lap_end_s_.size() + 1)) {
      lap_end_s_.push_back(t_s);
      return true;
    }
    return false;
  }
  const std::size_t last = static_cast<std::size_t>((passed_ % g + g) % g);
  if (crossing(track_.gates[last], from, to) < 0) --passed_;
  return false;
}

std::vector<double> LapCounter::lap_times_s() const {
  std::vector<double> out;
  for (std::size_t k = 0; k < lap_end_s_.size(); ++k) out.push_back(lap_end_s_[k] - (k ? lap_end_s_[k - 1] : 0.0));
  return out;
}

}  // namespace vehsim
