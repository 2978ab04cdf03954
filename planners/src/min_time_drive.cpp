// Minimum-time drive of a point mass within a grip envelope: sequential convex programming over
// the problems of convex_motion.hpp, with the envelope's ellipse as tangent lines and the turning
// circle, both linearised to first order about each step's direction of travel and speed in the
// last round, and the direction held within a wedge of it.
#include "vehsim/planners/min_time_drive.hpp"

#include "convex_motion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vehsim {

namespace {

using namespace convex_motion;

// The drive ends this far inside the goal.
constexpr double kGoalInsetM = 1e-3;
// Below this speed a step has no direction of its own: it keeps the last one (from the release,
// the way the vehicle faces).
constexpr double kMovingMps = 0.1;
// The guess's velocities are averaged over this long.
constexpr double kGuessSmoothingS = 0.4;
// The envelope's use is judged from this speed: below it, the first steps from rest, the
// direction of the velocity is that of centimetres of travel.
constexpr double kJudgedFromMps = 1.0;
// The lateral limit is at least this, so the ellipse has an inside at standstill.
constexpr double kLeastLateralMps2 = 0.1;
// The acceleration cone of the convex problem sits this far outside the envelope, where it never
// binds: the envelope's tangent lines do.
constexpr double kConeSlackShare = 0.05;
// The top speed is asked this much inside, so the result keeps it after rounding.
constexpr double kSpeedInsetShare = 1e-6;

/// Does step k's end velocity v[k + 1] move (in the motion's own units)? Only then has it a
/// direction of its own.
bool moves(const Iterate<2>& x, std::size_t k) { return x.v[k + 1].norm() / std::sqrt(x.theta) > kMovingMps; }

/// The direction of travel of each step k (that of v[k + 1], which the direction wedges hold)
/// and its mean speed, in the motion's own units. Until the motion first moves its direction is
/// `first_dir` (the way the vehicle faces at rest: it cannot turn on the spot); later a step
/// that hardly moves keeps the last direction.
void directions(const Iterate<2>& x, const GroundPoint& first_dir, std::vector<GroundPoint>& dir,
                std::vector<double>& speed) {
  const std::size_t n = x.a.size();
  const double v_scale = 1 / std::sqrt(x.theta);
  dir.assign(n, first_dir);
  speed.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    speed[k] = 0.5 * (x.v[k] + x.v[k + 1]).norm() * v_scale;
    if (moves(x, k))
      dir[k] = (x.v[k + 1] * v_scale).normalized();
    else if (k > 0)
      dir[k] = dir[k - 1];
  }
}

/// A table's value and slope at v: linear between the tabled speeds, flat beyond.
struct Tabled {
  double value, slope;
};
Tabled tabled(const std::vector<double>& speed, const std::vector<double>& value, double v) {
  if (v <= speed.front()) return {value.front(), 0.0};
  if (v >= speed.back()) return {value.back(), 0.0};
  const auto hi = static_cast<std::size_t>(std::upper_bound(speed.begin(), speed.end(), v) - speed.begin());
  const double slope = (value[hi] - value[hi - 1]) / (speed[hi] - speed[hi - 1]);
  return {value[hi - 1] + (v - speed[hi - 1]) * slope, slope};
}

/// The lateral grip alone at speed v (the turning circle is a bound of its own), at least
/// kLeastLateralMps2.
Tabled lateral_grip(const GripEnvelope& grip, double v) {
  const Tabled lat = tabled(grip.speed_mps, grip.lateral_mps2, v);
  return lat.value < kLeastLateralMps2 ? Tabled{kLeastLateralMps2, 0.0} : lat;
}

/// The ellipse's tangent lines at each step: for angles phi across each half, with semi-axes
/// A(s) (drive ahead, braking behind) along the direction t and L(s) across it, at the step's
/// mean speed s,
///   g = cos(phi) L(s) (t . a) + sin(phi) A(s) (n . a) - A(s) L(s) theta <= 0   (-t behind).
/// The limits' change with speed is kept to first order about the last round (speed s0, a0,
/// theta0): s = t . (v[k] + h0 a[k] / 2) / sqrt(theta0) in the solver's variables, and
///   g ~ g(s0 | a, theta) + dg/ds(a0, theta0) (s - s0),
/// so that a round's solution draws no more of the grip than its own speeds give, up to the
/// change of speed squared. Each bound is scaled to the units of an acceleration.
std::vector<std::vector<StepBound<2>>> grip_bounds(const Iterate<2>& x, double h0, const std::vector<GroundPoint>& dir,
                                                   const std::vector<double>& speed, const GripEnvelope& grip,
                                                   int facets) {
  std::vector<std::vector<StepBound<2>>> out(dir.size());
  const double root = std::sqrt(x.theta);
  for (std::size_t k = 0; k < dir.size(); ++k) {
    const GroundPoint t = dir[k], n(-t.y(), t.x());
    const double s0 = speed[k];
    // The direction follows w = v[k + 1] only where it moves (else it is held: directions()).
    const double w0_norm = moves(x, k) ? x.v[k + 1].norm() : 0.0;
    const Tabled lat = lateral_grip(grip, s0);
    for (int half = 0; half < 2; ++half) {
      const Tabled along =
          half == 0 ? tabled(grip.speed_mps, grip.drive_mps2, s0) : tabled(grip.speed_mps, grip.brake_mps2, s0);
      const double side = half == 0 ? 1.0 : -1.0;
      const GroundPoint ahead = side * t;
      // The lines at +-90 deg are the lateral limit itself: the first half adds them.
      const int first = half == 0 ? 0 : 1, last = half == 0 ? facets : facets - 1;
      for (int j = first; j <= last; ++j) {
        const double phi = -M_PI / 2 + M_PI * j / facets, c = std::cos(phi), sn = std::sin(phi);
        const GroundPoint m = c * lat.value * ahead + sn * along.value * n;
        const double dg_ds = c * lat.slope * ahead.dot(x.a[k]) + sn * along.slope * n.dot(x.a[k]) -
                             (along.slope * lat.value + along.value * lat.slope) * x.theta;
        // The direction's change with w = v[k + 1] (dt/dw = n n^T / |w|, dn/dw = -t n^T / |w|).
        const GroundPoint d_w =
            w0_norm > 0 ? GroundPoint((c * lat.value * side * n.dot(x.a[k]) - sn * along.value * side * t.dot(x.a[k])) /
                                      w0_norm * n)
                        : GroundPoint(0, 0);
        const double scale = 1 / m.norm();
        StepBound<2> b;
        b.m_a = (m + dg_ds * 0.5 * h0 / root * t + h0 * d_w) * scale;
        b.m_v = (dg_ds / root * t + d_w) * scale;
        b.m_theta = -along.value * lat.value * scale;
        b.c = (dg_ds * s0 + d_w.dot(x.v[k + 1])) * scale;
        out[k].push_back(b);
      }
    }
  }
  return out;
}

/// The turning circle at each moving step: the lateral acceleration across the step's direction
/// of travel, that of w = v[k + 1] = v[k] + h0 a[k], no more than |w|^2 / R. To first order
/// about the last round (a0, w0 = |w0| t0, n0 across), with |w|^2 taken as w0 . w (exact at w0,
/// never forcing a least speed; theta cancels, as both sides scale alike):
///   +-(n0 . a - (t0 . a0) (n0 . w) / |w0|) - w0 . w / R <= 0.
/// A step the last round turned tighter than that may turn no tighter than it did (so the
/// problem stays feasible; the turn then tightens no further).
std::vector<std::vector<StepBound<2>>> turn_bounds(const Iterate<2>& x, double h0, double radius_m) {
  std::vector<std::vector<StepBound<2>>> out(x.a.size());
  if (radius_m <= 0) return out;
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (!moves(x, k)) continue;
    const GroundPoint w0 = x.v[k + 1];
    const double speed = w0.norm();
    const GroundPoint t = w0 / speed, n(-t.y(), t.x());
    for (double side : {1.0, -1.0}) {
      const GroundPoint d_w = -side * t.dot(x.a[k]) / speed * n - w0 / radius_m;
      const double now = side * n.dot(x.a[k]) - w0.squaredNorm() / radius_m;
      out[k].push_back({side * n + h0 * d_w, d_w, 0.0, std::max(0.0, now)});
    }
  }
  return out;
}

/// The grip's and the turning circle's bounds of each step.
std::vector<std::vector<StepBound<2>>> joint_bounds(const Iterate<2>& x, double h0, const std::vector<GroundPoint>& dir,
                                                    const std::vector<double>& speed, const GripEnvelope& grip,
                                                    const MinTimeDriveParams& prm) {
  std::vector<std::vector<StepBound<2>>> out = grip_bounds(x, h0, dir, speed, grip, prm.ellipse_facets);
  const std::vector<std::vector<StepBound<2>>> turn = turn_bounds(x, h0, grip.min_turn_radius_m);
  for (std::size_t k = 0; k < out.size(); ++k) out[k].insert(out[k].end(), turn[k].begin(), turn[k].end());
  return out;
}

/// Each step's velocity v[k + 1] within +-`wedge_rad` of its direction in the last round.
std::vector<std::vector<VelocityBound<2>>> direction_wedges(const std::vector<GroundPoint>& dir, double wedge_rad) {
  std::vector<std::vector<VelocityBound<2>>> out(dir.size());
  const double tan_w = std::tan(wedge_rad);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const GroundPoint t = dir[k], n(-t.y(), t.x());
    for (double side : {1.0, -1.0}) {
      const GroundPoint m = side * n - tan_w * t;
      out[k].push_back({m.normalized()});
    }
  }
  return out;
}

/// The direction of the first step of `m` that moves ((0, 1) if none does).
GroundPoint first_direction(const PointMassMotion& m) {
  for (const GroundPoint& v : m.v_mps)
    if (v.norm() > kMovingMps) return v.normalized();
  return {0, 1};
}

/// The largest use() of any step from kJudgedFromMps, at the speed it has.
double worst_use(const PointMassMotion& f, const GripEnvelope& grip) {
  double worst = 0;
  for (long k = 0; k < f.steps(); ++k)
    if (f.v_mps[k].norm() >= kJudgedFromMps)
      worst = std::max(worst, grip.use(0.5 * (f.v_mps[k] + f.v_mps[k + 1]), f.a_mps2[k]));
  return worst;
}

/// The guess as a motion at rest at its start, its velocities averaged over kGuessSmoothingS
/// (the accelerations of the route, not of its sampling), in the fewest steps of at most
/// max_step_s.
PointMassMotion first_motion(const PointMassMotion& guess, double max_step_s) {
  PointMassMotion g = guess;
  const long n = guess.steps();
  const long half = std::max(0L, std::lround(0.5 * kGuessSmoothingS / guess.step_s));
  for (long k = 1; k <= n; ++k) {
    GroundPoint sum(0, 0);
    long count = 0;
    for (long j = std::max(1L, k - half); j <= std::min(n, k + half); ++j) sum += guess.v_mps[j], ++count;
    g.v_mps[k] = sum / static_cast<double>(count);
  }
  g.v_mps.front() = GroundPoint::Zero();
  const double total_s = guess.duration_s();
  const long steps = std::max(2L, static_cast<long>(std::ceil(total_s / max_step_s - 1e-9)));
  return resampled(g, steps);
}

/// What a chord between steps may sag toward a wall corner at the walls' radius, at top speed.
double chord_sag_m(double step_s, const GripEnvelope& grip, double radius_m) {
  const double half_chord = 0.5 * grip.max_speed_mps * step_s;
  if (half_chord >= radius_m) return radius_m;
  return radius_m - std::sqrt(radius_m * radius_m - half_chord * half_chord);
}

}  // namespace

double GripEnvelope::drive_at(double v) const { return tabled(speed_mps, drive_mps2, v).value; }
double GripEnvelope::brake_at(double v) const { return tabled(speed_mps, brake_mps2, v).value; }
double GripEnvelope::lateral_at(double v) const {
  const double grip = tabled(speed_mps, lateral_mps2, v).value;
  return min_turn_radius_m > 0 ? std::min(grip, v * v / min_turn_radius_m) : grip;
}

double GripEnvelope::use(const GroundPoint& v, const GroundPoint& a) const {
  const double s = v.norm();
  if (s < kMovingMps) return 0;  // a standstill has no direction: the release's first step
  const GroundPoint t = v / s;
  const double along = t.dot(a), across = std::abs(t.x() * a.y() - t.y() * a.x());
  const double along_limit = along >= 0 ? drive_at(s) : brake_at(s);
  const double grip = lateral_grip(*this, s).value;
  const double ellipse = std::hypot(along / along_limit, across / grip);
  return min_turn_radius_m > 0 ? std::max(ellipse, across * min_turn_radius_m / (s * s)) : ellipse;
}

void GripEnvelope::validate() const {
  const std::size_t n = speed_mps.size();
  if (n == 0 || drive_mps2.size() != n || brake_mps2.size() != n || lateral_mps2.size() != n)
    throw std::invalid_argument("grip envelope: the speed, drive, brake and lateral tables need one common length");
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && !(speed_mps[i] > speed_mps[i - 1])) throw std::invalid_argument("grip envelope: speeds must ascend");
    if (!(drive_mps2[i] > 0 && brake_mps2[i] > 0 && lateral_mps2[i] > 0))
      throw std::invalid_argument("grip envelope: every drive, brake and lateral limit must be positive");
  }
  if (!(max_speed_mps > 0) || !(min_turn_radius_m >= 0))
    throw std::invalid_argument("grip envelope: the top speed must be positive and the turning radius not negative");
}

MinTimeDrive minimum_time_drive(const PointMassMotion& guess, const WallClearance& walls, const GoalDisc& goal,
                                const GripEnvelope& grip, const MinTimeDriveParams& prm) {
  grip.validate();
  if (guess.steps() < 2) throw std::invalid_argument("minimum_time_drive: the guess needs two steps or more");
  double amax = 0;
  for (std::size_t i = 0; i < grip.speed_mps.size(); ++i)
    amax = std::max({amax, grip.drive_mps2[i], grip.brake_mps2[i], grip.lateral_mps2[i]});
  amax *= 1 + kConeSlackShare;
  const double vmax = grip.max_speed_mps * (1 - kSpeedInsetShare);
  const PointMassMotion start = first_motion(guess, prm.max_step_s);
  const double h0 = start.step_s;
  const double sag_m = chord_sag_m(h0, grip, walls.radius_m());
  Iterate<2> x = iterate_of<2>(start, h0, amax, vmax);
  const GroundPoint first_dir = first_direction(start);
  MinTimeDrive out;
  double last_theta = x.theta;
  for (int round = 0; round < prm.rounds; ++round) {
    std::vector<GroundPoint> dir;
    std::vector<double> speed;
    directions(x, first_dir, dir, speed);
    const ConvexFlight<2> problem(h0, amax, vmax, goal.centre_m, goal.radius_m - kGoalInsetM,
                                  corridor<2>(x.p, walls, nullptr, prm.wall_search_m, sag_m),
                                  direction_wedges(dir, prm.wedge_rad), joint_bounds(x, h0, dir, speed, grip, prm));
    Iterate<2> next = x;
    // A round whose solve fails, or whose motion cuts a wall between its corridor's half-planes,
    // stops the rounds at the last round before it (its corridor would be drawn about a motion
    // through the wall).
    if (!problem.solve(next) || !clear_between_steps(flight_of(next, h0), walls)) break;
    ++out.rounds;
    x = std::move(next);
    if (std::abs(x.theta - last_theta) <= prm.settled_share * last_theta) {
      out.converged = true;
      break;
    }
    last_theta = x.theta;
  }
  out.motion = flight_of(x, h0);
  out.time_s = out.motion.duration_s();
  out.worst_use = worst_use(out.motion, grip);
  out.clear = clear_between_steps(out.motion, walls);
  return out;
}

}  // namespace vehsim
