// Formulas of Reeds & Shepp (1990), section 8, for unit turning radius; the numbering (8.1 …
// 8.11) is the paper's. Each formula solves one base type in the start's frame; the other types
// of a family follow by time-flip (x, y, phi) -> (-x, y, -phi), reflection (x, -y, -phi) and
// reversal (driving the path backwards, goal and start swapped).
#include "vehsim/planners/reeds_shepp.hpp"

#include <cmath>
#include <limits>

namespace vehsim {

namespace {

using Seg = ReedsSheppPath::Segment;
constexpr Seg L = Seg::kLeft, S = Seg::kStraight, R = Seg::kRight, N = Seg::kNone;
constexpr double kPi = M_PI;
constexpr double kHalfPi = M_PI / 2;
constexpr double kZero = 10 * std::numeric_limits<double>::epsilon();

// The 18 letter words of the paper's table; sign patterns distinguish the 48 types.
constexpr Seg kWords[18][5] = {{L, R, L, N, N}, {R, L, R, N, N}, {L, R, L, R, N}, {R, L, R, L, N}, {L, R, S, L, N},
                               {R, L, S, R, N}, {L, S, R, L, N}, {R, S, L, R, N}, {L, R, S, R, N}, {R, L, S, L, N},
                               {R, S, R, L, N}, {L, S, L, R, N}, {L, S, R, N, N}, {R, S, L, N, N}, {L, S, L, N, N},
                               {R, S, R, N, N}, {L, R, S, L, R}, {R, L, S, R, L}};

/// Angle in (-pi, pi].
double mod2pi(double a) {
  double v = std::fmod(a, 2 * kPi);
  if (v < -kPi)
    v += 2 * kPi;
  else if (v > kPi)
    v -= 2 * kPi;
  return v;
}

void polar(double x, double y, double& r, double& theta) {
  r = std::sqrt(x * x + y * y);
  theta = std::atan2(y, x);
}

void tau_omega(double u, double v, double xi, double eta, double phi, double& tau, double& omega) {
  const double delta = mod2pi(u - v);
  const double A = std::sin(u) - std::sin(delta), B = std::cos(u) - std::cos(delta) - 1;
  const double t1 = std::atan2(eta * A - xi * B, xi * A + eta * B);
  const double t2 = 2 * (std::cos(delta) - std::cos(v) - std::cos(u)) + 3;
  tau = t2 < 0 ? mod2pi(t1 + kPi) : mod2pi(t1);
  omega = mod2pi(tau - u + v - phi);
}

// 8.1
bool LpSpLp(double x, double y, double phi, double sp, double cp, double& t, double& u, double& v) {
  polar(x - sp, y - 1 + cp, u, t);
  if (t < -kZero) return false;
  v = mod2pi(phi - t);
  return v >= -kZero;
}

// 8.2
bool LpSpRp(double x, double y, double phi, double sp, double cp, double& t, double& u, double& v) {
  double u1, t1;
  polar(x + sp, y - 1 - cp, u1, t1);
  u1 *= u1;
  if (u1 < 4) return false;
  u = std::sqrt(u1 - 4);
  const double theta = std::atan2(2, u);
  t = mod2pi(t1 + theta);
  v = mod2pi(t - phi);
  return t >= -kZero && v >= -kZero;
}

// 8.3
bool LpRmL(double x, double y, double phi, double sp, double cp, double& t, double& u, double& v) {
  const double xi = x - sp, eta = y - 1 + cp;
  double u1, theta;
  polar(xi, eta, u1, theta);
  if (u1 > 4) return false;
  u = -2 * std::asin(0.25 * u1);
  t = mod2pi(theta + 0.5 * u + kPi);
  v = mod2pi(phi - t + u);
  return t >= -kZero && u <= kZero;
}

// 8.7
bool LpRupLumRm(double x, double y, double phi, double sp, double cp, double& t, double& u, double& v) {
  const double xi = x + sp, eta = y - 1 - cp;
  const double rho = 0.25 * (2 + std::sqrt(xi * xi + eta * eta));
  if (rho > 1) return false;
  u = std::acos(rho);
  tau_omega(u, -u, xi, eta, phi, t, v);
  return t >= -kZero && v <= kZero;
}

// 8.8
bool LpRumLumRp(double x, double y, double phi, double sp, double cp, double& t, double& u, double& v) {
  const double xi = x + sp, eta = y - 1 - cp;
  const double rho = (20 - xi * xi - eta * eta) / 16;
  if (rho < 0 || rho > 1) return false;
  u = -std::acos(rho);
  if (u < -kHalfPi) return false;
  tau_omega(u, u, xi, eta, phi, t, v);
  return t >= -kZero && v >= -kZero;
}

// 8.9
bool LpRmSmLm(double x, double y, double phi, double sp, double cp, double& t, double& u, double& v) {
  const double xi = x - sp, eta = y - 1 + cp;
  double rho, theta;
  polar(xi, eta, rho, theta);
  if (rho < 2) return false;
  const double r = std::sqrt(rho * rho - 4);
  u = 2 - r;
  t = mod2pi(theta + std::atan2(r, -2));
  v = mod2pi(phi - kHalfPi - t);
  return t >= -kZero && u <= kZero && v <= kZero;
}

// 8.10
bool LpRmSmRm(double x, double y, double phi, double sp, double cp, double& t, double& u, double& v) {
  const double xi = x + sp, eta = y - 1 - cp;
  double rho, theta;
  polar(-eta, xi, rho, theta);
  if (rho < 2) return false;
  t = theta;
  u = 2 - rho;
  v = mod2pi(t + kHalfPi - phi);
  return t >= -kZero && u <= kZero && v <= kZero;
}

// 8.11
bool LpRmSLmRp(double x, double y, double phi, double sp, double cp, double& t, double& u, double& v) {
  const double xi = x + sp, eta = y - 1 - cp;
  double rho, theta;
  polar(xi, eta, rho, theta);
  if (rho < 2) return false;
  u = 4 - std::sqrt(rho * rho - 4);
  if (u > kZero) return false;
  t = mod2pi(std::atan2((4 - u) * xi - 2 * eta, -2 * xi + (u - 4) * eta));
  v = mod2pi(t - phi);
  return t >= -kZero && v >= -kZero;
}

/// Keeps the shortest candidate.
struct Best {
  ReedsSheppPath path;
  double length = std::numeric_limits<double>::infinity();
  void offer(int word, double a, double b, double c, double d = 0, double e = 0) {
    const double len = std::abs(a) + std::abs(b) + std::abs(c) + std::abs(d) + std::abs(e);
    if (len >= length) return;
    length = len;
    for (int k = 0; k < 5; ++k) path.types[k] = kWords[word][k];
    path.lengths = {a, b, c, d, e};
  }
};

using Formula = bool (*)(double, double, double, double, double, double&, double&, double&);

/// The goal in the start's frame, in turning radii, with the sine and cosine of its heading
/// (computed once: every formula under every symmetry needs them; sin is odd and cos even, so
/// the symmetries' values are exact).
struct Target {
  double x, y, phi, sp, cp;
};

/// A formula under the four symmetries: as is, time-flipped, reflected, both.
/// `emit(word_index, sign, t, u, v)` records a found path; word+1 is the reflected word.
template <class Emit>
void four_ways(Formula f, const Target& g, int word, Emit&& emit) {
  double t, u, v;
  const double x = g.x, y = g.y, phi = g.phi, sp = g.sp, cp = g.cp;
  if (f(x, y, phi, sp, cp, t, u, v)) emit(word, 1.0, t, u, v);
  if (f(-x, y, -phi, -sp, cp, t, u, v)) emit(word, -1.0, t, u, v);
  if (f(x, -y, -phi, -sp, cp, t, u, v)) emit(word + 1, 1.0, t, u, v);
  if (f(-x, -y, phi, sp, cp, t, u, v)) emit(word + 1, -1.0, t, u, v);
}

/// The goal as seen driving the path backwards (start and goal swapped).
Target reversed(const Target& g) { return {g.x * g.cp + g.y * g.sp, g.x * g.sp - g.y * g.cp, g.phi, g.sp, g.cp}; }

void csc(const Target& g, Best& b) {
  auto plain = [&](int w, double s, double t, double u, double v) { b.offer(w, s * t, s * u, s * v); };
  four_ways(LpSpLp, g, 14, plain);
  four_ways(LpSpRp, g, 12, plain);
}

void ccc(const Target& g, Best& b) {
  four_ways(LpRmL, g, 0, [&](int w, double s, double t, double u, double v) { b.offer(w, s * t, s * u, s * v); });
  const Target back_g = reversed(g);
  four_ways(LpRmL, back_g, 0, [&](int w, double s, double t, double u, double v) { b.offer(w, s * v, s * u, s * t); });
}

void cccc(const Target& g, Best& b) {
  four_ways(LpRupLumRm, g, 2,
            [&](int w, double s, double t, double u, double v) { b.offer(w, s * t, s * u, -s * u, s * v); });
  four_ways(LpRumLumRp, g, 2,
            [&](int w, double s, double t, double u, double v) { b.offer(w, s * t, s * u, s * u, s * v); });
}

void ccsc(const Target& g, Best& b) {
  auto fwd = [&](int w, double s, double t, double u, double v) { b.offer(w, s * t, -s * kHalfPi, s * u, s * v); };
  four_ways(LpRmSmLm, g, 4, fwd);
  four_ways(LpRmSmRm, g, 8, fwd);
  const Target back_g = reversed(g);
  auto back = [&](int w, double s, double t, double u, double v) { b.offer(w, s * v, s * u, -s * kHalfPi, s * t); };
  four_ways(LpRmSmLm, back_g, 6, back);
  four_ways(LpRmSmRm, back_g, 10, back);
}

void ccscc(const Target& g, Best& b) {
  four_ways(LpRmSLmRp, g, 16, [&](int w, double s, double t, double u, double v) {
    b.offer(w, s * t, -s * kHalfPi, s * u, -s * kHalfPi, s * v);
  });
}

}  // namespace

double ReedsSheppPath::length_m() const {
  double s = 0;
  for (double l : lengths) s += std::abs(l);
  return s * radius_m;
}

ReedsSheppPath reeds_shepp_shortest(const Pose2& from, const Pose2& to, double radius_m) {
  const double dx = to.x_m - from.x_m, dz = to.z_m - from.z_m;
  const double c = std::cos(from.heading_rad), s = std::sin(from.heading_rad);
  const double x = (c * dx + s * dz) / radius_m, y = (-s * dx + c * dz) / radius_m;
  const double phi = to.heading_rad - from.heading_rad;
  const Target g{x, y, phi, std::sin(phi), std::cos(phi)};
  Best b;
  csc(g, b);
  ccc(g, b);
  cccc(g, b);
  ccsc(g, b);
  ccscc(g, b);
  b.path.radius_m = radius_m;
  return b.path;
}

double reeds_shepp_distance(const Pose2& from, const Pose2& to, double radius_m) {
  return reeds_shepp_shortest(from, to, radius_m).length_m();
}

namespace {

Pose2 advance(const Pose2& p, Seg type, double l, double radius_m) {
  Pose2 q = p;
  const double th = p.heading_rad;
  switch (type) {
    case Seg::kLeft:
      q.x_m += radius_m * (std::sin(th + l) - std::sin(th));
      q.z_m += radius_m * (std::cos(th) - std::cos(th + l));
      q.heading_rad = th + l;
      break;
    case Seg::kRight:
      q.x_m += radius_m * (std::sin(th) - std::sin(th - l));
      q.z_m += radius_m * (std::cos(th - l) - std::cos(th));
      q.heading_rad = th - l;
      break;
    case Seg::kStraight:
      q.x_m += radius_m * l * std::cos(th);
      q.z_m += radius_m * l * std::sin(th);
      break;
    case Seg::kNone: break;
  }
  return q;
}

}  // namespace

Pose2 reeds_shepp_pose_at(const Pose2& from, const ReedsSheppPath& path, double s_m) {
  Pose2 p = from;
  double left = s_m / path.radius_m;
  for (int k = 0; k < 5 && left > 0; ++k) {
    const double l = path.lengths[k];
    const double take = std::min(left, std::abs(l));
    p = advance(p, path.types[k], l < 0 ? -take : take, path.radius_m);
    left -= take;
  }
  p.heading_rad = wrap_angle(p.heading_rad);
  return p;
}

void reeds_shepp_visit(const Pose2& from, const ReedsSheppPath& path, double step_m,
                       const std::function<bool(const Pose2&, int)>& visit) {
  if (!visit(from, path.lengths[0] < 0 ? -1 : 1)) return;
  Pose2 seg_start = from;
  for (int k = 0; k < 5; ++k) {
    const double l = path.lengths[k];
    if (path.types[k] == Seg::kNone || l == 0) continue;
    const double len_m = std::abs(l) * path.radius_m;
    const int n = std::max(1, static_cast<int>(std::ceil(len_m / step_m)));
    for (int m = 1; m <= n; ++m) {
      Pose2 q = advance(seg_start, path.types[k], l * m / n, path.radius_m);
      q.heading_rad = wrap_angle(q.heading_rad);
      if (!visit(q, l < 0 ? -1 : 1)) return;
    }
    seg_start = advance(seg_start, path.types[k], l, path.radius_m);
  }
}

std::vector<Pose2> reeds_shepp_sample(const Pose2& from, const ReedsSheppPath& path, double step_m,
                                      std::vector<int>* directions) {
  std::vector<Pose2> out;
  if (directions) directions->clear();
  reeds_shepp_visit(from, path, step_m, [&](const Pose2& q, int dir) {
    out.push_back(q);
    if (directions) directions->push_back(dir);
    return true;
  });
  return out;
}

}  // namespace vehsim
