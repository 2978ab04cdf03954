#include "vehsim/worlds/shortest_disc_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <set>
#include <tuple>

namespace vehsim {

namespace {

/// How far inside a grown wall a path may touch: the tangents touch the corner circles exactly,
/// which rounding puts a hair on either side. A path that cuts a wall by this much is only shorter,
/// so the bound stays a bound.
constexpr double kTouchM = 1e-7;
constexpr double kArcCheckRad = M_PI / 180;  // an arc is checked against the other walls every degree

// Squared distances throughout: they are compared with the squared radius, and std::hypot's care
// for overflow would cost most of the search.
double squared_distance_to_box(const GroundPoint& p, const Box2& b) {
  const double dx = std::max({b.min_m.x() - p.x(), 0.0, p.x() - b.max_m.x()});
  const double dy = std::max({b.min_m.y() - p.y(), 0.0, p.y() - b.max_m.y()});
  return dx * dx + dy * dy;
}

double squared_distance_to_segment(const GroundPoint& p, const GroundPoint& a, const GroundPoint& b) {
  const GroundPoint d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).squaredNorm();
}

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
  double d = std::min(squared_distance_to_box(a, box), squared_distance_to_box(b, box));
  for (const GroundPoint& c :
       {box.min_m, box.max_m, GroundPoint(box.min_m.x(), box.max_m.y()), GroundPoint(box.max_m.x(), box.min_m.y())})
    d = std::min(d, squared_distance_to_segment(c, a, b));
  return d;
}

/// A corner circle: centred on a wall's corner, radius r, of which only the quarter facing away
/// from the wall (angles [from, from + pi/2]) bounds the grown wall.
struct Circle {
  GroundPoint centre;
  double from_rad;
};

/// The graph of tangent points and the search over it.
class TangentGraph {
 public:
  TangentGraph(const std::vector<Box2>& walls, double r, const GroundPoint& start, const GoalDisc& goal)
      : walls_(walls), r_(r), reach2_((r - kTouchM) * (r - kTouchM)), goal_(goal) {
    make_circles();
    add_node(start, -1, 0);
  }

  DiscPath solve() {
    if (!clear_point(nodes_[0].p)) return {};
    add_point_tangents(0, nodes_[0].p);
    add_goal_corners();
    for (std::size_t a = 0; a < circles_.size(); ++a) add_goal_tangents(a);
    for (std::size_t a = 0; a < circles_.size(); ++a)
      for (std::size_t b = a + 1; b < circles_.size(); ++b) add_bitangents(a, b);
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
                        r_ * GroundPoint(std::cos(from[k] + M_PI / 2 - 0.01), std::sin(from[k] + M_PI / 2 - 0.01))))
          circles_.push_back({corners[k], from[k]});
      }
    }
    on_circle_.resize(circles_.size());
  }

  bool clear_point(const GroundPoint& p) const {
    for (const Box2& b : walls_)
      if (squared_distance_to_box(p, b) < reach2_) return false;
    return true;
  }
  bool clear_segment(const GroundPoint& a, const GroundPoint& b) const {
    const double lo_x = std::min(a.x(), b.x()) - r_, hi_x = std::max(a.x(), b.x()) + r_;
    const double lo_y = std::min(a.y(), b.y()) - r_, hi_y = std::max(a.y(), b.y()) + r_;
    for (const Box2& w : walls_) {
      if (w.max_m.x() < lo_x || w.min_m.x() > hi_x || w.max_m.y() < lo_y || w.min_m.y() > hi_y) continue;
      if (squared_segment_box_distance(a, b, w) < reach2_) return false;
    }
    return true;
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
    const double dist = d.norm();
    if (dist <= 0) return;
    const double phi = std::atan2(d.y(), d.x());
    auto pair = [&](double angle_a, double angle_b) {
      if (quarter_angle(a, angle_a) < 0 || quarter_angle(b, angle_b) < 0) return;
      const GroundPoint pa = on(a, angle_a), pb = on(b, angle_b);
      if (!clear_point(pa) || !clear_point(pb) || !clear_segment(pa, pb)) return;
      link(add_node(pa, static_cast<int>(a), angle_a), add_node(pb, static_cast<int>(b), angle_b), (pb - pa).norm());
    };
    pair(phi + M_PI / 2, phi + M_PI / 2);  // outer: both on the same side
    pair(phi - M_PI / 2, phi - M_PI / 2);
    if (dist > 2 * r_) {
      const double beta = std::acos(2 * r_ / dist);
      pair(phi + beta, phi + beta + M_PI);  // crossing: mirror images through the midpoint
      pair(phi - beta, phi - beta + M_PI);
    }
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
    DiscPath out{true, best, {best_entry}};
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
  const double r_;
  const double reach2_;  ///< a wall nearer than this (squared) to a path's point blocks it
  const GoalDisc goal_;
  std::vector<Circle> circles_;
  std::vector<std::vector<int>> on_circle_;
  std::vector<Node> nodes_;
  std::vector<std::vector<Edge>> edges_;
};

}  // namespace

DiscPath shortest_disc_path(const std::vector<Box2>& walls, double radius_m, const GroundPoint& start,
                            const GoalDisc& goal) {
  return TangentGraph(walls, radius_m, start, goal).solve();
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
