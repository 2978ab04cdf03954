#include "vehsim/sim/race_io.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace vehsim {

using nlohmann::json;

namespace {

json summary_object(const RaceResult& r) {
  json j{{"world", r.world},
         {"racer", r.racer},
         {"vehicle", to_string(r.vehicle)},
         {"seed", r.seed},
         {"finished", r.finished},
         {"race_time_s", r.race_time_s},
         {"planning_time_s", r.planning_time_s},
         {"collisions", r.collisions},
         {"retired", r.retired},
         {"path_length_m", r.path_length_m},
         {"max_speed_mps", r.max_speed_mps},
         {"max_accel_mps2", r.max_accel_mps2},
         {"climb_m", r.climb_m},
         {"min_ground_clearance_m", r.min_ground_clearance_m},
         {"steps", r.steps.empty() ? 0 : r.steps.size() - 1},
         {"trajectory_hash", r.trajectory_hash}};
  for (const Metric& m : r.metrics) j[m.name] = m.value;
  return j;
}

json points(const Path2& p) {
  json a = json::array();
  for (const GroundPoint& q : p) a.push_back({q.x(), q.y()});
  return a;
}

json plan_object(const RaceResult& r) {
  json knots = json::array();
  for (const TrajectorySample& k : r.trajectory.knots())
    knots.push_back({k.t_s, k.p_m.x(), k.p_m.y(), k.v_mps.x(), k.v_mps.y(), k.a_mps2.x(), k.a_mps2.y()});
  return json{{"frame", "ground plane (x, z), metres; trajectory rows: t_s, x, z, vx, vz, ax, az"},
              {"world", r.world},
              {"racer", r.racer},
              {"vehicle", to_string(r.vehicle)},
              {"path_length_m", r.path_length_m},
              {"path", points(r.planned_path)},
              {"racing_line", points(r.racing_line)},
              {"trajectory", knots}};
}

}  // namespace

std::string summary_json(const RaceResult& r) { return summary_object(r).dump(); }
std::string plan_json(const RaceResult& r) { return plan_object(r).dump(2); }

void write_trajectory_csv(const RaceResult& r, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  std::fprintf(f, "t,x,y,z,vx,vy,vz,ax,ay,az,collisions,ground_y\n");
  for (const StepRecord& s : r.steps)
    std::fprintf(f, "%.2f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g\n", s.t_s, s.p_m.x(),
                 s.p_m.y(), s.p_m.z(), s.v_mps.x(), s.v_mps.y(), s.v_mps.z(), s.a_mps2.x(), s.a_mps2.y(), s.a_mps2.z(),
                 s.collisions, s.ground_y_m);
  std::fclose(f);
}

void write_race_outputs(const RaceResult& r, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create directory (" + ec.message() + ")");
  write_trajectory_csv(r, dir + "/trajectory.csv");
  auto dump = [&](const std::string& text, const std::string& name) {
    std::ofstream out(dir + "/" + name);
    if (!out) throw std::runtime_error(dir + "/" + name + ": cannot open for writing");
    out << text << "\n";
  };
  dump(plan_object(r).dump(2), "plan.json");
  dump(summary_object(r).dump(2), "summary.json");
}

}  // namespace vehsim
