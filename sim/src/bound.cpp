#include "vehsim/sim/bound.hpp"

#include "vehsim/core/rules.hpp"
#include "vehsim/sim/racer.hpp"
#include "vehsim/sim/simulation.hpp"
#include "vehsim/worlds/shortest_disc_path.hpp"
#include "vehsim/worlds/track.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace vehsim {

namespace {

constexpr double kStraightHalfWidthM = 20.0;  // the open ground of the full-throttle run
constexpr double kRunPastGoalM = 40.0;        // the run ends 10 m short of its goal: drive past it
constexpr double kEnergyStepM = 0.05;         // least_time_by_energy_s()'s integration step
constexpr long kMaxEnergySteps = 2'000'000;

/// Ground height the bound counts a car's drop from: the release (kReleaseHeightM above the
/// start) to the lowest ground, each widened by the vehicle's centre slack.
double deepest_drop_m(const World& w, const VehicleLimits& m) {
  const double release_m = w.start_m.y() + rules::kReleaseHeightM + m.centre_slack_m;
  return std::max(0.0, release_m - (w.ground.min_height_m() - m.centre_slack_m));
}

std::string disc_path_words(const Vehicle& v, const DiscPath& path) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s shortest path of a %.2f m disc into the goal region (%.1f m%s)",
                path.exact ? "the exact" : "a path no longer than the", v.footprint_radius_m(), path.length_m,
                path.exact ? "" : ", the search cut short among many walls");
  return buf;
}

/// The drone's bound: its ground track timed at its limits, from rest.
void time_flight(const World& w, const VehicleLimits& m, RaceBound& b) {
  b.lower_bound_s = least_time_s(b.path_m, m.max_speed_mps, m.max_drive_accel_mps2);
  char buf[200];
  std::snprintf(buf, sizeof buf, ", flown from rest at %.0f m/s and %.0f m/s^2 with turns free%s", m.max_speed_mps,
                m.max_drive_accel_mps2, w.has_heightfield ? "; over the heightfield, its ground track" : "");
  b.assumes += buf;
}

/// The car's bound: on flat ground its own full-throttle run; over a heightfield, by energy.
void time_drive(const World& w, const Vehicle& v, const VehicleLimits& m, RaceBound& b) {
  char buf[320];
  if (!w.has_heightfield || w.ground.flat()) {
    b.lower_bound_s = full_throttle_run(v, b.path_m).time_to_cover_s(b.path_m, m.max_speed_mps);
    b.assumes +=
        ", driven by the car's own full-throttle run straight ahead from the release, in Bullet; turns "
        "and braking free";
    return;
  }
  const double drop_m = deepest_drop_m(w, m);
  b.lower_bound_s = least_time_by_energy_s(b.path_m, m, drop_m);
  std::snprintf(buf, sizeof buf,
                ", driven with all the energy its engine (%.2f m/s^2), its downforce and a %.1f m drop to the lowest "
                "ground could give it, under its %.1f m/s cap; turns, braking, drag and the climbs free",
                m.max_drive_accel_mps2, drop_m, m.max_speed_mps);
  b.assumes += buf;
}

/// The shortest path of the vehicle's disc from the start into the goal region, into b;
/// false (with b saying why) where there is none.
bool shortest_path_bound(const World& w, const Vehicle& v, RaceBound& b) {
  const RaceRegion region = race_region(w, v);
  const DiscPath path = shortest_disc_path(w.walls, v.footprint_radius_m(), region.start.position(), region.goal);
  if (!path.found) {
    b.assumes = "no bound: no way for the vehicle's disc from the start into the goal region";
    return false;
  }
  b.path_m = path.length_m;
  b.path_exact = path.exact;
  b.assumes = disc_path_words(v, path);
  return true;
}

void mix(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 1099511628211ULL;
}
void mix(std::uint64_t& h, double x) { mix(h, &x, sizeof x); }

}  // namespace

double StraightRun::time_to_cover_s(double length_m, double max_speed_mps) const {
  double top_mps = 0;
  for (std::size_t k = 1; k < t_s.size(); ++k) {
    const double d0 = distance_m[k - 1], d1 = distance_m[k];
    top_mps = std::max(top_mps, (d1 - d0) / (t_s[k] - t_s[k - 1]));
    if (d1 >= length_m) return t_s[k - 1] + (t_s[k] - t_s[k - 1]) * (length_m - d0) / std::max(d1 - d0, 1e-12);
  }
  if (t_s.empty()) return 0;
  return t_s.back() + (length_m - distance_m.back()) / std::max({top_mps, max_speed_mps, 1e-9});
}

StraightRun full_throttle_run(const Vehicle& v, double length_m) {
  const double run_m = std::min(length_m, kMaxStraightRunM) + kRunPastGoalM;
  const World straight = open_ground(-kStraightHalfWidthM, kStraightHalfWidthM, 0, run_m + 20, {0, 10}, {0, run_m});
  FullThrottle throttle;
  SimulationOptions so;
  so.collision_penalty = false;
  so.give_up_s = rules::kMaxGiveUpS;
  const RaceResult run = drive(straight, v, throttle, so);
  StraightRun out;
  const Eigen::Vector3d& p0 = run.steps.front().p_m;
  for (const StepRecord& s : run.steps) {
    out.t_s.push_back(s.t_s);
    out.distance_m.push_back(std::hypot(s.p_m.x() - p0.x(), s.p_m.z() - p0.z()));
  }
  return out;
}

double least_time_by_energy_s(double length_m, const VehicleLimits& m, double drop_m) {
  if (!std::isfinite(m.max_drive_accel_mps2) || !std::isfinite(m.max_speed_mps) || !std::isfinite(m.speed_work_per_s))
    return 0;
  const double a = m.max_drive_accel_mps2, q = m.speed_work_per_s;
  const double h = std::max(kEnergyStepM, length_m / kMaxEnergySteps);
  // Implicit Euler on W: dW/ds grows with W, so each step's slope at its end overestimates W at
  // the step's end, and W, convex in s, lies under the chord to it. On the chord the time is
  // exact, ds (sqrt(2 W1) - sqrt(2 W0)) / (W1 - W0); the cap can only lengthen it.
  double energy = rules::kGravityMps2 * std::max(0.0, drop_m), t = 0;
  for (double s = 0; s < length_m;) {
    const double ds = std::min(h, length_m - s);
    const double b = ds * q * std::sqrt(2.0), root = (b + std::sqrt(b * b + 4 * (energy + ds * a))) / 2;
    const double next = root * root;
    const double on_chord = ds * (std::sqrt(2 * next) - std::sqrt(2 * energy)) / std::max(next - energy, 1e-300);
    t += std::max(on_chord, ds / m.max_speed_mps);
    energy = next;
    s += ds;
  }
  return std::max(0.0, t - rules::kStepS);
}

RaceBound race_bound(const World& w, const Vehicle& v) {
  // What this reads of the world, bound_fingerprint() hashes.
  RaceBound b;
  const VehicleLimits m = v.vehicle_limits();
  if (!std::isfinite(m.max_speed_mps) || !std::isfinite(m.max_drive_accel_mps2)) {
    b.assumes = "no bound: the vehicle states no limits to its speed and acceleration";
    return b;
  }
  if (w.is_circuit()) {
    b.path_m = least_laps_distance_m(*w.track, w.laps, v.footprint_radius_m());
    b.path_exact = false;
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the %d laps' chain of least distances between the walled cross-sections and the gates in order, "
                  "%.2f m inside the barriers (%.1f m)",
                  w.laps, v.footprint_radius_m(), b.path_m);
    b.assumes = buf;
  } else if (!shortest_path_bound(w, v, b)) {
    return b;
  }
  if (m.moved_by_gravity)
    time_drive(w, v, m, b);
  else
    time_flight(w, m, b);
  return b;
}

std::uint64_t bound_fingerprint(const World& w) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const Box2& b : w.walls)
    for (const double x : {b.min_m.x(), b.min_m.y(), b.max_m.x(), b.max_m.y()}) mix(h, x);
  for (int k = 0; k < 3; ++k) mix(h, w.start_m[k]), mix(h, w.goal_m[k]);
  mix(h, w.goal_tolerance_m);
  mix(h, w.has_heightfield ? 1.0 : 0.0);
  mix(h, w.ground.min_height_m());
  mix(h, w.ground.max_height_m());
  mix(h, ground_height_m(w, w.goal_ground()));
  mix(h, static_cast<double>(w.walls.size()));
  if (w.is_circuit()) {
    for (const TrackGate& g : w.track->gates)
      for (const double x : {g.left_m.x(), g.left_m.y(), g.right_m.x(), g.right_m.y()}) mix(h, x);
    mix(h, static_cast<double>(w.laps));
  }
  return h;
}

RaceBound BoundCache::get(const World& w, const Vehicle& v) {
  const Key key{bound_fingerprint(w), &v};
  {
    const std::lock_guard<std::mutex> hold(mutex_);
    if (const auto it = bounds_.find(key); it != bounds_.end()) return it->second;
  }
  RaceBound b = race_bound(w, v);
  const std::lock_guard<std::mutex> hold(mutex_);
  ++computed_;
  if (bounds_.size() >= max_bounds_) bounds_.clear();
  return bounds_.emplace(key, std::move(b)).first->second;
}

std::size_t BoundCache::computed() const {
  const std::lock_guard<std::mutex> hold(mutex_);
  return computed_;
}

}  // namespace vehsim
