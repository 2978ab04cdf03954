#include "vehsim/sim/race_io.hpp"

#include "vehsim/core/output_file.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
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

namespace {

/// Shortest decimal text that reads back as exactly `v`.
void append_number(std::string& out, double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  out.append(buf, end);
}

}  // namespace

std::string trajectory_csv(const RaceResult& r) {
  std::string out = "t,x,y,z,vx,vy,vz,ax,ay,az,collisions,ground_y\n";
  for (const StepRecord& s : r.steps) {
    for (const double v : {s.t_s, s.p_m.x(), s.p_m.y(), s.p_m.z(), s.v_mps.x(), s.v_mps.y(), s.v_mps.z(), s.a_mps2.x(),
                           s.a_mps2.y(), s.a_mps2.z()}) {
      append_number(out, v);
      out += ',';
    }
    out += std::to_string(s.collisions);
    out += ',';
    append_number(out, s.ground_y_m);
    out += '\n';
  }
  return out;
}

void write_trajectory_csv(const RaceResult& r, const std::string& path) {
  AtomicFile f(path);
  f.write(trajectory_csv(r));
  f.commit();
}

void write_race_outputs(const RaceResult& r, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir, "--out", "cannot create directory (" + ec.message() + ")");
  // All three written and closed beside their places first, so that any write error leaves the
  // previous run untouched; then renamed into place, summary.json last.
  AtomicFile csv(dir + "/trajectory.csv"), plan(dir + "/plan.json"), summary(dir + "/summary.json");
  csv.write(trajectory_csv(r));
  plan.write(plan_object(r).dump(2) + "\n");
  summary.write(summary_object(r).dump(2) + "\n");
  for (AtomicFile* f : {&csv, &plan, &summary}) f->close();
  for (AtomicFile* f : {&csv, &plan, &summary}) f->commit();
}

}  // namespace vehsim
