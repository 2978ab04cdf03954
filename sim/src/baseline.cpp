#include "vehsim/sim/baseline.hpp"

#include "vehsim/core/output_file.hpp"
#include "vehsim/sim/race_io.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>

namespace vehsim {

using nlohmann::json;

namespace {

/// The typed fields of one baseline run, each refused with its name ("runs[3].seed").
class RunReader {
 public:
  RunReader(const json& run, const std::string& path, std::size_t index)
      : run_(run), path_(path), prefix_("runs[" + std::to_string(index) + "].") {
    if (!run.is_object()) throw InputError(path, "runs[" + std::to_string(index) + "]", "expected an object");
  }
  const json& at(const char* key) const {
    auto it = run_.find(key);
    if (it == run_.end()) throw InputError(path_, prefix_ + key, "missing");
    return *it;
  }
  bool has(const char* key) const { return run_.contains(key); }
  std::string name(const char* key) const {
    const json& v = at(key);
    if (!v.is_string() || v.get<std::string>().empty()) fail(key, "expected a non-empty string, got " + v.dump());
    return v.get<std::string>();
  }
  std::uint64_t whole(const char* key, std::uint64_t max) const {
    const json& v = at(key);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
      fail(key, "expected a whole number, got " + v.dump());
    const std::uint64_t n = v.get<std::uint64_t>();
    if (n > max) fail(key, "expected at most " + std::to_string(max) + ", got " + v.dump());
    return n;
  }
  double positive(const char* key) const {
    const json& v = at(key);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || !(v.get<double>() > 0))
      fail(key, "expected a positive number of seconds, got " + v.dump());
    return v.get<double>();
  }
  double non_negative(const char* key) const {
    const json& v = at(key);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0)
      fail(key, "expected a number >= 0, got " + v.dump());
    return v.get<double>();
  }
  bool flag(const char* key) const {
    const json& v = at(key);
    if (!v.is_boolean()) fail(key, "expected true or false, got " + v.dump());
    return v.get<bool>();
  }
  [[noreturn]] void fail(const char* key, const std::string& what) const {
    throw InputError(path_, prefix_ + key, what);
  }

 private:
  const json& run_;
  std::string path_, prefix_;
};

constexpr std::uint64_t kMaxCollisions = 1000000;  // far above what 7500 steps can touch

BaselineRun read_run(const json& r, const std::string& path, std::size_t k) {
  const RunReader in(r, path, k);
  BaselineRun run;
  run.world = in.name("world");
  run.vehicle = in.name("vehicle");
  if (!vehicle_kind(run.vehicle)) in.fail("vehicle", "expected \"drone\" or \"car\", got \"" + run.vehicle + "\"");
  run.racer = in.has("racer") ? in.name("racer") : run.vehicle;
  run.seed = in.whole("seed", std::numeric_limits<std::uint64_t>::max());
  run.finished = in.flag("finished");
  run.race_time_s = in.positive("race_time_s");
  run.collisions = static_cast<int>(in.whole("collisions", kMaxCollisions));
  run.path_length_m = in.non_negative("path_length_m");
  run.trajectory_hash = in.name("trajectory_hash");
  return run;
}

}  // namespace

Baseline read_baseline(const std::string& path) { return parse_baseline(read_input_file(path), path); }

Baseline parse_baseline(const std::string& text, const std::string& path) {
  check_json_document(text, path);  // after which the text parses
  const json doc = json::parse(text);
  if (!doc.is_object()) throw InputError(path, "(document)", "expected a JSON object");
  Baseline b;
  if (doc.contains("tolerance")) {
    const json& t = doc.at("tolerance");
    if (!t.is_number() || !(t.get<double>() >= 0 && t.get<double>() <= 1))
      throw InputError(path, "tolerance", "expected a share from 0 to 1 (0.01 is 1%), got " + t.dump());
    b.tolerance = t.get<double>();
  }
  if (!doc.contains("runs")) throw InputError(path, "runs", "missing");
  const json& runs = doc.at("runs");
  if (!runs.is_array() || runs.empty()) throw InputError(path, "runs", "expected a non-empty array of runs");
  for (std::size_t k = 0; k < runs.size(); ++k) b.runs.push_back(read_run(runs[k], path, k));
  return b;
}

const std::vector<std::string> kBaselineFields = {
    "world", "racer", "vehicle", "seed", "finished", "race_time_s", "collisions", "path_length_m", "trajectory_hash"};

RaceResult as_result(const BaselineRun& run) {
  RaceResult r;
  r.world = run.world;
  r.racer = run.racer;
  r.vehicle = vehicle_kind(run.vehicle).value_or(VehicleKind::kDrone);
  r.seed = run.seed;
  r.finished = run.finished;
  r.race_time_s = run.race_time_s;
  r.collisions = run.collisions;
  r.path_length_m = run.path_length_m;
  r.trajectory_hash = run.trajectory_hash;
  return r;
}

std::string baseline_run_json(const BaselineRun& run) { return summary_json(as_result(run), kBaselineFields); }

void write_baseline(const Baseline& b, const std::string& path) {
  json runs = json::array();
  for (const BaselineRun& r : b.runs) runs.push_back(json::parse(baseline_run_json(r)));
  AtomicFile out(path);
  out.write(json{{"tolerance", b.tolerance}, {"runs", runs}}.dump(2) + "\n");
  out.commit();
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
