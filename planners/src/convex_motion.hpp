// The convex problems behind the minimum-time motions of a point mass (the drone's flight, the
// car's reference drive): a time scale theta = (h / h0)^2 over N steps of a base step h0, the
// model's semi-implicit update, and a primal-dual interior-point method whose Newton systems are
// Riccati recursions over the steps. Internal to vehsim_planners.
//
// The convex problem, for N steps of a base step h0: the motion at step h has velocities
// v / sqrt(theta) and accelerations a / theta, where a[k], v[k], p[k] follow the model's update
// at h0 from the release. Then
//   minimise theta  subject to  |a[k]| <= A theta,  |v[k]|^2 <= V^2 theta,
//   m . v[k] <= 0  for each velocity wedge of step k (a trust region on its direction),
//   m_a . a[k] + m_v . v[k] + m_theta theta <= c  for each bound joining them (a grip envelope),
//   n . p[k] >= c  for each half-space of step k's corridor,  |p[N] - goal| <= R,
// every constraint convex (the first a second-order cone), so minimising theta minimises the time
// N h. On the ground plane p is (x, z); in 3D it is (x, y, z), the walls' half-spaces vertical,
// the ground's horizontal.
#pragma once

#include "vehsim/planners/exact_flight.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vehsim::convex_motion {

// In 3D each round keeps every step's ground position within this of the last round's (a box),
// and above the floor anywhere in that box.
constexpr double kGroundTrustM = 1.0;

/// The solver's vectors: (x, z) on the ground plane, (x, y, z) in 3D.
template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

/// The ground-plane part of a solver vector.
template <int D>
GroundPoint ground_of(const Vec<D>& p) {
  if constexpr (D == 2)
    return p;
  else
    return {p[0], p[2]};
}

/// A solver vector from a flight's ground-plane vector and, in 3D, its vertical part.
template <int D>
Vec<D> vec_of(const GroundPoint& g, double y) {
  if constexpr (D == 2)
    return g;
  else
    return {g.x(), y, g.y()};
}

template <int D>
struct HalfSpace {
  Vec<D> n;  ///< unit normal, into the free side
  double c;  ///< n . p >= c
};

/// A bound joining a step's acceleration, the velocity it starts from and the time scale,
/// linear in all three: m_a . a[k] + m_v . v[k] + m_theta theta <= c (the solver's variables;
/// c in their units).
template <int D>
struct StepBound {
  Vec<D> m_a, m_v;
  double m_theta = 0;
  double c = 0;
};

/// A bound on the direction of a step's velocity (a trust region: it keeps within a wedge about
/// the last round's direction): m . v <= 0, m a unit vector.
template <int D>
struct VelocityBound {
  Vec<D> m;
};

/// A flight in the solver's variables: accelerations and time scale at the base step; the
/// states follow from them.
template <int D>
struct Iterate {
  double theta = 1;
  std::vector<Vec<D>> a, v, p;  // a: N, v and p: N + 1
};

/// The model's update at step h from v[0], p[0].
template <int D>
void integrate(Iterate<D>& x, double h) {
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
/// (|v|^2 - V^2 theta) / V^2, m . v / V,
/// (m_a . a + m_v . v + m_theta theta - c) / A,
/// c - n . p (metres),
/// (|p - goal|^2 - R^2) / R^2.
template <int D>
class ConvexFlight {
  static constexpr int S = 2 * D + 1;  // state size
  static constexpr int T = 2 * D;      // index of theta in the state
  using VecD = Vec<D>;
  using VecS = Eigen::Matrix<double, S, 1>;
  using MatS = Eigen::Matrix<double, S, S>;
  using MatDS = Eigen::Matrix<double, D, S>;
  using MatD = Eigen::Matrix<double, D, D>;
  using VecU = Eigen::Matrix<double, D + 1, 1>;  // (a, theta)
  using MatU = Eigen::Matrix<double, D + 1, D + 1>;

 public:
  ConvexFlight(double h0, double max_accel, double max_speed, VecD goal, double goal_radius_m,
               std::vector<std::vector<HalfSpace<D>>> planes, std::vector<std::vector<VelocityBound<D>>> wedge = {},
               std::vector<std::vector<StepBound<D>>> joint = {})
      : h_(h0),
        a2_(max_accel * max_accel),
        v2_(max_speed * max_speed),
        goal_(goal),
        r2_(goal_radius_m * goal_radius_m),
        planes_(std::move(planes)),
        wedge_(std::move(wedge)),
        joint_(std::move(joint)) {
    const std::size_t n = planes_.size();
    wedge_.resize(n);
    joint_.resize(n);
    row_.resize(n + 1);
    std::size_t r = 0;
    for (std::size_t k = 0; k < n; ++k) {
      row_[k] = r, r += 2 + planes_[k].size() + wedge_[k].size() + joint_[k].size();
      joints_ = joints_ || !joint_[k].empty();
    }
    row_[n] = r;
    m_ = r + 1;
  }

  /// At most `max_iterations` interior-point iterations from x (which need not be feasible);
  /// true when they converged.
  bool solve(Iterate<D>& x, int max_iterations = kMaxIterations) const {
    std::vector<double> g(m_), w(m_), lam(m_);
    Curves c;  // the curved constraints at x, shared by every pass of an iteration
    curves(x, c);
    constraints(x, c, g);
    for (std::size_t i = 0; i < m_; ++i) {
      w[i] = std::max(-g[i], kFirstSlack);
      lam[i] = kFirstComplementarity / w[i];
    }
    Direction aff, cor;
    Factor fac;
    std::vector<double> target(m_);
    for (int it = 0; it < max_iterations; ++it) {
      double mu = 0, infeasible = 0;
      for (std::size_t i = 0; i < m_; ++i) mu += lam[i] * w[i], infeasible = std::max(infeasible, g[i]);
      mu /= static_cast<double>(m_);
      if (mu < kComplementarityStop && infeasible < kInfeasibilityStop) return true;
      factor(x, c, w, lam, fac);
      // Predictor: the affine step.
      std::fill(target.begin(), target.end(), 0.0);
      direction(x, c, g, w, lam, target, fac, aff);
      const double a_aff = step_length(x, w, lam, aff);
      double mu_aff = 0;
      for (std::size_t i = 0; i < m_; ++i) mu_aff += (w[i] + a_aff * aff.dw[i]) * (lam[i] + a_aff * aff.dlam[i]);
      mu_aff /= static_cast<double>(m_);
      const double sigma = std::pow(mu_aff / mu, 3);
      // Corrector: centring toward sigma mu, with the predictor's second-order term.
      for (std::size_t i = 0; i < m_; ++i) target[i] = sigma * mu - aff.dw[i] * aff.dlam[i];
      direction(x, c, g, w, lam, target, fac, cor);
      const double alpha = step_length(x, w, lam, cor);
      // Jammed at the optimum (see kJammedStep): kept when settled, a stall otherwise.
      if (alpha < kJammedStep && mu < kSettledComplementarity) return infeasible < kSettledInfeasibility;
      x.theta += alpha * cor.dtheta;
      for (std::size_t k = 0; k < x.a.size(); ++k) x.a[k] += alpha * cor.da[k];
      integrate(x, h_);
      for (std::size_t i = 0; i < m_; ++i) w[i] += alpha * cor.dw[i], lam[i] += alpha * cor.dlam[i];
      curves(x, c);
      constraints(x, c, g);
    }
    return false;
  }

 private:
  static constexpr double kFirstSlack = 0.1;
  static constexpr double kFirstComplementarity = 1e-3;
  // Converged: complementarity and the largest constraint violation (dimensionless; metres for
  // the walls) this small. The limits are then met exactly by raising theta (see tightened()),
  // and the walls' violation is far inside the chord's allowance.
  static constexpr double kComplementarityStop = 1e-12;
  static constexpr double kInfeasibilityStop = 1e-6;
  static constexpr double kToBoundary = 0.99;
  // A step shorter than this with complementarity below kSettledComplementarity: the method
  // has jammed at its optimum (the slacks and multipliers at the boundary admit no real step
  // any more), and its iterate is kept when no constraint is violated by more than
  // kSettledInfeasibility (dimensionless; metres for the walls): the limits are then met by
  // raising theta, and the walls' violation is within the chord's allowance.
  static constexpr double kJammedStep = 1e-3;
  static constexpr double kSettledComplementarity = 1e-9;
  static constexpr double kSettledInfeasibility = 1e-3;
  // A round converges in 5-30 iterations nearly always; one still short of it at this many is
  // stalled (on a corridor the guess cannot enter), and the motion keeps the rounds before it.
  // The minimum-time flight asks for fewer (ExactFlightParams::max_iterations).
  static constexpr int kMaxIterations = 50;

  struct Direction {
    double dtheta = 0;
    std::vector<VecD> da;
    std::vector<double> dw, dlam;
    std::vector<VecU> ga;  // the gradient per step, (a, theta) ...
    std::vector<VecS> gz;  // ... and z
    std::vector<VecD> kappa;
    std::vector<VecS> dz;
  };
  /// The Riccati recursion's matrices, shared by the predictor's and the corrector's solves,
  /// with the per-step curvature they came from (kept to reuse the memory).
  struct Factor {
    std::vector<MatD> quu_inv;
    std::vector<MatDS> quz, K;
    double p0_theta = 0;  // the first state's curvature in theta
    std::vector<MatU> L;
    std::vector<MatS> M;
    std::vector<MatDS> J;
  };

  /// The acceleration limit of a step in its local variables u = (a, theta): value, gradient
  /// and curvature.
  struct AccelCurve {
    double g;
    VecU grad;
    MatU hess;
  };
  /// A constraint on one state z = (v, p, theta): value, gradient in z, and curvature `curv`
  /// times the identity on the D entries from `at` (v: 0, p: D); curv is zero when it is linear.
  struct StateCurve {
    double g;
    VecS grad;
    double curv = 0;
    int at = 0;
  };

  AccelCurve accel(const Iterate<D>& x, std::size_t k) const {
    const VecD& a = x.a[k];
    const double th = x.theta;
    AccelCurve c{(a.squaredNorm() / th - a2_ * th) / a2_, VecU::Zero(), MatU::Zero()};
    c.grad.template head<D>() = 2 * a / (th * a2_);
    c.grad(D) = (-a.squaredNorm() / (th * th) - a2_) / a2_;
    c.hess.template topLeftCorner<D, D>() = 2 / (th * a2_) * MatD::Identity();
    c.hess.template block<D, 1>(0, D) = -2 * a / (th * th * a2_);
    c.hess.template block<1, D>(D, 0) = c.hess.template block<D, 1>(0, D).transpose();
    c.hess(D, D) = 2 * a.squaredNorm() / (th * th * th * a2_);
    return c;
  }
  StateCurve speed(const Iterate<D>& x, std::size_t k) const {
    const VecD& v = x.v[k];
    StateCurve c{(v.squaredNorm() - v2_ * x.theta) / v2_, VecS::Zero(), 2 / v2_, 0};
    c.grad.template head<D>() = 2 * v / v2_;
    c.grad(T) = -1;
    return c;
  }
  StateCurve wedge(const Iterate<D>& x, std::size_t k, const VelocityBound<D>& b) const {
    const double scale = 1 / std::sqrt(v2_);
    StateCurve c{b.m.dot(x.v[k]) * scale, VecS::Zero()};
    c.grad.template head<D>() = b.m * scale;
    return c;
  }
  StateCurve goal(const Iterate<D>& x) const {
    const VecD d = x.p.back() - goal_;
    StateCurve c{(d.squaredNorm() - r2_) / r2_, VecS::Zero(), 2 / r2_, D};
    c.grad.template segment<D>(D) = 2 * d / r2_;
    return c;
  }

  /// The curved constraints of every step at x: a[k]'s and the speed at z[k + 1], and the goal's.
  struct Curves {
    std::vector<AccelCurve> accel;
    std::vector<StateCurve> speed;
    StateCurve goal;
  };
  void curves(const Iterate<D>& x, Curves& c) const {
    const std::size_t n = planes_.size();
    c.accel.resize(n);
    c.speed.resize(n);
    for (std::size_t k = 0; k < n; ++k) c.accel[k] = accel(x, k), c.speed[k] = speed(x, k + 1);
    c.goal = goal(x);
  }

  /// Calls, for every step k = 0 .. N-1: each_accel(k, row, curve) for a[k]'s limit;
  /// each_state(k, row, curve) for each constraint on z[k + 1] (the speed, the wedges) and, last,
  /// the goal's; each_plane(k, row, g, n) for each half-space on p[k + 1] (its gradient is -n
  /// there); and each_joint(k, row, g, g_a, g_z) for each bound on a[k] and z[k] (gradients g_a,
  /// g_z).
  template <class EachAccel, class EachState, class EachPlane, class EachJoint>
  void for_each_constraint(const Iterate<D>& x, const Curves& c, EachAccel&& each_accel, EachState&& each_state,
                           EachPlane&& each_plane, EachJoint&& each_joint) const {
    const double joint_scale = 1 / std::sqrt(a2_);
    for (std::size_t k = 0; k < planes_.size(); ++k) {
      std::size_t r = row_[k];
      each_accel(k, r++, c.accel[k]);
      each_state(k, r++, c.speed[k]);
      for (const VelocityBound<D>& b : wedge_[k]) each_state(k, r++, wedge(x, k + 1, b));
      for (const StepBound<D>& b : joint_[k]) {
        VecS g_z = VecS::Zero();
        g_z.template head<D>() = b.m_v * joint_scale;
        g_z(T) = b.m_theta * joint_scale;
        each_joint(k, r++, (b.m_a.dot(x.a[k]) + b.m_v.dot(x.v[k]) + b.m_theta * x.theta - b.c) * joint_scale,
                   VecD(b.m_a * joint_scale), g_z);
      }
      for (const HalfSpace<D>& hp : planes_[k]) each_plane(k, r++, hp.c - hp.n.dot(x.p[k + 1]), hp.n);
    }
    each_state(planes_.size() - 1, m_ - 1, c.goal);
  }

  void constraints(const Iterate<D>& x, const Curves& cs, std::vector<double>& g) const {
    for_each_constraint(
        x, cs, [&](std::size_t, std::size_t r, const AccelCurve& c) { g[r] = c.g; },
        [&](std::size_t, std::size_t r, const StateCurve& c) { g[r] = c.g; },
        [&](std::size_t, std::size_t r, double value, const VecD&) { g[r] = value; },
        [&](std::size_t, std::size_t r, double value, const VecD&, const VecS&) { g[r] = value; });
  }

  // The model's update is z' = A z + B a with A z = (v, p + h v, theta) and B a = A (h a, 0, 0):
  // the products below use that structure instead of dense matrices.
  /// A^T P A.
  MatS at_p_a(const MatS& P) const {
    MatS Q = P;
    Q.template middleCols<D>(0) += h_ * P.template middleCols<D>(D);
    Q.template middleRows<D>(0) += h_ * Q.template middleRows<D>(D).eval();
    return Q;
  }
  /// A^T s.
  VecS at(const VecS& s) const {
    VecS r = s;
    r.template head<D>() += h_ * s.template segment<D>(D);
    return r;
  }
  /// A z + B a.
  VecS next(const VecS& z, const VecD& a) const {
    VecS r = z;
    r.template head<D>() += h_ * a;
    r.template segment<D>(D) += h_ * r.template head<D>();
    return r;
  }

  /// The Newton system's curvature per step and its Riccati factorisation, into f.
  void factor(const Iterate<D>& x, const Curves& cs, const std::vector<double>& w, const std::vector<double>& lam,
              Factor& f) const {
    const std::size_t n = planes_.size();
    std::vector<MatU>& L = f.L;   // (a, theta) of step k
    std::vector<MatS>& M = f.M;   // z[k]
    std::vector<MatDS>& J = f.J;  // a[k] with z[k]
    L.assign(n, MatU::Zero());
    M.assign(n + 1, MatS::Zero());
    if (joints_) J.assign(n, MatDS::Zero());  // zero without bounds joining a step's variables
    for_each_constraint(
        x, cs,
        [&](std::size_t k, std::size_t r, const AccelCurve& c) {
          L[k] += lam[r] * c.hess + lam[r] / w[r] * c.grad * c.grad.transpose();
        },
        [&](std::size_t k, std::size_t r, const StateCurve& c) {
          const double q = lam[r] / w[r];
          const VecD gb = c.grad.template segment<D>(c.at);
          const double gt = c.grad(T);
          MatS& Mk = M[k + 1];
          Mk.template block<D, D>(c.at, c.at) += (q * gb) * gb.transpose();
          Mk.template block<D, 1>(c.at, T) += (q * gb) * gt;
          Mk.template block<1, D>(T, c.at) += ((q * gb) * gt).transpose();
          Mk(T, T) += q * gt * gt;
          Mk.diagonal().template segment<D>(c.at).array() += lam[r] * c.curv;
        },
        [&](std::size_t k, std::size_t r, double, const VecD& nrm) {
          M[k + 1].template block<D, D>(D, D) += lam[r] / w[r] * nrm * nrm.transpose();
        },
        [&](std::size_t k, std::size_t r, double, const VecD& ga, const VecS& gz) {
          const double q = lam[r] / w[r];
          L[k].template topLeftCorner<D, D>() += q * ga * ga.transpose();
          J[k] += q * ga * gz.transpose();
          M[k] += q * gz * gz.transpose();
        });
    f.quu_inv.resize(n);
    f.quz.resize(n);
    f.K.resize(n);
    MatS P = M[n];
    for (std::size_t k = n; k-- > 0;) {
      const MatS Q = at_p_a(P);  // B^T P B = h^2 Q_vv, B^T P A = h Q_v.
      const MatD quu = L[k].template topLeftCorner<D, D>() + h_ * h_ * Q.template topLeftCorner<D, D>();
      MatDS quz = h_ * Q.template topRows<D>();
      quz.col(T) += L[k].template block<D, 1>(0, D);
      if (joints_) quz += J[k];
      MatS qzz = Q + M[k];
      qzz(T, T) += L[k](D, D);
      f.quu_inv[k] = quu.inverse();
      f.quz[k] = quz;
      f.K[k] = -f.quu_inv[k] * quz;
      P.noalias() = qzz + quz.transpose() * f.K[k];
      P = 0.5 * (P + P.transpose()).eval();
    }
    f.p0_theta = P(T, T);
  }

  /// The Newton direction for complementarity targets `target` (the predictor: all zero).
  void direction(const Iterate<D>& x, const Curves& cs, const std::vector<double>& g, const std::vector<double>& w,
                 const std::vector<double>& lam, const std::vector<double>& target, const Factor& f,
                 Direction& d) const {
    const std::size_t n = planes_.size();
    // Gradient: the objective's (theta) plus each constraint's weighted by
    // lambda + (lambda g + target) / w.
    std::vector<VecU>& ga = d.ga;
    std::vector<VecS>& gz = d.gz;
    ga.assign(n, VecU::Zero());
    gz.assign(n + 1, VecS::Zero());
    auto weight = [&](std::size_t r) { return lam[r] + (lam[r] * g[r] + target[r]) / w[r]; };
    for_each_constraint(
        x, cs, [&](std::size_t k, std::size_t r, const AccelCurve& c) { ga[k] += weight(r) * c.grad; },
        [&](std::size_t k, std::size_t r, const StateCurve& c) { gz[k + 1] += weight(r) * c.grad; },
        [&](std::size_t k, std::size_t r, double, const VecD& nrm) {
          gz[k + 1].template segment<D>(D) -= weight(r) * nrm;
        },
        [&](std::size_t k, std::size_t r, double, const VecD& g_a, const VecS& g_z) {
          ga[k].template head<D>() += weight(r) * g_a;
          gz[k] += weight(r) * g_z;
        });
    VecS s = gz[n];
    std::vector<VecD>& kappa = d.kappa;
    kappa.resize(n);
    for (std::size_t k = n; k-- > 0;) {
      VecS qz = at(s);  // B^T s = h (A^T s)_v
      const VecD qu = ga[k].template head<D>() + h_ * qz.template head<D>();
      qz += gz[k];
      qz(T) += ga[k](D);
      kappa[k] = -f.quu_inv[k] * qu;
      s = qz + f.quz[k].transpose() * kappa[k];
    }
    d.dtheta = -(s(T) + 1.0) / f.p0_theta;
    d.da.resize(n);
    std::vector<VecS>& dz = d.dz;
    dz.resize(n + 1);
    dz[0] = VecS::Zero();
    dz[0](T) = d.dtheta;
    for (std::size_t k = 0; k < n; ++k) {
      d.da[k] = f.K[k] * dz[k] + kappa[k];
      dz[k + 1] = next(dz[k], d.da[k]);
    }
    d.dw.resize(m_);
    d.dlam.resize(m_);
    auto update = [&](std::size_t r, double dg) {
      d.dw[r] = -(g[r] + w[r]) - dg;
      d.dlam[r] = (target[r] + lam[r] * g[r] + lam[r] * dg) / w[r];
    };
    for_each_constraint(
        x, cs,
        [&](std::size_t k, std::size_t r, const AccelCurve& c) {
          update(r, c.grad.template head<D>().dot(d.da[k]) + c.grad(D) * d.dtheta);
        },
        [&](std::size_t k, std::size_t r, const StateCurve& c) { update(r, c.grad.dot(dz[k + 1])); },
        [&](std::size_t k, std::size_t r, double, const VecD& nrm) {
          update(r, -nrm.dot(dz[k + 1].template segment<D>(D)));
        },
        [&](std::size_t k, std::size_t r, double, const VecD& g_a, const VecS& g_z) {
          update(r, g_a.dot(d.da[k]) + g_z.dot(dz[k]));
        });
  }

  /// The longest step (at most 1) that keeps slacks, multipliers and theta inside, scaled back
  /// from the boundary.
  double step_length(const Iterate<D>& x, const std::vector<double>& w, const std::vector<double>& lam,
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
  VecD goal_;
  double r2_;
  std::vector<std::vector<HalfSpace<D>>> planes_;     // step k's state z[k + 1] at [k]
  std::vector<std::vector<VelocityBound<D>>> wedge_;  // step k's velocity v[k + 1] at [k]
  std::vector<std::vector<StepBound<D>>> joint_;      // step k's a[k] and z[k] at [k]
  std::vector<std::size_t> row_;                      // first constraint of step k
  std::size_t m_ = 0;
  bool joints_ = false;  // any bound joining a step's acceleration and state
};

/// Closest point of box b to p.
inline GroundPoint closest_in_box(const GroundPoint& p, const Box2& b) { return p.cwiseMax(b.min_m).cwiseMin(b.max_m); }

/// Half-spaces around each position: tangent to every wall near it (and to the map's edges), at
/// the walls' radius plus `chord_sag_m` (what a chord between steps may sag toward a corner); in 3D also a box of
/// kGroundTrustM about it and the floor over that box (or, climbing from the release until it first reaches the floor,
/// the position's own altitude). A position may start on the wrong side: the solver needs no feasible start.
template <int D>
std::vector<std::vector<HalfSpace<D>>> corridor(const std::vector<Vec<D>>& p_m, const WallClearance& walls,
                                                const FlightFloor* floor, double search_m, double chord_sag_m) {
  const double r = walls.radius_m() + chord_sag_m;
  const Box2& map = walls.bounds();
  std::vector<std::vector<HalfSpace<D>>> planes(p_m.size() - 1);
  bool climbing = true;
  for (std::size_t k = 1; k < p_m.size(); ++k) {
    auto add = [&](const GroundPoint& n, double at) { planes[k - 1].push_back({vec_of<D>(n, 0.0), at}); };
    const GroundPoint p = ground_of<D>(p_m[k]);
    const GroundPoint pad(search_m, search_m);
    walls.for_each_wall_near(Box2{p - pad, p + pad}, [&](const Box2& b) {
      const GroundPoint q = closest_in_box(p, b);
      const double d = (p - q).norm();
      if (d > 1e-9 && d <= r + search_m) add((p - q) / d, ((p - q) / d).dot(q) + r);
    });
    for (int i = 0; i < 2; ++i) {
      const GroundPoint e = GroundPoint::Unit(i);
      if (p[i] - map.min_m[i] <= r + search_m) add(e, map.min_m[i] + r);
      if (map.max_m[i] - p[i] <= r + search_m) add(-e, r - map.max_m[i]);
    }
    if constexpr (D == 3) {
      for (int i = 0; i < 2; ++i) {
        const GroundPoint e = GroundPoint::Unit(i);
        add(e, p[i] - kGroundTrustM);
        add(-e, -p[i] - kGroundTrustM);
      }
      // Until the flight first reaches its floor (the climb from the release), a step below it
      // may only not sink.
      const double f = (*floor)(p, std::sqrt(2.0) * kGroundTrustM);
      climbing = climbing && p_m[k][1] < f;
      planes[k - 1].push_back({Vec<3>::UnitY(), climbing ? p_m[k][1] : f});
    }
  }
  return planes;
}

/// x with theta raised just enough that every acceleration and speed is within the limits.
template <int D>
Iterate<D> tightened(Iterate<D> x, double amax, double vmax) {
  for (std::size_t k = 0; k < x.a.size(); ++k) {
    x.theta = std::max(x.theta, x.a[k].norm() / amax);
    x.theta = std::max(x.theta, x.v[k + 1].squaredNorm() / (vmax * vmax));
  }
  return x;
}

/// `f` in the solver's variables at base step h0, its time scale raised where needed so that it
/// is within the limits.
template <int D>
Iterate<D> iterate_of(const PointMassMotion& f, double h0, double amax, double vmax) {
  const bool vertical = D == 3;
  Iterate<D> x;
  x.theta = (f.step_s / h0) * (f.step_s / h0);
  x.a.resize(f.a_mps2.size());
  x.v.resize(f.p_m.size());
  x.p.resize(f.p_m.size());
  x.p[0] = vec_of<D>(f.p_m[0], vertical ? f.y_m[0] : 0.0);
  x.v[0] = vec_of<D>(f.v_mps[0], vertical ? f.vy_mps[0] : 0.0);
  for (std::size_t k = 0; k < x.a.size(); ++k) x.a[k] = vec_of<D>(f.a_mps2[k], vertical ? f.ay_mps2[k] : 0.0) * x.theta;
  integrate(x, h0);
  return tightened(std::move(x), amax, vmax);
}

/// The flight the iterate stands for at step h0 sqrt(theta).
template <int D>
PointMassMotion flight_of(const Iterate<D>& x, double h0) {
  PointMassMotion f;
  f.step_s = h0 * std::sqrt(x.theta);
  const double v_scale = 1 / std::sqrt(x.theta), a_scale = 1 / x.theta;
  for (std::size_t k = 0; k < x.p.size(); ++k) {
    f.p_m.push_back(ground_of<D>(x.p[k]));
    f.v_mps.push_back(ground_of<D>(x.v[k]) * v_scale);
    if (k < x.a.size()) f.a_mps2.push_back(ground_of<D>(x.a[k]) * a_scale);
    if constexpr (D == 3) {
      f.y_m.push_back(x.p[k][1]);
      f.vy_mps.push_back(x.v[k][1] * v_scale);
      if (k < x.a.size()) f.ay_mps2.push_back(x.a[k][1] * a_scale);
    }
  }
  return f;
}

/// Is every step of `f`, and every chord between two, clear of `walls` (on the ground plane)?
inline bool clear_between_steps(const PointMassMotion& f, const WallClearance& walls) {
  for (long k = 0; k < f.steps(); ++k)
    if (!walls.segment_free(f.p_m[k], f.p_m[k + 1])) return false;
  return true;
}

/// `f` flown in `steps` steps of equal length and the same total time: the velocity at each new
/// step is `f`'s, interpolated linearly in time (so within its speed and, step to step, its
/// acceleration limits: both norms are convex), and positions follow by the model's update.
inline PointMassMotion resampled(const PointMassMotion& f, long steps) {
  const bool vertical = f.vertical();
  const double total_s = f.duration_s();
  PointMassMotion out;
  out.step_s = total_s / static_cast<double>(steps);
  out.p_m = {f.p_m.front()};
  out.v_mps = {f.v_mps.front()};
  if (vertical) out.y_m = {f.y_m.front()}, out.vy_mps = {f.vy_mps.front()};
  for (long j = 1; j <= steps; ++j) {
    const double u = std::min(static_cast<double>(j) * out.step_s / f.step_s, static_cast<double>(f.steps()));
    const long k = std::min(static_cast<long>(u), f.steps() - 1);
    const double w = u - static_cast<double>(k);
    out.v_mps.push_back((1 - w) * f.v_mps[k] + w * f.v_mps[k + 1]);
    out.a_mps2.push_back((out.v_mps[j] - out.v_mps[j - 1]) / out.step_s);
    out.p_m.push_back(out.p_m.back() + out.step_s * out.v_mps.back());
    if (vertical) {
      out.vy_mps.push_back((1 - w) * f.vy_mps[k] + w * f.vy_mps[k + 1]);
      out.ay_mps2.push_back((out.vy_mps[j] - out.vy_mps[j - 1]) / out.step_s);
      out.y_m.push_back(out.y_m.back() + out.step_s * out.vy_mps.back());
    }
  }
  return out;
}

}  // namespace vehsim::convex_motion
