#include "vehsim/render/video.hpp"
#include "vehsim/worlds/track.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

namespace vehsim {

namespace {

constexpr int kMaxFieldCells = 512;      // per side of the distance raster
constexpr double kMinFieldCellM = 0.25;  // finer than this says nothing more about a race
// On a circuit a run's nearest centre-line point is looked for this many points either side of
// the last one (a database track's points are 5 m apart; a step covers at most 2 m).
constexpr long kLapSearchPoints = 8;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The 16 steps of the field's neighbourhood: the 8 neighbours and the 8 knight's moves, whose
/// directions bring an 8-neighbour field's 8% error in the open to under 3%.
constexpr int kSteps[16][2] = {{1, 0}, {-1, 0}, {0, 1},  {0, -1},  {1, 1}, {1, -1}, {-1, 1}, {-1, -1},
                               {2, 1}, {2, -1}, {-2, 1}, {-2, -1}, {1, 2}, {1, -2}, {-1, 2}, {-1, -2}};

}  // namespace

GhostStandings::GhostStandings(const std::vector<VideoRun>& runs) : runs_(runs) {
  if (runs.empty() || !runs.front().scene.world) throw std::invalid_argument("GhostStandings: no runs");
  world_ = runs.front().scene.world;
  for (const VideoRun& r : runs)
    if (r.scene.world != world_ || r.scene.driven.empty())
      throw std::invalid_argument("GhostStandings: runs of different worlds, or without samples");
  if (world_->is_circuit())
    follow_laps();
  else
    build_field();
}

void GhostStandings::follow_laps() {
  const Track& t = *world_->track;
  const std::size_t n = t.points.size();
  std::vector<double> at(n, 0.0);  // arc length of each centre-line point from the start
  for (std::size_t i = 1; i < n; ++i) at[i] = at[i - 1] + (t.points[i].centre_m - t.points[i - 1].centre_m).norm();
  start_m_ = world_->laps * t.length_m;
  for (const VideoRun& r : runs_) {
    std::vector<double> along, best;
    std::size_t near = 0;  // followed along the track, so that a crossing stretch is not taken for it
    double so_far = 0;
    for (const auto& q : r.scene.driven) {
      const auto d = [&](std::size_t i) { return (t.points[i].centre_m - q.p_m).squaredNorm(); };
      std::size_t pick = near;
      const long m = static_cast<long>(n), at_near = static_cast<long>(near);
      for (long off = -kLapSearchPoints; off <= kLapSearchPoints; ++off) {
        const auto k = static_cast<std::size_t>(((at_near + off) % m + m) % m);
        if (d(k) < d(pick)) pick = k;
      }
      near = pick;
      const int lap = std::max(1, r.scene.lap_at(q.t_s));
      double s = (lap - 1) * t.length_m + at[near];
      // The lap counts at the step that crosses the line, the nearest point may wrap a step
      // before or after: the way along stays within half a lap of the last sample's.
      if (!along.empty() && s > along.back() + 0.5 * t.length_m) s -= t.length_m;
      if (!along.empty() && s < along.back() - 0.5 * t.length_m) s += t.length_m;
      along.push_back(std::clamp(s, 0.0, start_m_));
      best.push_back(so_far = std::max(so_far, along.back()));
    }
    along_m_.push_back(std::move(along));
    best_progress_m_.push_back(std::move(best));
  }
}

void GhostStandings::build_field() {
  const TerrainGrid& g = world_->grid;
  cell_m_ = std::max(kMinFieldCellM, std::max(g.x_high_m - g.x_low_m, g.z_high_m - g.z_low_m) / kMaxFieldCells);
  x0_ = g.x_low_m + cell_m_ / 2, z0_ = g.z_low_m + cell_m_ / 2;
  nx_ = std::max(1, static_cast<int>(std::floor((g.x_high_m - g.x_low_m) / cell_m_)));
  nz_ = std::max(1, static_cast<int>(std::floor((g.z_high_m - g.z_low_m) / cell_m_)));
  auto free = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nx_ || j >= nz_) return false;
    const GroundPoint p(x0_ + i * cell_m_, z0_ + j * cell_m_);
    return !g.is_wall(g.index_x(p.x()), g.index_z(p.y()));
  };
  // Dijkstra from every free node inside the goal region.
  field_m_.assign(static_cast<std::size_t>(nx_) * nz_, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const GroundPoint goal = world_->goal_ground();
  for (int i = 0; i < nx_; ++i)
    for (int j = 0; j < nz_; ++j) {
      const double d = (GroundPoint(x0_ + i * cell_m_, z0_ + j * cell_m_) - goal).norm() - world_->goal_tolerance_m;
      if (d <= 0 && free(i, j)) field_m_[static_cast<std::size_t>(i) * nz_ + j] = 0, open.push({0.0, i * nz_ + j});
    }
  while (!open.empty()) {
    const auto [d, k] = open.top();
    open.pop();
    if (d > field_m_[k]) continue;
    const int i = k / nz_, j = k % nz_;
    for (const auto& s : kSteps) {
      const int a = i + s[0], b = j + s[1];
      if (!free(a, b)) continue;
      // A knight's move passes two cells: both must be free.
      if ((std::abs(s[0]) == 2 || std::abs(s[1]) == 2) &&
          !(free(i + s[0] / 2, j + s[1] / 2) &&
            free(i + (s[0] + (s[0] > 0) - (s[0] < 0)) / 2, j + (s[1] + (s[1] > 0) - (s[1] < 0)) / 2)))
        continue;
      const double nd = d + cell_m_ * std::hypot(s[0], s[1]);
      const std::size_t n = static_cast<std::size_t>(a) * nz_ + b;
      if (nd < field_m_[n]) field_m_[n] = nd, open.push({nd, static_cast<int>(n)});
    }
  }
  start_m_ = to_goal_m(world_->start_ground());
  for (const VideoRun& r : runs_) {
    std::vector<double> best;
    double so_far = 0;
    for (const auto& q : r.scene.driven) best.push_back(so_far = std::max(so_far, start_m_ - to_goal_m(q.p_m)));
    best_progress_m_.push_back(std::move(best));
  }
}

double GhostStandings::to_goal_m(const GroundPoint& p) const {
  // Bilinear between the four nodes around p, over those that are not in a wall.
  const double u = std::clamp((p.x() - x0_) / cell_m_, 0.0, nx_ - 1.0),
               v = std::clamp((p.y() - z0_) / cell_m_, 0.0, nz_ - 1.0);
  const int i = std::min(static_cast<int>(u), std::max(0, nx_ - 2)),
            j = std::min(static_cast<int>(v), std::max(0, nz_ - 2));
  double sum = 0, weight = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const int ia = std::min(i + a, nx_ - 1), jb = std::min(j + b, nz_ - 1);
      const double f = field_m_[static_cast<std::size_t>(ia) * nz_ + jb];
      const double w = (a ? u - i : 1 - (u - i)) * (b ? v - j : 1 - (v - j));
      if (std::isfinite(f) && w > 0) sum += w * f, weight += w;
    }
  if (weight > 0) return sum / weight;
  return std::max(0.0, (p - world_->goal_ground()).norm() - world_->goal_tolerance_m);  // in a wall or cut off
}

double GhostStandings::progress_at(std::size_t run, double t) const {
  const VideoRun& r = runs_[run];
  if (r.finish_s && t >= *r.finish_s) return start_m_;
  const auto& d = r.scene.driven;
  const auto it = std::upper_bound(d.begin(), d.end(), t, [](double v, const auto& q) { return v < q.t_s; });
  const std::size_t k = static_cast<std::size_t>(it - d.begin());
  if (!along_m_.empty()) {  // a circuit: along the track, interpolated between samples
    const auto& a = along_m_[run];
    if (k == 0) return a.front();
    if (k >= a.size()) return a.back();
    const double f = (t - d[k - 1].t_s) / std::max(1e-12, d[k].t_s - d[k - 1].t_s);
    return a[k - 1] + f * (a[k] - a[k - 1]);
  }
  GroundPoint p = d.back().p_m;
  if (k == 0) {
    p = d.front().p_m;
  } else if (k < d.size()) {
    const double f = (t - d[k - 1].t_s) / std::max(1e-12, d[k].t_s - d[k - 1].t_s);
    p = d[k - 1].p_m + f * (d[k].p_m - d[k - 1].p_m);
  }
  return std::clamp(start_m_ - to_goal_m(p), 0.0, start_m_);
}

double GhostStandings::time_reaching(std::size_t leader, double progress) const {
  const VideoRun& r = runs_[leader];
  const auto& best = best_progress_m_[leader];
  const auto& d = r.scene.driven;
  const auto it = std::lower_bound(best.begin(), best.end(), progress);
  if (it == best.end()) return r.finish_s.value_or(d.back().t_s);
  const std::size_t k = static_cast<std::size_t>(it - best.begin());
  if (k == 0) return d.front().t_s;
  const double f = (progress - best[k - 1]) / std::max(1e-12, best[k] - best[k - 1]);
  return d[k - 1].t_s + f * (d[k].t_s - d[k - 1].t_s);
}

std::vector<Standing> GhostStandings::at(double t) const {
  std::vector<Standing> out;
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    const bool done = runs_[i].finish_s && t >= *runs_[i].finish_s;
    out.push_back({i, done, progress_at(i, t), 0, 0});
  }
  std::stable_sort(out.begin(), out.end(), [&](const Standing& a, const Standing& b) {
    if (a.finished != b.finished) return a.finished;
    if (a.finished) return *runs_[a.run].finish_s < *runs_[b.run].finish_s;
    return a.progress_m > b.progress_m;
  });
  const Standing& lead = out.front();
  for (Standing& s : out) {
    s.gap_m = lead.progress_m - s.progress_m;
    s.gap_s = s.finished ? *runs_[s.run].finish_s - *runs_[lead.run].finish_s
                         : t - std::min(t, time_reaching(lead.run, s.progress_m));
  }
  return out;
}

}  // namespace vehsim
