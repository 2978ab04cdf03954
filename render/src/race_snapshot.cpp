#include "vehsim/render/race_snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vehsim {

SnapshotScene race_scene(const World& w, const RaceResult& r) {
  SnapshotScene s;
  s.world = &w;
  const char* outcome = r.finished ? "FINISHED IN" : !r.retired.empty() ? "RETIRED AT" : "DNF AT";
  char title[200];
  if (r.laps > 0 && r.finished)
    std::snprintf(title, sizeof title, "%s  %s  %d LAPS IN %.2f S  BEST LAP %.2f S  %d COLLISIONS", r.world.c_str(),
                  r.racer.c_str(), r.laps, r.race_time_s, *r.best_lap_s(), r.collisions);
  else if (r.laps > 0)
    std::snprintf(title, sizeof title, "%s  %s  %s %.2f S ON LAP %zu OF %d  %d COLLISIONS", r.world.c_str(),
                  r.racer.c_str(), outcome, r.end_time_s(), std::min<std::size_t>(r.lap_times_s.size() + 1, r.laps),
                  r.laps, r.collisions);
  else
    std::snprintf(title, sizeof title, "%s  %s  %s %.2f S  %d COLLISIONS", r.world.c_str(), r.racer.c_str(), outcome,
                  r.end_time_s(), r.collisions);
  s.title = title;
  s.laps = r.laps;
  for (const double lap : r.lap_times_s) s.lap_end_s.push_back((s.lap_end_s.empty() ? 0.0 : s.lap_end_s.back()) + lap);
  s.vehicle = r.vehicle;
  s.goal_radius_m = w.goal_tolerance_m;
  s.planned_path = r.planned_path;
  for (const StepRecord& st : r.steps)
    s.driven.push_back({st.t_s,
                        {st.p_m.x(), st.p_m.z()},
                        std::hypot(st.v_mps.x(), st.v_mps.z()),
                        std::atan2(st.v_mps.z(), st.v_mps.x()),
                        st.p_m.y(),
                        st.collisions});
  for (const auto& c : r.collision_points_m) s.collisions_m.push_back({c.x(), c.z()});
  return s;
}

VideoRun race_video_run(const World& w, const RaceResult& r) {
  VideoRun run{race_scene(w, r), r.racer, std::nullopt};
  char title[160];
  std::snprintf(title, sizeof title, "%s  %s  SEED %llu", r.world.c_str(), r.racer.c_str(),
                static_cast<unsigned long long>(r.seed));
  run.scene.title = title;
  if (!r.racing_line.empty()) run.scene.planned_path = r.racing_line;  // the line the vehicle follows
  if (r.finished) run.finish_s = r.race_time_s;
  return run;
}

}  // namespace vehsim
