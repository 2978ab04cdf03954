#include "vehsim/sim/bound.hpp"

#include "vehsim/core/drone.hpp"
#include "vehsim/sim/racer.hpp"
#include "vehsim/sim/simulation.hpp"
#include "vehsim/worlds/shortest_disc_path.hpp"

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

namespace vehsim {

namespace {

constexpr double kStraightRunM = 3000.0;  // the car's full-throttle run: long past its top speed
constexpr double kStraightHalfWidthM = 20.0;

/// Full throttle, wheels straight, every step.
class FullThrottle final : public Controller {
 public:
  Command command(const Observation&) override { return CarCommand{0.0, 1.0, 0.0, 0.0}; }
};

/// Distance covered along the ground by each step of the vehicle's full-throttle run straight
/// ahead from the release, on flat open ground, in Bullet: (time, distance) rows, time rising,
/// until it has covered `length_m` (at most kStraightRunM). Made afresh for each race, with no
/// state shared between threads, so that a sweep that forks a race per run never inherits a
/// lock held by another.
std::vector<std::pair<double, double>> full_throttle_run(const Vehicle& v, double length_m) {
  const double run_m = std::min(length_m, kStraightRunM) + 40;  // the race ends 10 m short of its goal
  char text[512];
  std::snprintf(text, sizeof text,
                R"({"x_low": %g, "x_high": %g, "x_N": 1, "z_low": 0, "z_high": %g, "z_N": 1,
                    "start_pos": {"x": 0, "y": 0, "z": 10}, "goal_pos": {"x": 0, "y": 0, "z": %g},
                    "traversability": [[0.0]]})",
                -kStraightHalfWidthM, kStraightHalfWidthM, run_m + 20, run_m);
  const World straight = parse_course_terrain(text, "full_throttle_run.json");
  FullThrottle throttle;
  SimulationOptions so;
  so.collision_penalty = false;
  so.give_up_s = rules::kMaxGiveUpS;
  const RaceResult run = drive(straight, v, throttle, so);
  std::vector<std::pair<double, double>> out;
  const Eigen::Vector3d& p0 = run.steps.front().p_m;
  for (const StepRecord& s : run.steps) out.push_back({s.t_s, std::hypot(s.p_m.x() - p0.x(), s.p_m.z() - p0.z())});
  return out;
}

/// When the run has covered `distance_m`, interpolated between steps; past its end, at the
/// fastest speed it reached (a car at top speed goes no faster on flat ground).
double time_to_cover(const std::vector<std::pair<double, double>>& run, double distance_m) {
  double top_mps = 0;
  for (std::size_t k = 1; k < run.size(); ++k) {
    const auto& [t0, d0] = run[k - 1];
    const auto& [t1, d1] = run[k];
    top_mps = std::max(top_mps, (d1 - d0) / (t1 - t0));
    if (d1 >= distance_m) return t0 + (t1 - t0) * (distance_m - d0) / std::max(d1 - d0, 1e-12);
  }
  return run.back().first + (distance_m - run.back().second) / std::max(top_mps, 1e-9);
}

}  // namespace

RaceBound race_bound(const World& w, const Vehicle& v) {
  RaceBound b;
  const bool drone = v.kind() == VehicleKind::kDrone;
  if (!drone && w.has_heightfield) {
    b.assumes = "no bound for the car over a heightfield: a downhill can beat its run on flat ground";
    return b;
  }
  if (w.walls.size() > kMaxBoundWalls) {
    b.assumes = "no bound: the world has more than " + std::to_string(kMaxBoundWalls) + " walls";
    return b;
  }
  const RaceRegion region = race_region(w, v);
  const DiscPath path = shortest_disc_path(w.walls, v.footprint_radius_m(), region.start.position(), region.goal);
  if (!path.found) {
    b.assumes = "no bound: no way for the vehicle's disc from the start into the goal region";
    return b;
  }
  b.path_m = path.length_m;
  char buf[240];
  if (!drone) {
    b.lower_bound_s = time_to_cover(full_throttle_run(v, path.length_m), path.length_m);
    std::snprintf(buf, sizeof buf,
                  "the exact shortest path of a %.2f m disc into the goal region (%.1f m), driven by the car's own "
                  "full-throttle run straight ahead from the release, in Bullet; turns and braking free",
                  v.footprint_radius_m(), path.length_m);
    b.assumes = buf;
    return b;
  }
  const DroneParams drone_limits;
  b.lower_bound_s = least_time_s(path.length_m, drone_limits.max_speed_mps, drone_limits.max_accel_mps2);
  std::snprintf(buf, sizeof buf,
                "the exact shortest path of a %.2f m disc into the goal region (%.1f m), flown from rest at %.0f m/s "
                "and %.0f m/s^2 with turns free%s",
                v.footprint_radius_m(), path.length_m, drone_limits.max_speed_mps, drone_limits.max_accel_mps2,
                w.has_heightfield ? "; over the heightfield, its ground track" : "");
  b.assumes = buf;
  return b;
}

}  // namespace vehsim
