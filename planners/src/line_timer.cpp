#include "vehsim/planners/line_timer.hpp"

#include "speed_law.hpp"

#include <algorithm>
#include <stdexcept>

namespace vehsim {

namespace {
constexpr std::size_t kBlock = 64;  // segment times are summed in blocks of this many
}  // namespace

struct LineTimer::State {
  Path2 p;
  MotionLimits lim;
  GoalDisc goal;
  // Per point: curvature, its speed cap, the forward pass, the final profile; per segment: length
  // and time; per block of segments: the sum of their times. `entry`: first point in the goal.
  std::vector<double> kappa, cap, fwd, v, ds, dt, block;
  std::size_t entry = 0;
  // What the last move overwrote, for undo(): every number (its slot and old value), the points
  // and the entry.
  struct Overwritten {
    double* slot;
    double value;
  };
  std::vector<Overwritten> journal;
  std::size_t journal_first = 0, journal_entry = 0;
  Path2 journal_points;
  bool journal_valid = false;  // a move is open to undo(): its overwrites are being recorded

  void set(double& slot, double value) {
    if (journal_valid) journal.push_back({&slot, slot});
    slot = value;
  }

  std::size_t n() const { return p.size(); }
  /// Recomputes everything moved points [a, b) change; `full` compares with nothing (the start).
  std::size_t retime(std::size_t a, std::size_t b, bool full);
  void update_entry(std::size_t a, std::size_t b, bool full);
  double time_before(std::size_t point) const;
};

std::size_t LineTimer::State::retime(std::size_t a, std::size_t b, bool full) {
  using namespace speed_law;
  const std::size_t last = n() - 1;
  // Segment lengths and curvatures next to the moved points.
  const std::size_t dlo = a > 0 ? a - 1 : 0, dhi = std::min(b, last);  // segments [dlo, dhi)
  for (std::size_t i = dlo; i < dhi; ++i) set(ds[i], (p[i + 1] - p[i]).norm());
  std::size_t klo = std::max<std::size_t>(1, a > 0 ? a - 1 : 0), khi = std::min(last - 1, b);  // points [klo, khi]
  for (std::size_t i = klo; i <= khi; ++i) set(kappa[i], curvature_at(p, i));
  if (klo == 1) set(kappa[0], kappa[1]), klo = 0;  // the ends take their neighbour's, as curvature()
  if (khi == last - 1) set(kappa[last], kappa[last - 1]), khi = last;
  for (std::size_t i = klo; i <= khi; ++i) set(cap[i], curvature_cap_mps(kappa[i], lim));
  // Forward pass from the first speed these change, until it meets its previous speeds again.
  std::size_t work = 0;
  const std::size_t f0 = std::min(klo, dlo + 1), f1 = std::min(last, std::max(khi, dhi) + 1);
  std::size_t fend = n();
  for (std::size_t i = f0; i <= last; ++i, ++work) {
    const double now =
        i == 0 ? std::min(cap[0], 0.0) : std::min(cap[i], accelerated_mps(fwd[i - 1], kappa[i - 1], ds[i - 1], lim));
    if (!full && i > f1 && now == fwd[i]) {
      fend = i;
      break;
    }
    set(fwd[i], now);
  }
  // Backward pass from the last forward speed that changed, likewise.
  const std::size_t top = fend == n() ? last : fend - 1;
  const std::size_t b0 = std::min({f0, klo > 0 ? klo - 1 : 0, dlo});
  std::size_t vlo = 0;
  for (std::size_t i = top + 1; i-- > 0; ++work) {
    const double now = i == last ? fwd[last] : std::min(fwd[i], braked_mps(v[i + 1], kappa[i + 1], ds[i], lim));
    if (!full && i < b0 && now == v[i]) {
      vlo = i + 1;
      break;
    }
    set(v[i], now);
  }
  // Segment times where a speed or a length changed, and their blocks' sums.
  const std::size_t tlo = std::min(vlo > 0 ? vlo - 1 : 0, dlo), thi = std::min(last, std::max(top + 1, dhi));
  for (std::size_t i = tlo; i < thi; ++i) set(dt[i], segment_time_s(ds[i], v[i], v[i + 1]));
  for (std::size_t k = tlo / kBlock; k * kBlock < thi; ++k) {
    double sum = 0;
    for (std::size_t i = k * kBlock; i < std::min(dt.size(), (k + 1) * kBlock); ++i) sum += dt[i];
    set(block[k], sum);
  }
  update_entry(a, b, full);
  return work;
}

void LineTimer::State::update_entry(std::size_t a, std::size_t b, bool full) {
  if (full) a = 0, b = n(), entry = n();
  if (entry < a) return;  // an earlier point, not moved, is still the first inside
  for (std::size_t i = a; i < b; ++i)
    if (goal.contains(p[i])) {
      entry = i;
      return;
    }
  if (entry >= b) return;  // the first inside lay after the moved points and still does
  entry = n();
  for (std::size_t i = b; i < n(); ++i)
    if (goal.contains(p[i])) {
      entry = i;
      return;
    }
}

double LineTimer::State::time_before(std::size_t point) const {
  double t = 0;
  const std::size_t whole = point / kBlock;
  for (std::size_t k = 0; k < whole; ++k) t += block[k];
  for (std::size_t i = whole * kBlock; i < point; ++i) t += dt[i];
  return t;
}

LineTimer::LineTimer(Path2 line, const MotionLimits& limits, const GoalDisc& goal) : s_(std::make_unique<State>()) {
  State& s = *s_;
  s.p = std::move(line);
  s.lim = limits;
  s.goal = goal;
  const std::size_t n = s.n();
  s.kappa.assign(n, 0.0);
  s.cap.assign(n, 0.0);
  s.fwd.assign(n, 0.0);
  s.v.assign(n, 0.0);
  s.ds.assign(n > 0 ? n - 1 : 0, 0.0);
  s.dt.assign(s.ds.size(), 0.0);
  s.block.assign((s.dt.size() + kBlock - 1) / kBlock, 0.0);
  if (n >= 3) s.retime(0, n, true);  // shorter lines are timed whole when asked
}

LineTimer::LineTimer(const LineTimer& o) : s_(std::make_unique<State>(*o.s_)) { s_->journal_valid = false; }
LineTimer& LineTimer::operator=(const LineTimer& o) {
  if (this != &o) {
    *s_ = *o.s_;
    s_->journal_valid = false;  // its slots point into the other timer
  }
  return *this;
}
LineTimer::~LineTimer() = default;

const Path2& LineTimer::line() const { return s_->p; }

double LineTimer::time_to_goal_s() const {
  const State& s = *s_;
  const std::size_t n = s.n();
  if (n < 3) return vehsim::time_to_goal_s(time_parameterize(s.p, s.lim), s.goal);
  if (s.entry == 0) return 0.0;
  if (s.entry == n) return s.time_before(n - 1);
  const double f = entry_fraction(s.p[s.entry - 1], s.p[s.entry], s.goal);
  return s.time_before(s.entry - 1) + f * s.dt[s.entry - 1];
}

std::size_t LineTimer::move(std::size_t first, std::span<const GroundPoint> points) {
  State& s = *s_;
  if (first > s.n() || points.size() > s.n() - first) throw std::out_of_range("LineTimer::move: past the line's end");
  if (points.empty()) return 0;
  const auto at = s.p.begin() + static_cast<std::ptrdiff_t>(first);
  s.journal.clear();
  s.journal_points.assign(at, at + static_cast<std::ptrdiff_t>(points.size()));
  s.journal_first = first;
  s.journal_entry = s.entry;
  s.journal_valid = true;
  std::copy(points.begin(), points.end(), at);
  if (s.n() < 3) return 0;
  return s.retime(first, first + points.size(), false);
}

void LineTimer::undo() {
  State& s = *s_;
  if (!s.journal_valid) throw std::logic_error("LineTimer::undo: no move to undo");
  for (auto it = s.journal.rbegin(); it != s.journal.rend(); ++it) *it->slot = it->value;
  std::copy(s.journal_points.begin(), s.journal_points.end(),
            s.p.begin() + static_cast<std::ptrdiff_t>(s.journal_first));
  s.entry = s.journal_entry;
  s.journal.clear();
  s.journal_valid = false;
}

}  // namespace vehsim
