#include "vehsim/sim/baseline.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace vehsim {

using nlohmann::json;

Baseline read_baseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "file", "cannot open for reading");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception&) {
    throw InputError(path, "(document)", "not valid JSON");
  }
  Baseline b;
  try {
    if (doc.contains("tolerance")) b.tolerance = doc.at("tolerance").get<double>();
    const json& runs = doc.at("runs");
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const json& r = runs[k];
      BaselineRun run;
      run.world = r.at("world").get<std::string>();
      run.vehicle = r.at("vehicle").get<std::string>();
      run.racer = r.contains("racer") ? r.at("racer").get<std::string>() : run.vehicle;
      run.seed = r.at("seed").get<std::uint64_t>();
      run.finished = r.at("finished").get<bool>();
      run.race_time_s = r.at("race_time_s").get<double>();
      run.collisions = r.at("collisions").get<int>();
      run.path_length_m = r.at("path_length_m").get<double>();
      run.trajectory_hash = r.at("trajectory_hash").get<std::string>();
      b.runs.push_back(run);
    }
  } catch (const json::exception& e) {
    throw InputError(path, "runs", std::string("malformed baseline (") + e.what() + ")");
  }
  if (!(b.tolerance >= 0) || !std::isfinite(b.tolerance)) throw InputError(path, "tolerance", "must be >= 0");
  return b;
}

void write_baseline(const Baseline& b, const std::string& path) {
  json runs = json::array();
  for (const BaselineRun& r : b.runs)
    runs.push_back({{"world", r.world},
                    {"racer", r.racer},
                    {"vehicle", r.vehicle},
                    {"seed", r.seed},
                    {"finished", r.finished},
                    {"race_time_s", r.race_time_s},
                    {"collisions", r.collisions},
                    {"path_length_m", r.path_length_m},
                    {"trajectory_hash", r.trajectory_hash}});
  std::ofstream out(path);
  if (!out) throw InputError(path, "file", "cannot open for writing");
  out << json{{"tolerance", b.tolerance}, {"runs", runs}}.dump(2) << "\n";
}

BaselineRun baseline_run(const RaceResult& r) {
  return {r.world,       r.racer,      to_string(r.vehicle), r.seed,           r.finished,
          r.race_time_s, r.collisions, r.path_length_m,      r.trajectory_hash};
}

Comparison compare_run(const BaselineRun& old_run, const BaselineRun& now, double tolerance) {
  Comparison c;
  if (!now.finished) {
    c.regression = true;
    c.verdict = "DNF";
  } else if (now.collisions > 0) {
    c.regression = true;
    c.verdict = "COLLIDED (" + std::to_string(now.collisions) + ")";
  } else if (now.race_time_s > old_run.race_time_s * (1 + tolerance) + 1e-9) {
    c.regression = true;
    c.verdict = "SLOWER";
  } else if (now.race_time_s < old_run.race_time_s - 1e-9) {
    c.verdict = "faster";
  } else {
    c.verdict = "ok";
  }
  if (!c.regression && now.race_time_s == old_run.race_time_s && now.trajectory_hash != old_run.trajectory_hash)
    c.verdict += ", note: same time, different trajectory";
  return c;
}

}  // namespace vehsim
