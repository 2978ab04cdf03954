// The car's distance-only lower bound on each course terrain: its full-throttle run straight ahead
// from the release (the drop to the ground included), simulated in Bullet on a flat world without
// walls, and the time it needs to cover the terrain's exact shortest car distance to the goal
// region (course.md; a 1.2 m disc, 10 m goal radius). Turns, braking and the walls are not
// counted, so every real race on that terrain is slower; the table sets the car's race time
// beside it.
//   vehsim_car_bound   (prints a Markdown table)
#include "open_ground.hpp"

#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/racer.hpp"
#include "vehsim/sim/simulation.hpp"
#include "vehsim/worlds/course_reference.hpp"
#include "vehsim/worlds/world.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace vehsim;

constexpr double kStraightLengthM = 1500.0;  // longer than any course terrain's shortest car path
constexpr double kStraightHalfWidthM = 20.0;

/// A flat world without walls, the start at one end (the car faces +z) and the goal at the other.
World straight_world() {
  return bench::open_ground(-kStraightHalfWidthM, kStraightHalfWidthM, 0, kStraightLengthM, {0, 10},
                            {0, kStraightLengthM - 10});
}

/// Time at which the run has covered `distance_m` in the ground plane (interpolated between
/// steps); NAN if it never does.
double time_to_cover(const RaceResult& run, double distance_m) {
  const Eigen::Vector3d& p0 = run.steps.front().p_m;
  double prev_t = 0, prev_d = 0;
  for (const StepRecord& s : run.steps) {
    const double d = std::hypot(s.p_m.x() - p0.x(), s.p_m.z() - p0.z());
    if (d >= distance_m) return prev_t + (s.t_s - prev_t) * (distance_m - prev_d) / std::max(d - prev_d, 1e-12);
    prev_t = s.t_s;
    prev_d = d;
  }
  return NAN;
}

}  // namespace

int main() {
  const auto car = make_car_racer();
  const World straight = straight_world();
  bench::FullThrottle throttle;
  SimulationOptions so;
  so.collision_penalty = false;
  const RaceResult run = drive(straight, car->vehicle(), throttle, so);
  std::printf("| terrain | shortest car path m | bound s | car race s | race / bound |\n|---|---:|---:|---:|---:|\n");
  for (const char* letter : {"A", "B", "C", "D", "E"}) {
    const World w = load_world(std::string(VEHSIM_WORLDS_DIR) + "/terrain" + letter + ".json");
    const CourseReference ref = *course_reference(w.name);
    const double bound_s = time_to_cover(run, ref.car_shortest_path_m);
    const RaceResult race = run_race(w, *car, RaceOptions{});
    std::printf("| %s | %.1f | %.2f | %.2f | %.3f |\n", letter, ref.car_shortest_path_m, bound_s, race.race_time_s,
                race.race_time_s / bound_s);
  }
  std::printf(
      "\nThe straight run at full throttle (from the release):\n\n| t s | ground speed m/s | distance m "
      "|\n|---:|---:|---:|\n");
  const Eigen::Vector3d& p0 = run.steps.front().p_m;
  for (const StepRecord& s : run.steps) {
    const double t = s.t_s;
    if (std::abs(t - std::round(t)) > 1e-9 || (std::lround(t) % 2 != 0 && t > 1.5)) continue;  // 0, 1, 2, 4, 6, ... s
    std::printf("| %.0f | %.1f | %.1f |\n", t, std::hypot(s.v_mps.x(), s.v_mps.z()),
                std::hypot(s.p_m.x() - p0.x(), s.p_m.z() - p0.z()));
  }
  return 0;
}
