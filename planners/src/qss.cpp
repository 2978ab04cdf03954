#include "vehsim/planners/qss.hpp"

#include <algorithm>
#include <cmath>

namespace vehsim {

namespace {

constexpr double kCornerSpeedStepMps = 0.25;
constexpr double kStraightCurvature = 1e-9;  // flatter than this is a straight: the top speed

/// The forward (drive) and backward (brake) passes over `v` from its first entry, each held to
/// the limits; the entries beyond the loop's points are its first ones again when closed.
void passes(const std::vector<GroundPoint>& p, const std::vector<double>& curvature, const QssLimits& l,
            std::vector<double>& v, std::size_t first, bool closed) {
  const std::size_t n = p.size(), count = closed ? n + 1 : n;
  auto at = [&](std::size_t k) { return (first + k) % n; };
  auto ds = [&](std::size_t k) { return (p[at(k)] - p[at(k - 1)]).norm(); };
  auto grip = [&](std::size_t i, double speed, const std::function<double(double)>& along) {
    return along(speed) * qss_share_left(speed * speed * curvature[i], l.lateral_mps2(speed));
  };
  for (std::size_t k = 1; k < count; ++k) {
    const std::size_t i = at(k), h = at(k - 1);
    v[i] = std::min(v[i], std::sqrt(v[h] * v[h] + 2 * grip(h, v[h], l.drive_mps2) * ds(k)));
  }
  for (std::size_t k = count - 1; k-- > 0;) {
    const std::size_t i = at(k), j = at(k + 1);
    v[i] = std::min(v[i], std::sqrt(v[j] * v[j] + 2 * grip(j, v[j], l.brake_mps2) * ds(k + 1)));
  }
}

}  // namespace

double qss_share_left(double lateral_mps2, double limit_mps2) {
  const double r = limit_mps2 > 0 ? lateral_mps2 / limit_mps2 : 1.0;
  return std::sqrt(std::max(0.0, 1.0 - r * r));
}

double qss_corner_speed(const QssLimits& l, double curvature) {
  if (curvature < kStraightCurvature) return l.top_speed_mps;
  double best = 0;
  for (double v = kCornerSpeedStepMps; v <= l.top_speed_mps; v += kCornerSpeedStepMps)
    if (v * v * curvature <= l.lateral_mps2(v)) best = v;
  return best;
}

std::vector<double> qss_speeds(const std::vector<GroundPoint>& p, const std::vector<double>& curvature,
                               const QssLimits& l, const std::vector<bool>& stops, bool closed) {
  const std::size_t n = p.size();
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = stops[i] ? 0 : qss_corner_speed(l, curvature[i]);
  if (n == 0) return v;
  if (!closed) {
    v[0] = 0;
    passes(p, curvature, l, v, 0, false);
    return v;
  }
  // Round the loop from its slowest corner: nothing before it can hold it slower, so the passes
  // from there give the speeds a lap repeats.
  const std::size_t slowest = static_cast<std::size_t>(std::min_element(v.begin(), v.end()) - v.begin());
  passes(p, curvature, l, v, slowest, true);
  return v;
}

std::vector<double> qss_times(const std::vector<GroundPoint>& p, const std::vector<double>& v, bool closed) {
  const std::size_t n = p.size();
  std::vector<double> t(closed ? n + 1 : n, 0.0);
  for (std::size_t k = 1; k < t.size(); ++k) {
    const std::size_t i = k % n, h = k - 1;
    t[k] = t[k - 1] + 2 * (p[i] - p[h]).norm() / std::max(v[i] + v[h], 1e-3);
  }
  return t;
}

std::vector<double> circle_curvature(const std::vector<GroundPoint>& p, std::size_t base, bool closed) {
  const std::size_t n = p.size();
  std::vector<double> k(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t a, b;
    if (closed) {
      a = (i + n - base % n) % n, b = (i + base) % n;
    } else {
      a = i >= base ? i - base : 0, b = std::min(n - 1, i + base);
    }
    const double la = (p[i] - p[a]).norm(), lb = (p[b] - p[i]).norm(), lc = (p[b] - p[a]).norm();
    const double cross = std::abs((p[i] - p[a]).x() * (p[b] - p[a]).y() - (p[i] - p[a]).y() * (p[b] - p[a]).x());
    k[i] = la * lb * lc > 1e-12 ? 2 * cross / (la * lb * lc) : 0;
  }
  return k;
}

}  // namespace vehsim
