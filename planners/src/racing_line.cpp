// Racing lines: resampling, fairing against the walls (FairingSystem), the altitude of a 3D line,
// and reshaping a line for time (minimum_time_line).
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

constexpr double kTimeGainS = 1e-6;               // a reshaping move must save more than this
constexpr double kCoarseChordPerClearance = 1.5;  // coarse fairing: longest chord per clearance
// Fairing's distance queries reach this far beyond the band and a step, so that a point that
// turns out farther is not asked again until it may have come within the band.
constexpr double kQueryReachM = 2.0;

/// resample(); with `from`, also the segment of `path` each new point lies on (k: between points
/// k - 1 and k).
Path2 resample_from(const Path2& path, double spacing_m, std::vector<std::size_t>* from) {
  if (from) from->clear();
  if (path.size() < 2) return path;
  std::vector<double> s(path.size(), 0.0);
  for (std::size_t k = 1; k < path.size(); ++k) s[k] = s[k - 1] + (path[k] - path[k - 1]).norm();
  const double total = s.back();
  const int n = std::max(1, static_cast<int>(std::round(total / spacing_m)));
  Path2 out;
  out.reserve(n + 1);
  std::size_t seg = 1;
  for (int k = 0; k <= n; ++k) {
    const double target = total * k / n;
    while (seg + 1 < path.size() && s[seg] < target) ++seg;
    const double len = s[seg] - s[seg - 1];
    const double u = len > 0 ? std::clamp((target - s[seg - 1]) / len, 0.0, 1.0) : 0.0;
    out.push_back(path[seg - 1] + u * (path[seg] - path[seg - 1]));
    if (from) from->push_back(seg);
  }
  out.front() = path.front();
  out.back() = path.back();
  return out;
}

}  // namespace

Path2 resample(const Path2& path, double spacing_m) { return resample_from(path, spacing_m, nullptr); }

std::vector<double> curvature(const Path2& p) {
  std::vector<double> k(p.size(), 0.0);
  for (std::size_t i = 1; i + 1 < p.size(); ++i) k[i] = speed_law::curvature_at(p, i);
  if (p.size() >= 3) {
    k.front() = k[1];
    k.back() = k[p.size() - 2];
  }
  return k;
}

namespace {

/// A point's distance to the nearest wall (capped) and the unit direction away from it; unknown
/// when not measured at the point as it stands.
struct Measured {
  double distance_m = std::numeric_limits<double>::quiet_NaN();
  GroundPoint away = GroundPoint::Zero();
  bool known() const { return !std::isnan(distance_m); }
};

/// Pushes p out of walls to `clearance_m`, a few times in case one push lands near another wall.
/// `at`: what the last query measured, if it measured the point returned (queries capped at cap_m).
GroundPoint project_free(GroundPoint p, const WallClearance& walls, double clearance_m, double cap_m, Measured& at) {
  for (int k = 0; k < 4; ++k) {
    GroundPoint away;
    const double d = walls.distance(p, cap_m, &away);
    at = {d, away};
    if (d >= clearance_m || away.isZero()) return p;
    p += (clearance_m - d + 1e-6) * away;
  }
  at = {};
  return p;
}

}  // namespace

namespace {

/// Factorised A = D^T D + mu I for n points, D the second-difference operator; ends pinned (the
/// first `pinned_head` points, and the last unless told not to).
/// A is pentadiagonal and positive definite, so it is factorised as L diag(d) L^T with L unit
/// lower triangular of bandwidth 2, in O(n), and each step is two sweeps. (A fairing step is one
/// solve of a few hundred points, where a general sparse or banded solver's orderings,
/// permutations and per-column calls cost more than the arithmetic.)
class FairingSystem {
 public:
  static constexpr double kPin = 1e9;
  FairingSystem(int n, double mu, bool pin_last = true, int pinned_head = 1)
      : n_(n), pinned_head_(pinned_head), mu_(mu), pin_last_(pin_last), d_(n), inv_d_(n), l1_(n, 0.0), l2_(n, 0.0) {
    // The bands of A: diagonal a0, first and second sub-diagonals a1 (row i, column i - 1) and
    // a2 (row i, column i - 2).
    std::vector<double> a0(n, 0.0), a1(n, 0.0), a2(n, 0.0);
    for (int i = 1; i + 1 < n; ++i) {  // (D^T D) from the stencil (1, -2, 1) of row i of D
      a0[i - 1] += 1, a0[i] += 4, a0[i + 1] += 1;
      a1[i] += -2, a1[i + 1] += -2;
      a2[i + 1] += 1;
    }
    for (int i = 0; i < n; ++i) a0[i] += weight(i);
    for (int i = 0; i < n; ++i) {
      // Row i of L diag(d) L^T = A: l2 from column i - 2, l1 from column i - 1, then d.
      if (i >= 2) l2_[i] = a2[i] / d_[i - 2];
      if (i >= 1) l1_[i] = (a1[i] - (i >= 2 ? l2_[i] * d_[i - 2] * l1_[i - 1] : 0.0)) / d_[i - 1];
      d_[i] = a0[i] - (i >= 1 ? l1_[i] * l1_[i] * d_[i - 1] : 0.0) - (i >= 2 ? l2_[i] * l2_[i] * d_[i - 2] : 0.0);
      if (!(d_[i] > 0)) ok_ = false;
      inv_d_[i] = 1 / d_[i];
    }
  }
  bool ok() const { return ok_; }
  int size() const { return n_; }
  double weight(int i) const { return (i < pinned_head_ || (pin_last_ && i == n_ - 1)) ? kPin : mu_; }
  /// One implicit step of one coordinate: argmin |D y|^2 + mu |y - y_now|^2 with the ends held.
  Eigen::VectorXd smooth(const Eigen::VectorXd& y) const {
    Eigen::VectorXd b(n_);
    for (int i = 0; i < n_; ++i) b[i] = weight(i) * y[i];
    solve<1>(b.data());
    return b;
  }
  /// The same step for both ground coordinates of a path, solved together.
  Path2 step(const Path2& p) const {
    Path2 out(n_);
    for (int i = 0; i < n_; ++i) out[i] = weight(i) * p[i];
    solve<2>(out.data()->data());
    return out;
  }

 private:
  /// Solves A x = b in place for C interleaved right-hand sides (b[C * i + c]), all C in the same
  /// sweeps (each sweep is a chain of dependent steps; the columns fill its latency).
  template <int C>
  void solve(double* b) const {
    auto x = [&](int i, int c) -> double& { return b[C * i + c]; };
    for (int c = 0; c < C && n_ > 1; ++c) x(1, c) -= l1_[1] * x(0, c);
    for (int i = 2; i < n_; ++i)
      for (int c = 0; c < C; ++c) x(i, c) -= l1_[i] * x(i - 1, c) + l2_[i] * x(i - 2, c);
    for (int i = 0; i < n_; ++i)
      for (int c = 0; c < C; ++c) x(i, c) *= inv_d_[i];
    for (int c = 0; c < C && n_ > 1; ++c) x(n_ - 2, c) -= l1_[n_ - 1] * x(n_ - 1, c);
    for (int i = n_ - 3; i >= 0; --i)
      for (int c = 0; c < C; ++c) x(i, c) -= l1_[i + 1] * x(i + 1, c) + l2_[i + 2] * x(i + 2, c);
  }
  int n_, pinned_head_;
  double mu_;
  bool pin_last_;
  std::vector<double> d_, inv_d_, l1_, l2_;  // the factor: diag(d) (and 1 / d), L's two sub-diagonals by row
  bool ok_ = true;
};

}  // namespace

namespace {

/// How many points at the start of `p` lie within `length_m` of its first point along it (the
/// first point itself always; never the last).
std::size_t pinned_points(const Path2& p, double length_m) {
  std::size_t k = 1;
  for (double along = 0; k + 1 < p.size(); ++k) {
    along += (p[k] - p[k - 1]).norm();
    if (along > length_m) break;
  }
  return k;
}

/// `iterations` fairing steps of the evenly spaced curve `p` (ends pinned, and its first
/// prm.pin_start_m): a soft push out of the band near the walls, one implicit smoothing step, a
/// hard projection back to the clearance; every fifth step the curve is resampled at
/// `spacing_m`. Empty if the fairing system cannot be factorised.
Path2 fair(Path2 p, const WallClearance& walls, const RacingLineParams& prm, double spacing_m, int iterations) {
  std::optional<FairingSystem> sys;
  const GroundPoint last = p.back();
  // The first point, and those within pin_start_m of it along the given path, stay put.
  const Path2 head(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(pinned_points(p, prm.pin_start_m)));
  // dist: this iteration's distance to the walls per point (a lower bound after a push); lower: a
  // lower bound carried between iterations (distance is 1-Lipschitz), so that a point surely
  // beyond the band is not queried; measured: what a projection measured at the point it left.
  std::vector<double> dist, lower(p.size(), -std::numeric_limits<double>::infinity());
  std::vector<Measured> measured(p.size());
  std::vector<std::size_t> from;
  const double band = prm.clearance_m + prm.influence_m, cap = band + prm.max_step_m + kQueryReachM;
  for (int it = 0; it < iterations; ++it) {
    const int n = static_cast<int>(p.size());
    if (!sys || sys->size() != n) {
      // The pinned head is held in the smoothing step itself: the points after it are faired
      // against where it is, not where an unpinned step would have moved it.
      sys.emplace(n, prm.stiffness, true, static_cast<int>(head.size()));
      if (!sys->ok()) return {};
    }
    // One distance query per point serves both the soft push and, after the smoothing step,
    // the test whether the point can have come closer than the hard clearance.
    dist.resize(n);
    measured.resize(n);
    for (int i = 1; i + 1 < n; ++i) {
      Measured at = std::exchange(measured[i], {});
      if (!at.known()) {
        if (lower[i] >= band) {  // no push; and after a step it stays beyond the hard clearance
          dist[i] = lower[i];
          continue;
        }
        at.distance_m = walls.distance(p[i], cap, &at.away);
      }
      dist[i] = at.distance_m;
      if (prm.repulsion > 0 && dist[i] < band) {
        const double push = prm.repulsion * (band - dist[i]);
        p[i] += push * at.away;
        dist[i] -= push;  // stays a lower bound: a move of `push` changes distance by at most that
      }
    }
    const Path2 target = sys->step(p);
    const double hard = it + 1 == iterations && prm.last_clearance_m > 0
                            ? std::min(prm.clearance_m, prm.last_clearance_m)
                            : prm.clearance_m;
    for (int i = 1; i + 1 < n; ++i) {
      GroundPoint step = target[i] - p[i];
      const double len = step.norm();
      if (len > prm.max_step_m) step *= prm.max_step_m / len;
      p[i] += step;
      lower[i] = dist[i] - std::min(len, prm.max_step_m);
      if (lower[i] < hard) {
        p[i] = project_free(p[i], walls, hard, cap, measured[i]);
        lower[i] = measured[i].known() ? measured[i].distance_m : -std::numeric_limits<double>::infinity();
      }
    }
    std::copy(head.begin(), head.end(), p.begin());
    p.back() = last;
    // Keep spacing even, or the energy would let points bunch up at corners.
    if (it % 5 == 4) {
      Path2 even = resample_from(p, spacing_m, &from);
      std::vector<double> carried(even.size());
      for (std::size_t k = 0; k < even.size(); ++k) {
        const std::size_t j = from[k];
        carried[k] = j == 0 ? lower[0]
                            : std::max(lower[j - 1] - (even[k] - p[j - 1]).norm(), lower[j] - (even[k] - p[j]).norm());
      }
      p = std::move(even);
      lower = std::move(carried);
      measured.assign(p.size(), {});
    }
  }
  // The last resampling may have slid the head's points along the curve.
  std::copy(head.begin(), head.end(), p.begin());
  return p;
}

/// The coarse curve `coarse` (path resampled, then faired, its first `pinned` points kept) with
/// its head replaced by the path itself up to `head_m` along it: the pinned head at the coarse
/// spacing is a polygon of the path's chords, whose corners the fine curve would keep.
Path2 with_given_head(const Path2& path, Path2 coarse, std::size_t pinned, double head_m) {
  if (pinned >= coarse.size()) return coarse;
  Path2 out{path.front()};
  double along = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double step = (path[k] - path[k - 1]).norm();
    if (along + step >= head_m) {
      out.push_back(path[k - 1] + (head_m - along) / step * (path[k] - path[k - 1]));
      break;
    }
    along += step;
    out.push_back(path[k]);
  }
  out.insert(out.end(), coarse.begin() + static_cast<std::ptrdiff_t>(pinned), coarse.end());
  return out;
}

}  // namespace

Path2 smooth_racing_line(const Path2& path, const WallClearance& walls, const WallClearance& verify,
                         const RacingLineParams& prm) {
  Path2 p = path;
  // A chord of the coarse curve between two points at the clearance passes a wall corner at no
  // less than sqrt(1 - (h / 2r)^2) = 0.66 of the clearance for h = 1.5 r: it cannot cross a wall.
  const double coarse_m = std::min(prm.coarse_spacing_m, kCoarseChordPerClearance * prm.clearance_m);
  if (coarse_m > prm.spacing_m && prm.coarse_iterations > 0) {
    p = resample(p, coarse_m);
    if (p.size() >= 4) p = fair(std::move(p), walls, prm, coarse_m, prm.coarse_iterations);
    if (p.size() < 2) return {};
    if (prm.pin_start_m > 0) {
      const std::size_t pinned = pinned_points(p, prm.pin_start_m);
      p = with_given_head(path, std::move(p), pinned, prm.pin_start_m);
    }
  }
  p = resample(p, prm.spacing_m);
  if (p.size() < 4) return p;
  p = fair(std::move(p), walls, prm, prm.spacing_m, prm.iterations);
  if (p.empty()) return {};
  // The ends (and the pinned start) were given: a segment there, or at an end that is itself
  // closer to a wall than `verify` allows, is the caller's to vouch for.
  const std::size_t pinned = pinned_points(p, prm.pin_start_m);
  const bool head_free = verify.point_free(p[pinned - 1]), last_free = verify.point_free(p.back());
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (i < pinned || (i == pinned && !head_free) || (i + 1 == p.size() && !last_free)) continue;
    if (!verify.segment_free(p[i - 1], p[i])) return {};
  }
  return p;
}

std::vector<double> fair_altitude(const Path2& curve, const std::vector<double>& low_m,
                                  const std::vector<double>& high_m, double y_start_m, const AltitudeParams& prm) {
  const int n = static_cast<int>(curve.size());
  Eigen::VectorXd y(n);
  auto project = [&](Eigen::VectorXd& q) {
    for (int i = 0; i < n; ++i) q[i] = std::max(low_m[i], std::min(q[i], high_m[i]));  // the floor wins
    q[0] = y_start_m;
  };
  for (int i = 0; i < n; ++i) y[i] = y_start_m;
  project(y);
  if (n < 3) return {y.data(), y.data() + n};
  const FairingSystem sys(n, prm.stiffness, false);
  if (!sys.ok()) return {y.data(), y.data() + n};
  for (int it = 0; it < prm.iterations; ++it) {
    y = sys.smooth(y);
    project(y);
  }
  return {y.data(), y.data() + n};
}

namespace {

/// Smooth lateral bumps along a base line: bump k moves point i by height * weight(k, i) along
/// the base's normal at i (a raised cosine in arc length).
class Bumps {
 public:
  Bumps(const Path2& base, const MinimumTimeParams& p) {
    std::vector<double> s(base.size(), 0.0);
    for (std::size_t i = 1; i < base.size(); ++i) s[i] = s[i - 1] + (base[i] - base[i - 1]).norm();
    for (std::size_t i = 0; i < base.size(); ++i) {
      const GroundPoint t = path_tangent(base, i).normalized();
      normal_.push_back({-t.y(), t.x()});
    }
    for (double c = p.bump_spacing_m; c < s.back() - p.bump_spacing_m / 2; c += p.bump_spacing_m) {
      Bump b;
      for (std::size_t i = 1; i + 1 < base.size(); ++i) {
        const double u = (s[i] - c) / p.bump_half_width_m;
        if (std::abs(u) >= 1) continue;
        if (b.weights.empty()) b.first = i;
        b.weights.push_back(0.5 * (1 + std::cos(M_PI * u)));
      }
      if (!b.weights.empty()) bumps_.push_back(std::move(b));
    }
  }
  std::size_t size() const { return bumps_.size(); }
  /// The points of `line` bump k covers, raised by dh, into `out`, and how far each moved into
  /// `shift_m`; returns the first one's index.
  std::size_t raised(std::size_t k, double dh, const Path2& line, std::vector<GroundPoint>* out,
                     std::vector<double>* shift_m) const {
    const Bump& b = bumps_[k];
    out->resize(b.weights.size());
    shift_m->resize(b.weights.size());
    for (std::size_t j = 0; j < b.weights.size(); ++j) {
      (*out)[j] = line[b.first + j] + dh * b.weights[j] * normal_[b.first + j];
      (*shift_m)[j] = std::abs(dh) * b.weights[j];  // the normals are unit vectors
    }
    return b.first;
  }

 private:
  struct Bump {
    std::size_t first = 0;
    std::vector<double> weights;
  };
  std::vector<GroundPoint> normal_;  // of the base
  std::vector<Bump> bumps_;
};

/// Lower bounds on the wall distance of a line's points, kept as they move, so that most pieces
/// are proven free without a query: a piece of length L whose ends are at least d from every
/// wall stays at least d - L/2 away. Where that does not prove it, the exact test decides.
class FreePieces {
 public:
  FreePieces(const Path2& line, const WallClearance& walls) : walls_(walls), clear_m_(line.size()) {
    for (std::size_t i = 0; i < line.size(); ++i) refresh(line, i);
  }
  /// Every piece of `line` with points first, first + 1, ... moved to `moved` (each by at most
  /// `shift_m[j]`) is free.
  bool free(const Path2& line, std::size_t first, const std::vector<GroundPoint>& moved,
            const std::vector<double>& shift_m) const {
    auto at = [&](std::size_t i) -> const GroundPoint& {
      return i >= first && i - first < moved.size() ? moved[i - first] : line[i];
    };
    auto bound = [&](std::size_t i) {
      return i >= first && i - first < moved.size() ? clear_m_[i] - shift_m[i - first] : clear_m_[i];
    };
    const std::size_t a = first > 0 ? first - 1 : 0, b = std::min(first + moved.size(), line.size() - 1);
    for (std::size_t i = a; i < b; ++i) {
      const GroundPoint &p = at(i), &q = at(i + 1);
      if (std::min(bound(i), bound(i + 1)) - 0.5 * (q - p).norm() >= walls_.radius_m()) continue;
      if (!walls_.segment_free(p, q)) return false;
    }
    return true;
  }
  /// Points first, ... of `line` were moved by at most `shift_m`: their bounds follow.
  void moved(const Path2& line, std::size_t first, const std::vector<double>& shift_m) {
    for (std::size_t j = 0; j < shift_m.size(); ++j) {
      clear_m_[first + j] -= shift_m[j];
      if (clear_m_[first + j] < walls_.radius_m() + kRefreshM) refresh(line, first + j);
    }
  }

 private:
  static constexpr double kRefreshM = 1.0;  // a bound this close to the radius is queried again
  static constexpr double kReachM = 4.0;    // queries look this far beyond the radius
  void refresh(const Path2& line, std::size_t i) {
    clear_m_[i] = walls_.distance(line[i], walls_.radius_m() + kReachM);
  }

  const WallClearance& walls_;
  std::vector<double> clear_m_;
};

}  // namespace

Path2 minimum_time_line(const Path2& line, const WallClearance& walls, const GoalDisc& goal, const MotionLimits& limits,
                        const MinimumTimeParams& p) {
  if (line.size() < 4) return line;
  const Bumps bumps(line, p);
  LineTimer timer(line, limits, goal);
  double best = timer.time_to_goal_s();
  int evaluations = 1;
  long work = 0;
  auto within_budget = [&] { return evaluations < p.max_evaluations && work < p.max_point_timings; };
  FreePieces pieces(line, walls);
  std::vector<GroundPoint> trial;
  std::vector<double> shift_m;
  for (double step = p.first_step_m; step >= p.last_step_m && within_budget();) {
    bool improved = false;
    for (std::size_t k = 0; k < bumps.size() && within_budget(); ++k) {
      for (const double dh : {step, -step}) {
        const std::size_t first = bumps.raised(k, dh, timer.line(), &trial, &shift_m);
        if (!pieces.free(timer.line(), first, trial, shift_m)) continue;
        ++evaluations;
        work += timer.move(first, trial);
        const double t = timer.time_to_goal_s();
        if (t < best - kTimeGainS) {
          best = t;
          improved = true;
          pieces.moved(timer.line(), first, shift_m);
          break;
        }
        timer.undo();  // back exactly as it was
      }
    }
    if (!improved) step /= 2;
  }
  return timer.line();
}

}  // namespace vehsim
