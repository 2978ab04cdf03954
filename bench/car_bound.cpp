// The car's distance-only lower bound on each course terrain: its full-throttle run straight ahead
// from the release (the drop to the ground included), simulated in Bullet on a flat world without
// walls (full_throttle_run()), and the time it needs to cover the terrain's exact shortest car distance to the goal
// region (course.md; a 1.2 m disc, 10 m goal radius). Turns, braking and the walls are not
// counted, so every real race on that terrain is slower; the table sets the car's race time
// beside it.
//   vehsim_car_bound   (prints a Markdown table)
#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/bound.hpp"
#include "vehsim/sim/racer.hpp"
#include "vehsim/worlds/course_reference.hpp"
#include "vehsim/worlds/world.hpp"

#include <cmath>
#include <cstdio>
#include <string>

int main() {
  using namespace vehsim;
  const auto car = make_car_racer();
  const StraightRun run = full_throttle_run(car->vehicle());
  std::printf("| terrain | shortest car path m | bound s | car race s | race / bound |\n|---|---:|---:|---:|---:|\n");
  for (const char* letter : {"A", "B", "C", "D", "E"}) {
    const World w = load_world(std::string(VEHSIM_WORLDS_DIR) + "/terrain" + letter + ".json");
    const CourseReference ref = *course_reference(w.name);
    const double bound_s = run.time_to_cover_s(ref.car_shortest_path_m);
    const RaceResult race = run_race(w, *car, RaceOptions{});
    std::printf("| %s | %.1f | %.2f | %.2f | %.3f |\n", letter, ref.car_shortest_path_m, bound_s, race.race_time_s,
                race.race_time_s / bound_s);
  }
  std::printf(
      "\nThe straight run at full throttle (from the release):\n\n| t s | ground speed m/s | distance m "
      "|\n|---:|---:|---:|\n");
  for (std::size_t k = 1; k < run.t_s.size(); ++k) {
    const double t = run.t_s[k];
    if (std::abs(t - std::round(t)) > 1e-9 || (std::lround(t) % 2 != 0 && t > 1.5)) continue;  // 0, 1, 2, 4, 6, ... s
    if (run.distance_m[k] > 1500) break;
    std::printf("| %.0f | %.1f | %.1f |\n", t, (run.distance_m[k] - run.distance_m[k - 1]) / (t - run.t_s[k - 1]),
                run.distance_m[k]);
  }
  return 0;
}
