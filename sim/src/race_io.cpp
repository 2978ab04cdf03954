#include "vehsim/sim/race_io.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace vehsim {

using nlohmann::json;

json summary_json(const RaceResult& r) {
  json j{{"world", r.world},
         {"vehicle", r.vehicle},
         {"seed", r.seed},
         {"finished", r.finished},
         {"race_time_s", r.race_time_s},
         {"planning_time_s", r.planning_time_s},
         {"collisions", r.collisions},
         {"path_length_m", r.path_length_m},
         {"max_speed_mps", r.max_speed_mps},
         {"max_accel_mps2", r.max_accel_mps2},
         {"steps", r.steps.empty() ? 0 : r.steps.size() - 1},
         {"trajectory_hash", r.trajectory_hash}};
  if (r.vehicle == "car") {
    j["min_turn_radius_m"] = r.min_turn_radius_m;
    j["reversing_s"] = r.reversing_s;
  }
  return j;
}

namespace {
json points(const Path2& p) {
  json a = json::array();
  for (const GroundPoint& q : p) a.push_back({q.x(), q.y()});
  return a;
}
}  // namespace

json plan_json(const RaceResult& r) {
  json knots = json::array();
  for (const TrajectorySample& k : r.trajectory.knots())
    knots.push_back({k.t_s, k.p_m.x(), k.p_m.y(), k.v_mps.x(), k.v_mps.y(), k.a_mps2.x(), k.a_mps2.y()});
  return json{{"frame", "ground plane (x, z), metres; trajectory rows: t_s, x, z, vx, vz, ax, az"},
              {"world", r.world},
              {"vehicle", r.vehicle},
              {"path_length_m", r.path_length_m},
              {"path", points(r.planned_path)},
              {"racing_line", points(r.racing_line)},
              {"trajectory", knots}};
}

void write_trajectory_csv(const RaceResult& r, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  std::fprintf(f, "t,x,y,z,vx,vy,vz,ax,ay,az,collisions\n");
  for (const StepRecord& s : r.steps)
    std::fprintf(f, "%.2f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", s.t_s, s.p_m.x(), s.p_m.y(),
                 s.p_m.z(), s.v_mps.x(), s.v_mps.y(), s.v_mps.z(), s.a_mps2.x(), s.a_mps2.y(), s.a_mps2.z(),
                 s.collisions);
  std::fclose(f);
}

void write_race_outputs(const RaceResult& r, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create directory (" + ec.message() + ")");
  write_trajectory_csv(r, dir + "/trajectory.csv");
  auto dump = [&](const json& j, const std::string& name) {
    std::ofstream out(dir + "/" + name);
    if (!out) throw std::runtime_error(dir + "/" + name + ": cannot open for writing");
    out << j.dump(2) << "\n";
  };
  dump(plan_json(r), "plan.json");
  dump(summary_json(r), "summary.json");
}

}  // namespace vehsim
