#include "vehsim/planners/closed_line.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vehsim {

namespace {

// Multipliers and steps below these are taken as zero.
constexpr double kMultiplierTolerance = 1e-9;
constexpr double kStepTolerance = 1e-12;
// Added to the Hessian's diagonal so that a corridor of parallel sections (a straight) keeps it
// positive definite; small against its entries (about 1 per point).
constexpr double kRidge = 1e-9;

using Sparse = Eigen::SparseMatrix<double>;

/// The objective 1/2 a^T H a + g^T a (up to a constant) of the summed squared second differences.
struct Quadratic {
  Sparse h;
  Eigen::VectorXd g;
};

/// Adds weight * |sum_a w[a] p[idx[a]]|^2 to the quadratic's triplets and linear term.
template <std::size_t K>
void add_difference(const std::vector<CorridorSection>& s, const int (&idx)[K], const double (&w)[K], double weight,
                    std::vector<Eigen::Triplet<double>>& t, Eigen::VectorXd& g) {
  GroundPoint r{0, 0};
  for (std::size_t a = 0; a < K; ++a) r += w[a] * s[idx[a]].centre_m;
  for (std::size_t a = 0; a < K; ++a) {
    const GroundPoint ca = weight * w[a] * s[idx[a]].left;
    g[idx[a]] += ca.dot(r);
    for (std::size_t b = 0; b < K; ++b) t.emplace_back(idx[a], idx[b], ca.dot(w[b] * s[idx[b]].left));
  }
}

Quadratic second_difference_quadratic(const std::vector<CorridorSection>& s, double length_weight) {
  const int n = static_cast<int>(s.size());
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    add_difference(s, {(i + n - 1) % n, i, (i + 1) % n}, {1.0, -2.0, 1.0}, 1.0, t, g);
    if (length_weight > 0) add_difference(s, {i, (i + 1) % n}, {-1.0, 1.0}, length_weight, t, g);
  }
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, kRidge);
  Quadratic q{Sparse(n, n), g};
  q.h.setFromTriplets(t.begin(), t.end());
  return q;
}

/// The minimiser over the free offsets with the others held: H_ff a_f = -(g_f + H_fw a_w).
Eigen::VectorXd solve_free(const Quadratic& q, const std::vector<bool>& held, const Eigen::VectorXd& a) {
  const int n = static_cast<int>(a.size());
  std::vector<int> slot(n, -1);
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (!held[i]) slot[i] = m++;
  Eigen::VectorXd out = a;
  if (m == 0) return out;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd rhs(m);
  for (int i = 0; i < n; ++i)
    if (slot[i] >= 0) rhs[slot[i]] = -q.g[i];
  for (int k = 0; k < q.h.outerSize(); ++k)
    for (Sparse::InnerIterator it(q.h, k); it; ++it) {
      const int row = static_cast<int>(it.row()), col = static_cast<int>(it.col());
      if (slot[row] < 0) continue;
      if (slot[col] >= 0)
        t.emplace_back(slot[row], slot[col], it.value());
      else
        rhs[slot[row]] -= it.value() * a[col];
    }
  Sparse hf(m, m);
  hf.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Sparse> ldlt(hf);
  const Eigen::VectorXd af = ldlt.solve(rhs);
  for (int i = 0; i < n; ++i)
    if (slot[i] >= 0) out[i] = af[slot[i]];
  return out;
}

}  // namespace

MinCurvatureLine min_curvature_line(const std::vector<CorridorSection>& s, const MinCurvatureParams& params) {
  const int n = static_cast<int>(s.size());
  if (n < 4) throw std::invalid_argument("min_curvature_line: a closed line needs at least 4 sections");
  Eigen::VectorXd lo(n), hi(n), a(n);
  std::vector<bool> held(n, false), pinned(n, false);
  for (int i = 0; i < n; ++i) {
    lo[i] = -s[i].right_m, hi[i] = s[i].left_m;
    if (lo[i] >= hi[i]) lo[i] = hi[i] = 0.5 * (lo[i] + hi[i]), pinned[i] = true;
    a[i] = std::clamp(0.0, lo[i], hi[i]);
  }
  a[0] = std::clamp(params.first_offset_m, lo[0], hi[0]);
  pinned[0] = true;
  for (int i = 0; i < n; ++i) held[i] = pinned[i];
  const Quadratic q = second_difference_quadratic(s, params.length_weight);

  MinCurvatureLine out;
  for (; out.steps < params.max_steps; ++out.steps) {
    const Eigen::VectorXd target = solve_free(q, held, a);
    const Eigen::VectorXd d = target - a;
    if (d.lpNorm<Eigen::Infinity>() <= kStepTolerance) {
      // At the minimiser for these held bounds: drop the bound whose multiplier is most wrong.
      const Eigen::VectorXd grad = q.h * a + q.g;
      int drop = -1;
      double worst = kMultiplierTolerance;
      for (int i = 0; i < n; ++i) {
        if (!held[i] || pinned[i]) continue;
        const double wrong = a[i] <= lo[i] ? -grad[i] : grad[i];  // > 0: the bound holds the line back
        if (wrong > worst) worst = wrong, drop = i;
      }
      if (drop < 0) {
        out.converged = true;
        break;
      }
      held[drop] = false;
      continue;
    }
    // Step toward the minimiser as far as the bounds allow; the first bound met is held.
    double step = 1;
    int block = -1;
    for (int i = 0; i < n; ++i) {
      if (held[i]) continue;
      const double room = d[i] < 0 ? (lo[i] - a[i]) / d[i] : (d[i] > 0 ? (hi[i] - a[i]) / d[i] : 1.0);
      if (room < step) step = room, block = i;
    }
    a += std::max(step, 0.0) * d;
    if (block >= 0) {
      a[block] = d[block] < 0 ? lo[block] : hi[block];
      held[block] = true;
    }
  }
  out.offset_m.assign(a.data(), a.data() + n);
  for (int i = 0; i < n; ++i) out.points.push_back(s[i].centre_m + a[i] * s[i].left);
  return out;
}

Path2 closed_spline(const Path2& p, double spacing_m) {
  const std::size_t n = p.size();
  Path2 out;
  if (n < 2 || !(spacing_m > 0)) return p;
  auto knot = [](const GroundPoint& a, const GroundPoint& b) { return std::max(std::sqrt((b - a).norm()), 1e-6); };
  for (std::size_t i = 0; i < n; ++i) {
    const GroundPoint &p0 = p[(i + n - 1) % n], &p1 = p[i], &p2 = p[(i + 1) % n], &p3 = p[(i + 2) % n];
    // Centripetal parametrisation (Barry–Goldman's pyramid): no cusps or loops within a piece.
    const double t0 = 0, t1 = t0 + knot(p0, p1), t2 = t1 + knot(p1, p2), t3 = t2 + knot(p2, p3);
    const int pieces = std::max(1, static_cast<int>(std::ceil((p2 - p1).norm() / spacing_m)));
    for (int k = 0; k < pieces; ++k) {
      const double t = t1 + (t2 - t1) * k / pieces;
      const GroundPoint a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0);
      const GroundPoint a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
      const GroundPoint a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
      const GroundPoint b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
      const GroundPoint b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
      out.push_back(((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1));
    }
  }
  return out;
}

std::vector<CorridorSection> track_corridor(const Track& track, double reach_m, const std::vector<Box2>& walls) {
  std::vector<CorridorSection> out;
  out.reserve(track.points.size());
  for (std::size_t i = 0; i < track.points.size(); ++i) {
    const GroundPoint f = track.forward(i);
    const SectionRoom room = section_room(track, i, reach_m, walls);
    out.push_back({track.points[i].centre_m, {-f.y(), f.x()}, room.right_m, room.left_m});
  }
  return out;
}

Path2 circuit_loop(const Track& track, const std::vector<Box2>& walls, double reach_m, double spacing_m,
                   double length_weight) {
  MinCurvatureParams p;
  p.length_weight = length_weight;
  return closed_spline(min_curvature_line(track_corridor(track, reach_m, walls), p).points, spacing_m);
}

Path2 laps_line(const Path2& loop, int laps, double run_through_m) {
  Path2 out;
  out.reserve(loop.size() * laps + 1);
  for (int k = 0; k < laps; ++k) out.insert(out.end(), loop.begin(), loop.end());
  double along = 0;
  for (std::size_t i = 0; i < loop.size() && along <= run_through_m; ++i) {
    if (i > 0) along += (loop[i] - loop[i - 1]).norm();
    out.push_back(loop[i]);
  }
  return out;
}

}  // namespace vehsim
