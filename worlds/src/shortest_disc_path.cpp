#include "vehsim/worlds/shortest_disc_path.hpp"

#include "vehsim/worlds/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <tuple>

namespace vehsim {

namespace {

/// How far inside a grown wall a path may touch: the tangents touch the corner circles exactly,
/// which rounding puts a hair on either side. A path that cuts a wall by this much is only shorter,
/// so the bound stays a bound.
constexpr double kTouchM = 1e-7;
/// A wall a path meets brings the walls this many radii around it into the graph with it.
constexpr double kNeighbourRadii = 16;
constexpr double kArcCheckRad = M_PI / 180;  // an arc is checked against the other walls every degree

// Squared distances throughout (vehsim/worlds/clearance.hpp's): they are compared with the
// squared radius, and std::hypot's care for overflow would cost most of the search.

/// The segment meets the box (Liang-Barsky clipping).
bool segment_meets_box(const GroundPoint& a, const GroundPoint& b, const Box2& box) {
  double t0 = 0, t1 = 1;
  const GroundPoint d = b - a;
  for (int axis = 0; axis < 2; ++axis) {
    const double lo = box.min_m[axis] - a[axis], hi = box.max_m[axis] - a[axis];
    if (d[axis] == 0) {
      if (lo > 0 || hi < 0) return false;
      continue;
    }
    double u = lo / d[axis], v = hi / d[axis];
    if (u > v) std::swap(u, v);
    t0 = std::max(t0, u), t1 = std::min(t1, v);
    if (t0 > t1) return false;
  }
  return true;
}

double squared_segment_box_distance(const GroundPoint& a, const GroundPoint& b, const Box2& box) {
  if (segment_meets_box(a, b, box)) return 0;
  double d = std::min(distance_sq(a, box), distance_sq(b, box));
  for (const GroundPoint& c :
       {box.min_m, box.max_m, GroundPoint(box.min_m.x(), box.max_m.y()), GroundPoint(box.max_m.x(), box.min_m.y())})
    d = std::min(d, distance_sq_point_segment(c, a, b));
  return d;
}

/// Boxes sorted into the cells of a uniform grid, for the boxes near a point or a segment.
class BoxIndex {
 public:
  /// `boxes` grown by `grow_m`; must outlive the index.
  BoxIndex(const std::vector<Box2>& boxes, double grow_m) : boxes_(boxes), grow_(grow_m), stamp_(boxes.size(), 0) {
    if (boxes.empty()) return;
    lo_ = boxes[0].min_m, hi_ = boxes[0].max_m;
    for (const Box2& b : boxes) lo_ = lo_.cwiseMin(b.min_m), hi_ = hi_.cwiseMax(b.max_m);
    lo_.array() -= grow_, hi_.array() += grow_;
    const GroundPoint span = hi_ - lo_;
    // About one box a cell, and no more cells than kCellsPerBox times the boxes.
    cell_ = std::max({std::sqrt(span.x() * span.y() / static_cast<double>(boxes.size())), 2 * grow_, 1e-6});
    nx_ = std::max(1, static_cast<int>(std::min(4096.0, std::ceil(span.x() / cell_))));
    ny_ = std::max(1, static_cast<int>(std::min(4096.0, std::ceil(span.y() / cell_))));
    cells_.resize(static_cast<std::size_t>(nx_) * ny_);
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      int x0, y0, x1, y1;
      range(boxes[k].min_m.array() - grow_, boxes[k].max_m.array() + grow_, x0, y0, x1, y1);
      for (int x = x0; x <= x1; ++x)
        for (int y = y0; y <= y1; ++y) cells_[static_cast<std::size_t>(x) * ny_ + y].push_back(static_cast<int>(k));
    }
  }
  double cell_m() const { return cell_; }
  /// Whether [lo, hi] meets the grown boxes' extent at all.
  bool overlaps(const GroundPoint& lo, const GroundPoint& hi) const {
    return !boxes_.empty() && hi.x() >= lo_.x() && lo.x() <= hi_.x() && hi.y() >= lo_.y() && lo.y() <= hi_.y();
  }
  /// Calls f(k) once for each box k whose grown box meets [lo, hi]; stops early when f returns false.
  template <class F>
  bool each_near(const GroundPoint& lo, const GroundPoint& hi, F&& f) const {
    new_query();
    return visit(lo, hi, f);
  }
  /// Starts a query of several visit()s, in which each box is met once.
  void new_query() const { ++round_; }
  template <class F>
  bool visit(const GroundPoint& lo, const GroundPoint& hi, F&& f) const {
    if (boxes_.empty() || hi.x() < lo_.x() || lo.x() > hi_.x() || hi.y() < lo_.y() || lo.y() > hi_.y()) return true;
    int x0, y0, x1, y1;
    range(lo, hi, x0, y0, x1, y1);
    for (int x = x0; x <= x1; ++x)
      for (int y = y0; y <= y1; ++y)
        for (const int k : cells_[static_cast<std::size_t>(x) * ny_ + y]) {
          if (stamp_[k] == round_) continue;
          stamp_[k] = round_;
          if (!f(k)) return false;
        }
    return true;
  }

 private:
  void range(const GroundPoint& lo, const GroundPoint& hi, int& x0, int& y0, int& x1, int& y1) const {
    auto at = [&](double v, double origin, int n) {
      return std::clamp(static_cast<int>(std::floor((v - origin) / cell_)), 0, n - 1);
    };
    x0 = at(lo.x(), lo_.x(), nx_), x1 = at(hi.x(), lo_.x(), nx_);
    y0 = at(lo.y(), lo_.y(), ny_), y1 = at(hi.y(), lo_.y(), ny_);
  }

  const std::vector<Box2>& boxes_;
  double grow_;
  GroundPoint lo_{0, 0}, hi_{0, 0};
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
  mutable std::vector<unsigned> stamp_;
  mutable unsigned round_ = 0;
};

/// Calls hit(k) for each box k nearer than sqrt(reach2) to the segment ab (the segment walked in
/// pieces of about an index cell, so that a long one looks only at the cells along it); stops
/// when hit returns false and returns whether no box was that near.
template <class Hit>
bool segment_clear_of(const std::vector<Box2>& boxes, const BoxIndex& index, const GroundPoint& a, const GroundPoint& b,
                      double reach2, Hit&& hit) {
  if (!index.overlaps(a.cwiseMin(b), a.cwiseMax(b))) return true;
  const int pieces = std::max(1, static_cast<int>(std::min(1e6, std::ceil((b - a).norm() / index.cell_m()))));
  const double reach = std::sqrt(reach2);
  bool clear = true;
  index.new_query();
  for (int i = 0; i < pieces; ++i) {
    const GroundPoint p = a + (b - a) * (static_cast<double>(i) / pieces);
    const GroundPoint q = i + 1 == pieces ? b : GroundPoint(a + (b - a) * (static_cast<double>(i + 1) / pieces));
    const bool go_on = index.visit(p.cwiseMin(q), p.cwiseMax(q), [&](int k) {
      // A segment that misses the box grown square by the reach is clear of it: the cheap test first.
      const Box2 grown{boxes[k].min_m.array() - reach, boxes[k].max_m.array() + reach};
      if (!segment_meets_box(a, b, grown) || squared_segment_box_distance(a, b, boxes[k]) >= reach2) return true;
      clear = false;
      return hit(k);
    });
    if (!go_on) return false;
  }
  return clear;
}

/// A corner circle: centred on a wall's corner, radius r, of which only the quarter facing away
/// from the wall (angles [from, from + pi/2]) bounds the grown wall.
struct Circle {
  GroundPoint centre;
  double from_rad;
  GroundPoint facing;  ///< the quarter's middle direction, (+-1, +-1): a direction u is in it when both
                       ///< of u's components have facing's signs
};

/// What a graph over some walls leaves the next graph, over those and more: adding walls only
/// removes corner circles and tangents, so a tangent between two circles of the last graph is
/// one of its clear tangents, checked against the added walls alone.
struct GraphMemo {
  std::map<std::tuple<double, double, int>, int> ids;  ///< each corner circle's id, for good
  std::vector<char> was_circle;                        ///< by id: a circle of the last graph
  struct Tangent {
    int a, b;  ///< ids
    GroundPoint ua, ub;
  };
  std::vector<Tangent> clear;  ///< the last graph's tangents between circles
};

/// The graph of tangent points and the search over it.
class TangentGraph {
 public:
  /// `memo` (optional) holds the last graph's of the same walls but `added`; it is updated.
  TangentGraph(const std::vector<Box2>& walls, double r, const GroundPoint& start, const GoalDisc& goal,
               GraphMemo* memo = nullptr, const std::vector<Box2>& added = {})
      : walls_(walls),
        index_(walls, r),
        added_(added),
        added_index_(added, r),
        r_(r),
        reach2_((r - kTouchM) * (r - kTouchM)),
        goal_(goal),
        memo_(memo) {
    make_circles();
    add_node(start, -1, 0);
  }

  DiscPath solve() {
    if (!clear_point(nodes_[0].p)) return {};
    add_point_tangents(0, nodes_[0].p);
    add_goal_corners();
    for (std::size_t a = 0; a < circles_.size(); ++a) add_goal_tangents(a);
    add_all_bitangents();
    add_arcs();
    return search();
  }

 private:
  struct Node {
    GroundPoint p;
    int circle;  ///< -1 for the start
    double angle;
  };
  struct Edge {
    int to;
    double cost;
  };

  void make_circles() {
    std::set<std::tuple<double, double, int>> seen;  // a corner and its quarter, once
    for (const Box2& b : walls_) {
      const GroundPoint corners[4] = {b.min_m, {b.max_m.x(), b.min_m.y()}, b.max_m, {b.min_m.x(), b.max_m.y()}};
      const double from[4] = {M_PI, 1.5 * M_PI, 0, 0.5 * M_PI};  // the quarter facing away from the wall
      for (int k = 0; k < 4; ++k) {
        if (!seen.emplace(corners[k].x(), corners[k].y(), k).second) continue;
        const double mid = from[k] + M_PI / 4;
        if (clear_point(corners[k] + r_ * GroundPoint(std::cos(mid), std::sin(mid))) ||
            clear_point(corners[k] + r_ * GroundPoint(std::cos(from[k] + 0.01), std::sin(from[k] + 0.01))) ||
            clear_point(corners[k] +
                        r_ * GroundPoint(std::cos(from[k] + M_PI / 2 - 0.01), std::sin(from[k] + M_PI / 2 - 0.01)))) {
          circles_.push_back(
              {corners[k], from[k], GroundPoint(std::cos(mid) > 0 ? 1 : -1, std::sin(mid) > 0 ? 1 : -1)});
          if (memo_) id_.push_back(memo_->ids.emplace(seen_key(corners[k], k), memo_->ids.size()).first->second);
        }
      }
    }
    on_circle_.resize(circles_.size());
  }
  static std::tuple<double, double, int> seen_key(const GroundPoint& p, int k) { return {p.x(), p.y(), k}; }

  /// The tangents between every two circles; with a memo, between two circles of the last graph
  /// only its clear ones, checked against the added walls.
  void add_all_bitangents() {
    std::vector<char> old(circles_.size(), 0);
    if (memo_)
      for (std::size_t c = 0; c < circles_.size(); ++c)
        old[c] = static_cast<std::size_t>(id_[c]) < memo_->was_circle.size() && memo_->was_circle[id_[c]];
    for (std::size_t a = 0; a < circles_.size(); ++a)
      for (std::size_t b = a + 1; b < circles_.size(); ++b)
        if (!old[a] || !old[b]) add_bitangents(a, b);
    if (!memo_) return;
    std::vector<int> at(memo_->ids.size(), -1);  // id -> circle
    for (std::size_t c = 0; c < circles_.size(); ++c) at[id_[c]] = static_cast<int>(c);
    for (const GraphMemo::Tangent& t : memo_->clear) {
      const int a = at[t.a], b = at[t.b];
      if (a < 0 || b < 0) continue;
      const GroundPoint pa = circles_[a].centre + r_ * t.ua, pb = circles_[b].centre + r_ * t.ub;
      if (clear_of_added(pa, pb)) link_tangent(a, b, t.ua, t.ub, pa, pb);
    }
    memo_->was_circle.assign(memo_->ids.size(), 0);
    for (std::size_t c = 0; c < circles_.size(); ++c) memo_->was_circle[id_[c]] = 1;
    memo_->clear = std::move(clear_);
  }
  bool clear_of_added(const GroundPoint& a, const GroundPoint& b) const {
    for (const GroundPoint& p : {a, b})
      if (!added_index_.each_near(p, p, [&](int k) { return distance_sq(p, added_[k]) >= reach2_; })) return false;
    return segment_clear_of(added_, added_index_, a, b, reach2_, [](int) { return false; });
  }
  void link_tangent(std::size_t a, std::size_t b, const GroundPoint& ua, const GroundPoint& ub, const GroundPoint& pa,
                    const GroundPoint& pb) {
    link(add_node(pa, static_cast<int>(a), std::atan2(ua.y(), ua.x())),
         add_node(pb, static_cast<int>(b), std::atan2(ub.y(), ub.x())), (pb - pa).norm());
    if (memo_) clear_.push_back({id_[a], id_[b], ua, ub});
  }

  bool clear_point(const GroundPoint& p) const {
    return index_.each_near(p, p, [&](int k) { return distance_sq(p, walls_[k]) >= reach2_; });
  }
  bool clear_segment(const GroundPoint& a, const GroundPoint& b) const {
    return segment_clear_of(walls_, index_, a, b, reach2_, [](int) { return false; });
  }
  /// The angle of a point on circle c within its quarter, or a negative number when outside it.
  double quarter_angle(std::size_t c, double angle) const {
    double u = std::fmod(angle - circles_[c].from_rad, 2 * M_PI);
    if (u < 0) u += 2 * M_PI;
    return u <= M_PI / 2 + 1e-12 ? u : -1;
  }
  GroundPoint on(std::size_t c, double angle) const {
    return circles_[c].centre + r_ * GroundPoint(std::cos(angle), std::sin(angle));
  }

  int add_node(const GroundPoint& p, int circle, double angle) {
    nodes_.push_back({p, circle, angle});
    edges_.emplace_back();
    if (circle >= 0) on_circle_[circle].push_back(static_cast<int>(nodes_.size()) - 1);
    return static_cast<int>(nodes_.size()) - 1;
  }
  void link(int a, int b, double cost) {
    edges_[a].push_back({b, cost});
    edges_[b].push_back({a, cost});
  }
  /// A tangent point at `angle` on circle c, when it lies on the circle's quarter and clear.
  int tangent_node(std::size_t c, double angle) {
    if (quarter_angle(c, angle) < 0) return -1;
    const GroundPoint p = on(c, angle);
    if (!clear_point(p)) return -1;
    return add_node(p, static_cast<int>(c), angle);
  }

  /// The two tangents from node `from` (a point) to each circle.
  void add_point_tangents(int from, const GroundPoint p) {  // a copy: adding nodes moves them
    for (std::size_t c = 0; c < circles_.size(); ++c) {
      const GroundPoint d = p - circles_[c].centre;
      const double dist = d.norm();
      if (dist <= r_) continue;
      const double phi = std::atan2(d.y(), d.x()), alpha = std::acos(r_ / dist);
      for (const double a : {phi + alpha, phi - alpha}) {
        const int t = tangent_node(c, a);
        if (t >= 0 && clear_segment(p, nodes_[t].p)) link(from, t, (p - nodes_[t].p).norm());
      }
    }
  }
  /// Where the goal's circle crosses the grown walls' edges: the corners of the goal region a
  /// path may end at when the way straight toward the goal's centre is blocked there. Each is a
  /// node the start and the circles' tangents reach.
  void add_goal_corners() {
    const GroundPoint g = goal_.centre_m;
    const double R = goal_.radius_m;
    std::vector<GroundPoint> points;
    auto on_line = [&](int axis, double at, double lo, double hi) {  // the line coordinate[axis] = at
      const double off = at - g[axis];
      if (std::abs(off) > R) return;
      const double half = std::sqrt(R * R - off * off);
      for (const double along : {g[1 - axis] - half, g[1 - axis] + half}) {
        if (along < lo || along > hi) continue;
        GroundPoint p;
        p[axis] = at, p[1 - axis] = along;
        points.push_back(p);
      }
    };
    for (const Box2& b : walls_) {
      on_line(0, b.min_m.x() - r_, b.min_m.y(), b.max_m.y());
      on_line(0, b.max_m.x() + r_, b.min_m.y(), b.max_m.y());
      on_line(1, b.min_m.y() - r_, b.min_m.x(), b.max_m.x());
      on_line(1, b.max_m.y() + r_, b.min_m.x(), b.max_m.x());
    }
    for (const Circle& c : circles_) {  // the circle of radius R about g and the corner's, r
      const GroundPoint d = c.centre - g;
      const double dist = d.norm();
      if (dist <= 0 || dist > R + r_ || dist < std::abs(R - r_)) continue;
      const double a = (R * R - r_ * r_ + dist * dist) / (2 * dist), h = std::sqrt(std::max(0.0, R * R - a * a));
      const GroundPoint mid = g + d * (a / dist), n = GroundPoint(-d.y(), d.x()) / dist;
      points.push_back(mid + h * n);
      points.push_back(mid - h * n);
    }
    for (const GroundPoint& p : points) {
      if (!clear_point(p)) continue;
      const int node = add_node(p, -1, 0);
      add_point_tangents(node, p);
      if (clear_segment(nodes_[0].p, p)) link(0, node, (p - nodes_[0].p).norm());
    }
  }

  /// The tangents from the goal's centre to circle c: where a path leaves the circle straight
  /// for the goal.
  void add_goal_tangents(std::size_t c) {
    const GroundPoint d = goal_.centre_m - circles_[c].centre;
    const double dist = d.norm();
    if (dist <= r_) return;
    const double phi = std::atan2(d.y(), d.x()), alpha = std::acos(r_ / dist);
    for (const double a : {phi + alpha, phi - alpha}) tangent_node(c, a);
  }
  /// The four tangents common to circles a and b (two outer, two crossing between them).
  void add_bitangents(std::size_t a, std::size_t b) {
    const GroundPoint d = circles_[b].centre - circles_[a].centre;
    const double dist2 = d.squaredNorm();
    if (dist2 <= 0) return;
    const double dist = std::sqrt(dist2);
    const GroundPoint e = d / dist, n(-e.y(), e.x());
    // ua, ub: unit directions from the centres to the tangent points (no trigonometry: this runs
    // for every pair of circles).
    auto pair = [&](const GroundPoint& ua, const GroundPoint& ub) {
      if (!in_quarter(a, ua) || !in_quarter(b, ub)) return;
      const GroundPoint pa = circles_[a].centre + r_ * ua, pb = circles_[b].centre + r_ * ub;
      if (!clear_point(pa) || !clear_point(pb) || !clear_segment(pa, pb)) return;
      link_tangent(a, b, ua, ub, pa, pb);
    };
    pair(n, n);  // outer: both on the same side
    pair(-n, -n);
    if (dist > 2 * r_) {
      const double c = 2 * r_ / dist, s = std::sqrt(1 - c * c);  // cos and sin of the crossing angle
      const GroundPoint plus = c * e + s * n, minus = c * e - s * n;
      pair(plus, -plus);  // crossing: mirror images through the midpoint
      pair(minus, -minus);
    }
  }
  /// Whether direction u from circle c's centre points into its quarter.
  bool in_quarter(std::size_t c, const GroundPoint& u) const {
    constexpr double kEdge = 1e-12;  // the quarter's ends included, as quarter_angle() has them
    return u.x() * circles_[c].facing.x() >= -kEdge && u.y() * circles_[c].facing.y() >= -kEdge;
  }
  /// Each circle's tangent points joined in order along its quarter, where the arc is clear.
  void add_arcs() {
    for (std::size_t c = 0; c < circles_.size(); ++c) {
      std::vector<int>& ids = on_circle_[c];
      std::sort(ids.begin(), ids.end(),
                [&](int x, int y) { return quarter_angle(c, nodes_[x].angle) < quarter_angle(c, nodes_[y].angle); });
      for (std::size_t k = 1; k < ids.size(); ++k) {
        const double u0 = quarter_angle(c, nodes_[ids[k - 1]].angle), u1 = quarter_angle(c, nodes_[ids[k]].angle);
        bool clear = true;
        for (double u = u0 + kArcCheckRad; u < u1 && clear; u += kArcCheckRad)
          clear = clear_point(on(c, circles_[c].from_rad + u));
        if (clear) link(ids[k - 1], ids[k], r_ * (u1 - u0));
      }
    }
  }

  /// Dijkstra from the start; a node's way into the goal is the straight one toward its centre.
  DiscPath search() {
    const std::size_t n = nodes_.size();
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    std::vector<int> parent(n, -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    dist[0] = 0;
    open.push({0, 0});
    double best = std::numeric_limits<double>::infinity();
    int best_node = -1;
    GroundPoint best_entry(0, 0);
    while (!open.empty()) {
      const auto [d, k] = open.top();
      open.pop();
      if (d > dist[k] || d >= best) continue;
      const GroundPoint& p = nodes_[k].p;
      const GroundPoint to_goal = goal_.centre_m - p;
      const double left = std::max(0.0, to_goal.norm() - goal_.radius_m);
      const GroundPoint entry = left > 0 ? GroundPoint(p + to_goal * (left / to_goal.norm())) : p;
      if (d + left < best && (left == 0 || clear_segment(p, entry))) best = d + left, best_node = k, best_entry = entry;
      for (const Edge& e : edges_[k])
        if (d + e.cost < dist[e.to]) dist[e.to] = d + e.cost, parent[e.to] = k, open.push({dist[e.to], e.to});
    }
    if (best_node < 0) return {};
    DiscPath out{true, true, best, {best_entry}};
    for (int k = best_node; k >= 0; k = parent[k]) {
      const int up = parent[k];
      out.points.push_back(nodes_[k].p);
      if (up >= 0 && nodes_[up].circle >= 0 && nodes_[up].circle == nodes_[k].circle) {  // an arc: its samples
        const std::size_t c = static_cast<std::size_t>(nodes_[k].circle);
        const double u0 = quarter_angle(c, nodes_[k].angle), u1 = quarter_angle(c, nodes_[up].angle);
        const int steps = static_cast<int>(std::ceil(std::abs(u1 - u0) / kArcCheckRad));
        for (int s = 1; s < steps; ++s) out.points.push_back(on(c, circles_[c].from_rad + u0 + (u1 - u0) * s / steps));
      }
    }
    std::reverse(out.points.begin(), out.points.end());
    return out;
  }

  const std::vector<Box2>& walls_;
  const BoxIndex index_;
  const std::vector<Box2>& added_;
  const BoxIndex added_index_;
  const double r_;
  const double reach2_;  ///< a wall nearer than this (squared) to a path's point blocks it
  const GoalDisc goal_;
  GraphMemo* memo_;
  std::vector<int> id_;  ///< by circle: its id in the memo
  std::vector<GraphMemo::Tangent> clear_;
  std::vector<Circle> circles_;
  std::vector<std::vector<int>> on_circle_;
  std::vector<Node> nodes_;
  std::vector<std::vector<Edge>> edges_;
};

}  // namespace

namespace {

/// The walls not yet in the graph that the path's polyline comes nearer to than the radius.
std::vector<int> walls_met(const DiscPath& path, const std::vector<Box2>& walls, const BoxIndex& index, double reach2,
                           const std::vector<char>& in_graph) {
  std::vector<char> met(walls.size(), 0);
  std::vector<int> out;
  for (std::size_t i = 1; i < path.points.size(); ++i)
    segment_clear_of(walls, index, path.points[i - 1], path.points[i], reach2, [&](int k) {
      if (!in_graph[k] && !met[k]) met[k] = 1, out.push_back(k);
      return true;
    });
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

DiscPath shortest_disc_path(const std::vector<Box2>& walls, double radius_m, const GroundPoint& start,
                            const GoalDisc& goal, const DiscPathOptions& options) {
  if (walls.size() <= options.all_walls_at_once) return TangentGraph(walls, radius_m, start, goal).solve();
  const BoxIndex index(walls, radius_m);
  const double reach2 = (radius_m - kTouchM) * (radius_m - kTouchM);
  if (!index.each_near(start, start, [&](int k) { return distance_sq(start, walls[k]) >= reach2; })) return {};
  // A graph over some of the walls gives a path no longer than the shortest among all of them;
  // the walls that path meets join the graph until it meets none (the path is then exact).
  std::vector<char> in_graph(walls.size(), 0);
  std::vector<Box2> some, added;
  GraphMemo memo;
  for (std::size_t round = 0;; ++round) {
    DiscPath path = TangentGraph(some, radius_m, start, goal, &memo, added).solve();
    added.clear();
    if (!path.found) return path;
    const std::vector<int> met = walls_met(path, walls, index, reach2, in_graph);
    if (met.empty()) return path;
    if (some.size() + met.size() > options.max_graph_walls || round + 1 >= options.max_rounds) {
      path.exact = false;
      return path;
    }
    for (const int k : met) in_graph[k] = 1, some.push_back(walls[k]), added.push_back(walls[k]);
    // The walls near each too: the walls of one block of the map come in at once, not a round each.
    for (const int k : met)
      index.each_near(walls[k].min_m.array() - kNeighbourRadii * radius_m,
                      walls[k].max_m.array() + kNeighbourRadii * radius_m, [&](int j) {
                        if (!in_graph[j]) in_graph[j] = 1, some.push_back(walls[j]), added.push_back(walls[j]);
                        return true;
                      });
  }
}

double least_time_s(double length_m, double max_speed_mps, double max_accel_mps2, double step_s) {
  // The speed after each step moves the vehicle (v += a dt, clipped; x += v dt), so k steps of
  // full acceleration cover a dt^2 k (k + 1) / 2, half a step's more than a continuous ramp.
  constexpr double kReachedM = 1e-9;
  double v = 0, covered = 0;
  long steps = 0;
  while (v < max_speed_mps) {
    if (covered >= length_m - kReachedM) return steps * step_s;
    v = std::min(max_speed_mps, v + max_accel_mps2 * step_s);
    covered += v * step_s;
    ++steps;
  }
  if (covered >= length_m - kReachedM) return steps * step_s;
  return (steps + std::ceil((length_m - covered - kReachedM) / (max_speed_mps * step_s))) * step_s;
}

}  // namespace vehsim
