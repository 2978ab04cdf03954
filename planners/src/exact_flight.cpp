// Minimum-time flight of the course's drone model: sequential convex programming, each convex
// problem solved by a primal-dual interior-point method whose Newton steps are Riccati
// recursions over the steps.
//
// The convex problem, for N steps of a base step h0 and a time scale theta = (h / h0)^2: the
// flight at step h has velocities v / sqrt(theta) and accelerations a / theta, where a[k], v[k],
// p[k] follow the model's update at h0 from the release. Then
//   minimise theta  subject to  |a[k]| <= A theta,  |v[k]|^2 <= V^2 theta,
//   n . p[k] >= c  for each half-plane of step k's corridor,  |p[N] - goal| <= R,
// every constraint convex (the first a second-order cone), so minimising theta minimises the time
// N h. A solution with theta <= 1 is itself a flight at h0 within the limits.
#include "vehsim/planners/exact_flight.hpp"

#include "vehsim/core/rules.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace vehsim {

namespace {

using Vec2 = Eigen::Vector2d;
using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;
using Mat25 = Eigen::Matrix<double, 2, 5>;

// Limits are asked this much inside the model's, so the model's clips never act on the answer.
constexpr double kLimitInsetShare = 1e-6;
// Half-planes are this much beyond the walls' radius: a chord between two steps 0.3 m apart that
// each keep the radius from a wall corner sags at most 0.3^2 / (8 * 2.7) = 4 mm toward it.
constexpr double kChordSagM = 0.005;
// The flight ends this far inside the goal disc.
constexpr double kGoalInsetM = 1e-3;

struct HalfPlane {
  Vec2 n;    ///< unit normal, away from the wall
  double c;  ///< n . p >= c
};

/// A flight in the solver's variables: accelerations and time scale at the base step; the
/// states follow from them.
struct Iterate {
  double theta = 1;
  std::vector<Vec2> a, v, p;  // a: N, v and p: N + 1
};

/// The model's update at step h from v[0], p[0].
void integrate(Iterate& x, double h) {
  for (std::size_t k = 0; k < x.a.size(); ++k) {
    x.v[k + 1] = x.v[k] + h * x.a[k];
    x.p[k + 1] = x.p[k] + h * x.v[k + 1];
  }
}

/// One convex problem: N steps at base step h0 along fixed corridors, solved by a primal-dual
/// interior-point method (Mehrotra's predictor-corrector) with slacks w and multipliers lambda,
/// g(x) + w = 0, w, lambda > 0. Each Newton system is a linear-quadratic control problem over
/// the steps, state z = (v, p, theta), control a, solved by a Riccati recursion in O(N).
/// Constraints are scaled to be dimensionless: (|a|^2 / theta - A^2 theta) / A^2,
/// (|v|^2 - V^2 theta) / V^2, c - n . p (metres), (|p - goal|^2 - R^2) / R^2.
class ConvexFlight {
 public:
  ConvexFlight(double h0, double max_accel, double max_speed, GoalDisc goal, std::vector<std::vector<HalfPlane>> planes)
      : h_(h0), a2_(max_accel * max_accel), v2_(max_speed * max_speed), goal_(goal), planes_(std::move(planes)) {
    const std::size_t n = planes_.size();
    row_.resize(n + 1);
    std::size_t r = 0;
    for (std::size_t k = 0; k < n; ++k) row_[k] = r, r += 2 + planes_[k].size();
    row_[n] = r;
    m_ = r + 1;
    A_.setIdentity();
    A_.block<2, 2>(2, 0) = h0 * Eigen::Matrix2d::Identity();
    B_.setZero();
    B_.block<2, 2>(0, 0) = h0 * Eigen::Matrix2d::Identity();
    B_.block<2, 2>(2, 0) = h0 * h0 * Eigen::Matrix2d::Identity();
  }

  /// Interior-point iterations from x (which need not be feasible); true when they converged.
  bool solve(Iterate& x) const {
    std::vector<double> g(m_), w(m_), lam(m_);
    constraints(x, g);
    for (std::size_t i = 0; i < m_; ++i) {
      w[i] = std::max(-g[i], kFirstSlack);
      lam[i] = kFirstComplementarity / w[i];
    }
    Direction aff, cor;
    std::vector<double> target(m_);
    for (int it = 0; it < kMaxIterations; ++it) {
      double mu = 0, infeasible = 0;
      for (std::size_t i = 0; i < m_; ++i) mu += lam[i] * w[i], infeasible = std::max(infeasible, g[i]);
      mu /= static_cast<double>(m_);
      if (mu < kComplementarityStop && infeasible < kInfeasibilityStop) return true;
      const Factor fac = factor(x, g, w, lam);
      // Predictor: the affine step.
      std::fill(target.begin(), target.end(), 0.0);
      direction(x, g, w, lam, target, fac, aff);
      const double a_aff = step_length(x, w, lam, aff);
      double mu_aff = 0;
      for (std::size_t i = 0; i < m_; ++i) mu_aff += (w[i] + a_aff * aff.dw[i]) * (lam[i] + a_aff * aff.dlam[i]);
      mu_aff /= static_cast<double>(m_);
      const double sigma = std::pow(mu_aff / mu, 3);
      // Corrector: centring toward sigma mu, with the predictor's second-order term.
      for (std::size_t i = 0; i < m_; ++i) target[i] = sigma * mu - aff.dw[i] * aff.dlam[i];
      direction(x, g, w, lam, target, fac, cor);
      const double alpha = step_length(x, w, lam, cor);
      x.theta += alpha * cor.dtheta;
      for (std::size_t k = 0; k < x.a.size(); ++k) x.a[k] += alpha * cor.da[k];
      integrate(x, h_);
      for (std::size_t i = 0; i < m_; ++i) w[i] += alpha * cor.dw[i], lam[i] += alpha * cor.dlam[i];
      constraints(x, g);
    }
    return false;
  }

 private:
  static constexpr double kFirstSlack = 1e-2;
  static constexpr double kFirstComplementarity = 1e-4;
  // Converged: complementarity and the largest constraint violation (dimensionless; metres for
  // the walls) this small. The limits are then met exactly by raising theta (see tightened()),
  // and the walls' violation is far inside the chord's allowance.
  static constexpr double kComplementarityStop = 1e-12;
  static constexpr double kInfeasibilityStop = 1e-6;
  static constexpr double kToBoundary = 0.99;
  static constexpr int kMaxIterations = 100;

  struct Direction {
    double dtheta = 0;
    std::vector<Vec2> da;
    std::vector<double> dw, dlam;
  };
  /// The Riccati recursion's matrices, shared by the predictor's and the corrector's solves.
  struct Factor {
    std::vector<Eigen::Matrix2d> quu_inv;
    std::vector<Mat25> quz, K;
    double p0_theta = 0;  // the first state's curvature in theta
  };

  /// A constraint's value, gradient and curvature in its step's local variables: for kAccel
  /// (a, theta) in the first three entries, otherwise z = (v, p, theta).
  struct Local {
    double g;
    Vec5 grad;
    Mat5 hess;  // zero for the linear ones
  };

  Local accel(const Iterate& x, std::size_t k) const {
    const Vec2& a = x.a[k];
    const double th = x.theta;
    Local c{(a.squaredNorm() / th - a2_ * th) / a2_, Vec5::Zero(), Mat5::Zero()};
    c.grad.segment<2>(0) = 2 * a / (th * a2_);
    c.grad(2) = (-a.squaredNorm() / (th * th) - a2_) / a2_;
    c.hess.block<2, 2>(0, 0) = 2 / (th * a2_) * Eigen::Matrix2d::Identity();
    c.hess.block<2, 1>(0, 2) = -2 * a / (th * th * a2_);
    c.hess.block<1, 2>(2, 0) = c.hess.block<2, 1>(0, 2).transpose();
    c.hess(2, 2) = 2 * a.squaredNorm() / (th * th * th * a2_);
    return c;
  }
  Local speed(const Iterate& x, std::size_t k) const {
    const Vec2& v = x.v[k];
    Local c{(v.squaredNorm() - v2_ * x.theta) / v2_, Vec5::Zero(), Mat5::Zero()};
    c.grad.segment<2>(0) = 2 * v / v2_;
    c.grad(4) = -1;
    c.hess.block<2, 2>(0, 0) = 2 / v2_ * Eigen::Matrix2d::Identity();
    return c;
  }
  Local plane(const Iterate& x, std::size_t k, const HalfPlane& hp) const {
    Local c{hp.c - hp.n.dot(x.p[k]), Vec5::Zero(), Mat5::Zero()};
    c.grad.segment<2>(2) = -hp.n;
    return c;
  }
  Local goal(const Iterate& x) const {
    const double r2 = goal_.radius_m * goal_.radius_m;
    const Vec2 d = x.p.back() - goal_.centre_m;
    Local c{(d.squaredNorm() - r2) / r2, Vec5::Zero(), Mat5::Zero()};
    c.grad.segment<2>(2) = 2 * d / r2;
    c.hess.block<2, 2>(2, 2) = 2 / r2 * Eigen::Matrix2d::Identity();
    return c;
  }

  /// Calls each(row, local, kind-is-accel) for every constraint of step k (k = 0 .. N-1: the
  /// acceleration a[k], then the state z[k + 1]) and, last, the goal.
  template <class Each>
  void for_each_constraint(const Iterate& x, Each&& each) const {
    for (std::size_t k = 0; k < planes_.size(); ++k) {
      std::size_t r = row_[k];
      each(k, r++, accel(x, k), true);
      each(k, r++, speed(x, k + 1), false);
      for (const HalfPlane& hp : planes_[k]) each(k, r++, plane(x, k + 1, hp), false);
    }
    each(planes_.size() - 1, m_ - 1, goal(x), false);
  }

  void constraints(const Iterate& x, std::vector<double>& g) const {
    for_each_constraint(x, [&](std::size_t, std::size_t r, const Local& c, bool) { g[r] = c.g; });
  }

  /// The Newton system's curvature per step and its Riccati factorisation.
  Factor factor(const Iterate& x, const std::vector<double>&, const std::vector<double>& w,
                const std::vector<double>& lam) const {
    const std::size_t n = planes_.size();
    std::vector<Eigen::Matrix3d> L(n, Eigen::Matrix3d::Zero());  // (a, theta) of step k
    std::vector<Mat5> M(n + 1, Mat5::Zero());                    // z[k]
    for_each_constraint(x, [&](std::size_t k, std::size_t r, const Local& c, bool is_accel) {
      const double q = lam[r] / w[r];
      if (is_accel) {
        const Eigen::Vector3d gr = c.grad.head<3>();
        L[k] += lam[r] * c.hess.topLeftCorner<3, 3>() + q * gr * gr.transpose();
      } else {
        M[k + 1] += lam[r] * c.hess + q * c.grad * c.grad.transpose();
      }
    });
    Factor f;
    f.quu_inv.resize(n);
    f.quz.resize(n);
    f.K.resize(n);
    Mat5 P = M[n];
    for (std::size_t k = n; k-- > 0;) {
      const Eigen::Matrix2d quu = L[k].topLeftCorner<2, 2>() + B_.transpose() * P * B_;
      Mat25 quz = B_.transpose() * P * A_;
      quz.col(4) += L[k].block<2, 1>(0, 2);
      Mat5 qzz = A_.transpose() * P * A_ + M[k];
      qzz(4, 4) += L[k](2, 2);
      f.quu_inv[k] = quu.inverse();
      f.quz[k] = quz;
      f.K[k] = -f.quu_inv[k] * quz;
      P = qzz + quz.transpose() * f.K[k];
      P = 0.5 * (P + P.transpose()).eval();
    }
    f.p0_theta = P(4, 4);
    return f;
  }

  /// The Newton direction for complementarity targets `target` (the predictor: all zero).
  void direction(const Iterate& x, const std::vector<double>& g, const std::vector<double>& w,
                 const std::vector<double>& lam, const std::vector<double>& target, const Factor& f,
                 Direction& d) const {
    const std::size_t n = planes_.size();
    // Gradient: the objective's (theta) plus each constraint's weighted by
    // lambda + (lambda g + target) / w.
    std::vector<Eigen::Vector3d> ga(n, Eigen::Vector3d::Zero());
    std::vector<Vec5> gz(n + 1, Vec5::Zero());
    for_each_constraint(x, [&](std::size_t k, std::size_t r, const Local& c, bool is_accel) {
      const double weight = lam[r] + (lam[r] * g[r] + target[r]) / w[r];
      if (is_accel)
        ga[k] += weight * c.grad.head<3>();
      else
        gz[k + 1] += weight * c.grad;
    });
    Vec5 s = gz[n];
    std::vector<Vec2> kappa(n);
    for (std::size_t k = n; k-- > 0;) {
      const Vec2 qu = ga[k].head<2>() + B_.transpose() * s;
      Vec5 qz = A_.transpose() * s + gz[k];
      qz(4) += ga[k](2);
      kappa[k] = -f.quu_inv[k] * qu;
      s = qz + f.quz[k].transpose() * kappa[k];
    }
    d.dtheta = -(s(4) + 1.0) / f.p0_theta;
    d.da.resize(n);
    std::vector<Vec5> dz(n + 1);
    dz[0] = Vec5::Zero();
    dz[0](4) = d.dtheta;
    for (std::size_t k = 0; k < n; ++k) {
      d.da[k] = f.K[k] * dz[k] + kappa[k];
      dz[k + 1] = A_ * dz[k] + B_ * d.da[k];
    }
    d.dw.resize(m_);
    d.dlam.resize(m_);
    for_each_constraint(x, [&](std::size_t k, std::size_t r, const Local& c, bool is_accel) {
      const double dg = is_accel ? c.grad.head<2>().dot(d.da[k]) + c.grad(2) * d.dtheta : c.grad.dot(dz[k + 1]);
      d.dw[r] = -(g[r] + w[r]) - dg;
      d.dlam[r] = (target[r] + lam[r] * g[r] + lam[r] * dg) / w[r];
    });
  }

  /// The longest step (at most 1) that keeps slacks, multipliers and theta inside, scaled back
  /// from the boundary.
  double step_length(const Iterate& x, const std::vector<double>& w, const std::vector<double>& lam,
                     const Direction& d) const {
    double alpha = 1;
    for (std::size_t i = 0; i < m_; ++i) {
      if (d.dw[i] < 0) alpha = std::min(alpha, -kToBoundary * w[i] / d.dw[i]);
      if (d.dlam[i] < 0) alpha = std::min(alpha, -kToBoundary * lam[i] / d.dlam[i]);
    }
    if (d.dtheta < 0) alpha = std::min(alpha, -0.5 * x.theta / d.dtheta);
    return alpha;
  }

  double h_, a2_, v2_;
  GoalDisc goal_;
  std::vector<std::vector<HalfPlane>> planes_;  // step k's state z[k + 1] at [k]
  std::vector<std::size_t> row_;                // first constraint of step k
  std::size_t m_ = 0;
  Mat5 A_;
  Eigen::Matrix<double, 5, 2> B_;
};

/// Closest point of box b to p.
Vec2 closest_in_box(const Vec2& p, const Box2& b) { return p.cwiseMax(b.min_m).cwiseMin(b.max_m); }

/// Half-planes tangent to every wall near each position (and to the map's edges), at the walls'
/// radius plus the chord's sag. A position may start on the wrong side: the solver needs no
/// feasible start.
std::vector<std::vector<HalfPlane>> corridor(const std::vector<Vec2>& p_m, const WallClearance& walls,
                                             double search_m) {
  const double r = walls.radius_m() + kChordSagM;
  const Box2& map = walls.bounds();
  std::vector<std::vector<HalfPlane>> planes(p_m.size() - 1);
  auto add = [&](std::size_t k, const Vec2& n, double at_wall) { planes[k - 1].push_back({n, at_wall + r}); };
  for (std::size_t k = 1; k < p_m.size(); ++k) {
    const Vec2& p = p_m[k];
    const Vec2 pad(search_m, search_m);
    walls.for_each_wall_near(Box2{p - pad, p + pad}, [&](const Box2& b) {
      const Vec2 q = closest_in_box(p, b);
      const double d = (p - q).norm();
      if (d > 1e-9 && d <= r + search_m) add(k, (p - q) / d, ((p - q) / d).dot(q));
    });
    for (int i = 0; i < 2; ++i) {
      const Vec2 e = Vec2::Unit(i);
      if (p[i] - map.min_m[i] <= r + search_m) add(k, e, map.min_m[i]);
      if (map.max_m[i] - p[i] <= r + search_m) add(k, -e, -map.max_m[i]);
    }
  }
  return planes;
}

/// x with theta raised just enough that every acceleration and speed is within the limits.
Iterate tightened(Iterate x, double amax, double vmax) {
  for (std::size_t k = 0; k < x.a.size(); ++k) {
    x.theta = std::max(x.theta, x.a[k].norm() / amax);
    x.theta = std::max(x.theta, x.v[k + 1].squaredNorm() / (vmax * vmax));
  }
  return x;
}

/// `f` in the solver's variables at base step h0, its time scale raised where needed so that it
/// is within the limits.
Iterate iterate_of(const DroneFlight& f, double h0, double amax, double vmax) {
  Iterate x;
  x.theta = (f.step_s / h0) * (f.step_s / h0);
  x.a.resize(f.a_mps2.size());
  x.v.resize(f.p_m.size());
  x.p = f.p_m;
  x.v[0] = f.v_mps[0];
  for (std::size_t k = 0; k < x.a.size(); ++k) x.a[k] = f.a_mps2[k] * x.theta;
  integrate(x, h0);
  return tightened(std::move(x), amax, vmax);
}

/// The flight the iterate stands for at step h0 sqrt(theta).
DroneFlight flight_of(const Iterate& x, double h0) {
  DroneFlight f;
  f.step_s = h0 * std::sqrt(x.theta);
  f.p_m = x.p;
  f.a_mps2.resize(x.a.size());
  f.v_mps.resize(x.v.size());
  for (std::size_t k = 0; k < x.a.size(); ++k) f.a_mps2[k] = x.a[k] / x.theta;
  for (std::size_t k = 0; k < x.v.size(); ++k) f.v_mps[k] = x.v[k] / std::sqrt(x.theta);
  return f;
}

/// `f` flown in `steps` steps of equal length and the same total time: the velocity at each new
/// step is `f`'s, interpolated linearly in time (so within its speed and, step to step, its
/// acceleration limits: both norms are convex), and positions follow by the model's update.
DroneFlight resampled(const DroneFlight& f, long steps) {
  const double total_s = f.step_s * static_cast<double>(f.steps());
  DroneFlight out;
  out.step_s = total_s / static_cast<double>(steps);
  out.p_m = {f.p_m.front()};
  out.v_mps = {f.v_mps.front()};
  for (long j = 1; j <= steps; ++j) {
    const double u = std::min(static_cast<double>(j) * out.step_s / f.step_s, static_cast<double>(f.steps()));
    const long k = std::min(static_cast<long>(u), f.steps() - 1);
    const double w = u - static_cast<double>(k);
    out.v_mps.push_back((1 - w) * f.v_mps[k] + w * f.v_mps[k + 1]);
    out.a_mps2.push_back((out.v_mps[j] - out.v_mps[j - 1]) / out.step_s);
    out.p_m.push_back(out.p_m.back() + out.step_s * out.v_mps.back());
  }
  return out;
}

/// Does `f`, at step h0, keep the limits and the walls' radius, and end inside the goal?
bool feasible(const DroneFlight& f, const WallClearance& walls, const GoalDisc& goal, const ExactFlightParams& prm) {
  for (long k = 0; k < f.steps(); ++k) {
    if (f.a_mps2[k].norm() > prm.max_accel_mps2 || f.v_mps[k + 1].norm() > prm.max_speed_mps) return false;
    if (!walls.segment_free(f.p_m[k], f.p_m[k + 1])) return false;
  }
  return goal.contains(f.p_m.back());
}

}  // namespace

TimedTrajectory DroneFlight::trajectory() const {
  std::vector<TrajectorySample> knots(p_m.size());
  // The race's clock, rules::time_after, rounds k / 50 as it does; at its step these are its times.
  const double scale = step_s / rules::kStepS;
  for (std::size_t k = 0; k < p_m.size(); ++k) {
    knots[k].t_s = rules::time_after(static_cast<long>(k)) * scale;
    knots[k].p_m = p_m[k];
    knots[k].v_mps = v_mps[k];
    if (k < a_mps2.size()) knots[k].a_mps2 = a_mps2[k];
  }
  return TimedTrajectory(std::move(knots));
}

DroneFlight minimum_time_flight(const DroneFlight& guess, const WallClearance& walls, const GoalDisc& goal,
                                const ExactFlightParams& prm) {
  if (guess.steps() < 2 || (guess.p_m.back() - goal.centre_m).norm() >= goal.radius_m) return guess;
  const double h0 = guess.step_s;
  const double amax = prm.max_accel_mps2 * (1 - kLimitInsetShare);
  const double vmax = prm.max_speed_mps * (1 - kLimitInsetShare);
  const GoalDisc inset_goal{goal.centre_m, goal.radius_m - kGoalInsetM};
  DroneFlight best = guess, current = guess;
  for (int round = 0; round < prm.rounds; ++round) {
    Iterate x = iterate_of(current, h0, amax, vmax);
    const ConvexFlight problem(h0, amax, vmax, inset_goal, corridor(x.p, walls, prm.wall_search_m));
    if (!problem.solve(x)) break;
    x = tightened(std::move(x), amax, vmax);
    current = flight_of(x, h0);
    // At theta <= 1 the iterate is a flight at h0 itself, within the limits.
    if (x.theta <= 1) {
      DroneFlight at_h0 = flight_of(Iterate{1, x.a, x.v, x.p}, h0);
      if (at_h0.steps() < best.steps() && feasible(at_h0, walls, goal, prm)) best = std::move(at_h0);
    }
    // The next round: the fewest steps of h0 that this flight's time allows.
    const long steps = static_cast<long>(std::ceil(static_cast<double>(current.steps()) * std::sqrt(x.theta) - 1e-9));
    if (steps == current.steps() && x.theta <= 1) break;
    current = resampled(current, std::max(steps, 2L));
  }
  return best;
}

}  // namespace vehsim
