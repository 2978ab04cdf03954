#include "vehsim/sim/race_io.hpp"

#include "vehsim/core/output_file.hpp"
#include "vehsim/worlds/track.hpp"

#include <nlohmann/json.hpp>

#include <array>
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
         {"trajectory_hash", r.trajectory_hash},
         {"lower_bound_s", r.lower_bound_s ? json(*r.lower_bound_s) : json(nullptr)},
         {"gap", r.gap() ? json(*r.gap()) : json(nullptr)},
         {"time_plan_s", r.time_split && r.time_split->plan_s ? json(*r.time_split->plan_s) : json(nullptr)},
         {"time_tracking_s", r.time_split ? json(r.time_split->tracking_s) : json(nullptr)},
         {"time_collisions_s", r.time_split ? json(r.time_split->collisions_s) : json(nullptr)}};
  if (r.laps > 0) {
    j["laps"] = r.laps;
    j["lap_times_s"] = r.lap_times_s;
    j["best_lap_s"] = r.best_lap_s() ? json(*r.best_lap_s()) : json(nullptr);
  }
  for (const Metric& m : r.metrics) j[m.name] = m.value;
  return j;
}

/// Shortest decimal text that reads back as exactly `v`.
void append_number(std::string& out, double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  out.append(buf, end);
}

/// `"key": [` then one row of numbers per line, `  ]`: a plan of a million points stays a file a
/// reader can page through, where one number per line would not.
template <class Rows>
void append_rows(std::string& out, const char* key, const Rows& rows) {
  out += "  \"";
  out += key;
  out += "\": [";
  const char* sep = "\n    [";
  for (const auto& row : rows) {
    out += sep;
    const char* comma = "";
    for (const double v : row) {
      out += comma;
      append_number(out, v);
      comma = ", ";
    }
    out += ']';
    sep = ",\n    [";
  }
  out += rows.empty() ? "]" : "\n  ]";
}

std::vector<std::array<double, 2>> rows_of(const Path2& p) {
  std::vector<std::array<double, 2>> rows;
  rows.reserve(p.size());
  for (const GroundPoint& q : p) rows.push_back({q.x(), q.y()});
  return rows;
}

std::string plan_text(const RaceResult& r) {
  std::vector<std::array<double, 7>> knots;
  knots.reserve(r.trajectory.knots().size());
  for (const TrajectorySample& k : r.trajectory.knots())
    knots.push_back({k.t_s, k.p_m.x(), k.p_m.y(), k.v_mps.x(), k.v_mps.y(), k.a_mps2.x(), k.a_mps2.y()});
  const json head{{"frame", "ground plane (x, z), metres; trajectory rows: t_s, x, z, vx, vz, ax, az"},
                  {"world", r.world},
                  {"racer", r.racer},
                  {"vehicle", to_string(r.vehicle)},
                  {"path_length_m", r.path_length_m}};
  std::string out = "{\n";
  for (const char* key : {"frame", "world", "racer", "vehicle", "path_length_m"})
    out += "  \"" + std::string(key) + "\": " + head[key].dump() + ",\n";
  append_rows(out, "path", rows_of(r.planned_path));
  out += ",\n";
  append_rows(out, "racing_line", rows_of(r.racing_line));
  out += ",\n";
  append_rows(out, "trajectory", knots);
  out += "\n}\n";
  return out;
}

}  // namespace

std::string summary_json(const RaceResult& r) { return summary_object(r).dump(); }

std::string summary_json(const RaceResult& r, const std::vector<std::string>& fields, int indent) {
  const json all = summary_object(r);
  json some = json::object();
  for (const std::string& f : fields)
    if (all.contains(f)) some[f] = all[f];
  return some.dump(indent);
}

namespace {

/// The summary's scalar fields, each refused by name when missing or of the wrong type.
class SummaryReader {
 public:
  SummaryReader(const json& j, const std::string& path) : j_(j), path_(path) {}
  const json& at(const char* key, bool (json::*is)() const noexcept, const char* what) const {
    const auto it = j_.find(key);
    if (it == j_.end()) throw InputError(path_, key, "missing");
    if (!((*it).*is)()) throw InputError(path_, key, std::string("expected ") + what + ", got " + it->dump());
    return *it;
  }
  std::string text(const char* key) const { return at(key, &json::is_string, "a string").get<std::string>(); }
  double number(const char* key) const { return at(key, &json::is_number, "a number").get<double>(); }
  std::uint64_t whole(const char* key) const {
    return at(key, &json::is_number_unsigned, "a whole number").get<std::uint64_t>();
  }
  bool flag(const char* key) const { return at(key, &json::is_boolean, "true or false").get<bool>(); }

 private:
  const json& j_;
  const std::string& path_;
};

}  // namespace

/// A circuit race's laps: the laps asked, each lap's time, and the best of them (which must be
/// the least). A race from a start to a goal has none of the three.
void read_laps(const json& j, const std::string& path, RaceResult& r) {
  const auto laps = j.find("laps");
  const auto times = j.find("lap_times_s");
  const auto best = j.find("best_lap_s");
  if (laps == j.end() && times == j.end() && best == j.end()) return;
  if (laps == j.end() || times == j.end() || best == j.end())
    throw InputError(path, laps == j.end() ? "laps" : (times == j.end() ? "lap_times_s" : "best_lap_s"),
                     "missing: a circuit race gives laps, lap_times_s and best_lap_s");
  if (!laps->is_number_unsigned() || laps->get<std::uint64_t>() < 1 || laps->get<std::uint64_t>() > kMaxLaps)
    throw InputError(path, "laps", "expected a whole number from 1 to " + std::to_string(kMaxLaps));
  r.laps = laps->get<int>();
  if (!times->is_array() || times->size() > static_cast<std::size_t>(r.laps))
    throw InputError(path, "lap_times_s", "expected an array of at most `laps` numbers");
  for (const json& t : *times) {
    if (!t.is_number() || !(t.get<double>() > 0)) throw InputError(path, "lap_times_s", "expected positive numbers");
    r.lap_times_s.push_back(t.get<double>());
  }
  const bool consistent =
      r.best_lap_s() ? best->is_number() && best->get<double>() == *r.best_lap_s() : best->is_null();
  if (!consistent) throw InputError(path, "best_lap_s", "must be the least of lap_times_s (null: no lap)");
}

RaceResult parse_summary_json(const std::string& text, const std::string& path) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(path, "(document)", "expected a JSON object");
  const SummaryReader in(j, path);
  RaceResult r;
  r.world = in.text("world");
  r.racer = in.text("racer");
  const std::string vehicle = in.text("vehicle");
  const auto kind = vehicle_kind(vehicle);
  if (!kind) throw InputError(path, "vehicle", "expected \"drone\" or \"car\", got \"" + vehicle + "\"");
  r.vehicle = *kind;
  r.seed = in.whole("seed");
  r.finished = in.flag("finished");
  r.race_time_s = in.number("race_time_s");
  r.planning_time_s = in.number("planning_time_s");
  r.collisions = static_cast<int>(in.whole("collisions"));
  r.retired = in.text("retired");
  r.path_length_m = in.number("path_length_m");
  r.max_speed_mps = in.number("max_speed_mps");
  r.max_accel_mps2 = in.number("max_accel_mps2");
  r.climb_m = in.number("climb_m");
  r.min_ground_clearance_m = in.number("min_ground_clearance_m");
  in.whole("steps");
  r.trajectory_hash = in.text("trajectory_hash");
  if (const auto it = j.find("lower_bound_s"); it != j.end() && !it->is_null()) {
    if (!it->is_number()) throw InputError(path, "lower_bound_s", "expected a number or null, got " + it->dump());
    r.lower_bound_s = it->get<double>();
  }
  for (const char* key : {"gap", "time_plan_s", "time_tracking_s", "time_collisions_s"})
    if (const auto it = j.find(key); it != j.end() && !it->is_null() && !it->is_number())
      throw InputError(path, key, "expected a number or null, got " + it->dump());
  if (const auto it = j.find("time_tracking_s"); it != j.end() && it->is_number()) {
    TimeSplit split;
    split.tracking_s = it->get<double>();
    if (const auto p = j.find("time_plan_s"); p != j.end() && p->is_number()) split.plan_s = p->get<double>();
    if (const auto c = j.find("time_collisions_s"); c != j.end() && c->is_number())
      split.collisions_s = c->get<double>();
    r.time_split = split;
  }
  read_laps(j, path, r);
  RaceResult circuit;
  circuit.laps = 1;
  const json known = summary_object(circuit);
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.contains(it.key())) {
      if (!it->is_number()) throw InputError(path, it.key(), "expected a number (a metric), got " + it->dump());
      r.metrics.push_back({it.key(), it->get<double>()});
    }
  return r;
}
std::string plan_json(const RaceResult& r) { return plan_text(r); }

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
  if (ec) throw InputError(dir, "output directory", "cannot create directory (" + ec.message() + ")");
  // All three written and closed beside their places first, so that any write error leaves the
  // previous run untouched; then renamed into place, summary.json last.
  AtomicFile csv(dir + "/trajectory.csv"), plan(dir + "/plan.json"), summary(dir + "/summary.json");
  csv.write(trajectory_csv(r));
  plan.write(plan_text(r));
  summary.write(summary_object(r).dump(2) + "\n");
  for (AtomicFile* f : {&csv, &plan, &summary}) f->close();
  for (AtomicFile* f : {&csv, &plan, &summary}) f->commit();
}

}  // namespace vehsim
