// Timing along a line: the friction-circle speed profile (forward and backward passes, crests),
// 2D and 3D time parameterisation, and the time a trajectory enters the goal.
#include "vehsim/planners/trajectory.hpp"

#include "speed_law.hpp"
#include "vehsim/planners/line_timer.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace vehsim {

namespace {

// Over a crest the profile plans this share of the speed at which the wheels stay down: a car's
// tracker braking into a crest overshoots its reference.
constexpr double kCrestSpeedShare = 0.93;

/// What the ground adds at each point: a speed cap over crests and gravity along the path.
struct GroundTerms {
  std::vector<double> cap_mps, along_mps2;
  explicit GroundTerms(const GroundProfile& g) {
    for (std::size_t i = 0; i < g.grade.size(); ++i) {
      const double cos_th = 1 / std::sqrt(1 + g.grade[i] * g.grade[i]);
      const double k = g.vertical_curvature_per_m[i];
      // Over a crest the wheels stay down while v^2 |k| <= g cos(theta); planned a little below.
      cap_mps.push_back(k < 0 ? kCrestSpeedShare * std::sqrt(rules::kGravityMps2 * cos_th / -k)
                              : std::numeric_limits<double>::infinity());
      along_mps2.push_back(-rules::kGravityMps2 * g.grade[i] * cos_th);
    }
  }
};

/// Fastest speeds at the points of a curve with segment lengths `ds` and curvatures `kappa`
/// under `lim`: the speed limit, the friction circle at each point, then a forward pass for
/// traction and a backward pass for braking; with `ground`, its crest caps and gravity too.
std::vector<double> speed_profile(const std::vector<double>& ds, const std::vector<double>& kappa,
                                  const MotionLimits& lim, double v_start, std::optional<double> v_end,
                                  const GroundTerms* ground = nullptr, std::span<const double> cap_mps = {}) {
  const std::size_t n = kappa.size();
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    v[i] = speed_law::curvature_cap_mps(kappa[i], lim);
    if (ground) v[i] = std::min(v[i], ground->cap_mps[i]);
    if (i < cap_mps.size()) v[i] = std::min(v[i], cap_mps[i]);
  }
  v[0] = std::min(v[0], v_start);
  for (std::size_t i = 0; i + 1 < n; ++i)
    v[i + 1] = std::min(v[i + 1],
                        speed_law::accelerated_mps(v[i], kappa[i], ds[i], lim, ground ? ground->along_mps2[i] : 0.0));
  if (v_end) v[n - 1] = std::min(v[n - 1], *v_end);
  for (std::size_t i = n - 1; i-- > 0;)
    v[i] = std::min(
        v[i], speed_law::braked_mps(v[i + 1], kappa[i + 1], ds[i], lim, ground ? ground->along_mps2[i + 1] : 0.0));
  return v;
}

/// Tangential acceleration at point i: that of the segment after it (before it at the end).
double tangential_accel(const std::vector<double>& ds, const std::vector<double>& v, std::size_t i) {
  const std::size_t j = i + 1 < v.size() ? i : i - 1;
  return ds[j] > 0 ? (v[j + 1] * v[j + 1] - v[j] * v[j]) / (2 * ds[j]) : 0.0;
}

/// Knot times from the speeds: constant tangential acceleration on each segment.
std::vector<double> knot_times(const std::vector<double>& ds, const std::vector<double>& v) {
  std::vector<double> t(v.size(), 0.0);
  for (std::size_t i = 0; i + 1 < v.size(); ++i) t[i + 1] = t[i] + speed_law::segment_time_s(ds[i], v[i], v[i + 1]);
  return t;
}

}  // namespace

TimedTrajectory time_parameterize(const Path2& c, const MotionLimits& lim, double v_start, std::optional<double> v_end,
                                  const GroundProfile* ground, std::span<const double> cap_mps) {
  const std::size_t n = c.size();
  if (n < 2) return TimedTrajectory({TrajectorySample{0, n ? c[0] : GroundPoint(0, 0), {0, 0}, {0, 0}}});
  const std::vector<double> kappa = curvature(c);
  std::vector<double> ds(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) ds[i] = (c[i + 1] - c[i]).norm();
  std::optional<GroundTerms> terms;
  if (ground) terms.emplace(*ground);
  const std::vector<double> v = speed_profile(ds, kappa, lim, v_start, v_end, terms ? &*terms : nullptr, cap_mps);
  const std::vector<double> t = knot_times(ds, v);
  std::vector<TrajectorySample> knots(n);
  for (std::size_t i = 0; i < n; ++i) {
    const GroundPoint tangent = path_tangent(c, i).normalized();
    const GroundPoint normal(-tangent.y(), tangent.x());
    knots[i].t_s = t[i];
    knots[i].p_m = c[i];
    knots[i].v_mps = v[i] * tangent;
    knots[i].a_mps2 = tangential_accel(ds, v, i) * tangent + v[i] * v[i] * kappa[i] * normal;
  }
  return TimedTrajectory(std::move(knots));
}

TimedTrajectory time_parameterize_3d(const Path2& c, const std::vector<double>& y, const MotionLimits& lim,
                                     double v_start, std::optional<double> v_end) {
  const std::size_t n = c.size();
  std::vector<Eigen::Vector3d> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = {c[i].x(), y[i], c[i].y()};
  if (n < 2) {
    TrajectorySample k;
    if (n) k.p_m = c[0], k.y_m = y[0];
    return TimedTrajectory({k}, true);
  }
  std::vector<double> ds(n - 1), kappa(n, 0.0);
  std::vector<Eigen::Vector3d> normal(n, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i + 1 < n; ++i) ds[i] = (p[i + 1] - p[i]).norm();
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector3d a = p[i] - p[i - 1], b = p[i + 1] - p[i], cc = p[i + 1] - p[i - 1];
    const double den = a.norm() * b.norm() * cc.norm();
    if (den <= 1e-12) continue;
    kappa[i] = 2.0 * a.cross(b).norm() / den;  // Menger curvature of the three points
    const Eigen::Vector3d turn = b.normalized() - a.normalized();
    const Eigen::Vector3d t = cc.normalized();
    const Eigen::Vector3d perp = turn - turn.dot(t) * t;
    if (perp.norm() > 1e-12) normal[i] = perp.normalized();
  }
  const std::vector<double> v = speed_profile(ds, kappa, lim, v_start, v_end);
  const std::vector<double> t = knot_times(ds, v);
  std::vector<TrajectorySample> knots(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d tangent = (p[std::min(i + 1, n - 1)] - p[i == 0 ? 0 : i - 1]).normalized();
    const Eigen::Vector3d vel = v[i] * tangent;
    const Eigen::Vector3d acc = tangential_accel(ds, v, i) * tangent + v[i] * v[i] * kappa[i] * normal[i];
    knots[i].t_s = t[i];
    knots[i].p_m = c[i];
    knots[i].y_m = y[i];
    knots[i].v_mps = {vel.x(), vel.z()};
    knots[i].vy_mps = vel.y();
    knots[i].a_mps2 = {acc.x(), acc.z()};
    knots[i].ay_mps2 = acc.y();
  }
  return TimedTrajectory(std::move(knots), true);
}

namespace {

/// Time at which points `p` reached at times `t` first enter `goal`; the last time if never.
double entry_time_s(const std::vector<GroundPoint>& p, const std::vector<double>& t, const GoalDisc& goal) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!goal.contains(p[i])) continue;
    if (i == 0) return t[0];
    const double f = entry_fraction(p[i - 1], p[i], goal);
    return t[i - 1] + f * (t[i] - t[i - 1]);
  }
  return t.empty() ? 0.0 : t.back();
}

}  // namespace

double time_to_goal_s(const TimedTrajectory& t, const GoalDisc& goal) {
  std::vector<GroundPoint> p;
  std::vector<double> times;
  for (const TrajectorySample& k : t.knots()) {
    p.push_back(k.p_m);
    times.push_back(k.t_s);
  }
  return entry_time_s(p, times, goal);
}

}  // namespace vehsim
