#include "vehsim/sweeps/sweep.hpp"

#include "vehsim/sim/options.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/parse_number.hpp"
#include "vehsim/worlds/world.hpp"

#include <glob.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>

namespace vehsim {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

fs::path resolve(const std::string& entry, const fs::path& spec_dir) {
  const fs::path given(entry);
  return (given.is_absolute() ? given : spec_dir / given).lexically_normal();
}

/// The files one `worlds` entry names, each as the spec names it and as a path to open.
void expand_world_entry(const std::string& entry, const fs::path& spec_dir, const std::string& path,
                        const std::string& field, std::vector<SweepWorld>* worlds) {
  const fs::path given(entry);
  const fs::path resolved = resolve(entry, spec_dir);
  auto add = [&](const fs::path& file, const fs::path& shown) {
    SweepWorld w;
    w.name = shown.lexically_normal().string();
    w.file = file.lexically_normal().string();
    worlds->push_back(std::move(w));
  };
  if (entry.find_first_of("*?[") != std::string::npos) {
    glob_t g{};
    const int rc = ::glob(resolved.string().c_str(), 0, nullptr, &g);
    std::vector<std::string> matches(g.gl_pathv, g.gl_pathv + (rc == 0 ? g.gl_pathc : 0));
    globfree(&g);
    if (matches.empty()) throw InputError(path, field, "no file matches '" + entry + "'");
    std::sort(matches.begin(), matches.end());
    for (const std::string& m : matches) {
      const fs::path shown = given.is_absolute() ? fs::path(m) : fs::path(m).lexically_relative(spec_dir);
      add(m, shown);
    }
    return;
  }
  std::error_code ec;
  if (fs::is_directory(resolved, ec)) {
    for (const std::string& f : terrain_files_in(resolved.string(), path, field))
      add(f, given / fs::path(f).filename());
    return;
  }
  if (!fs::is_regular_file(resolved, ec)) throw InputError(path, field, "no such file or directory '" + entry + "'");
  add(resolved, given);
}

/// A whole number, or an inclusive range "A-B" with A <= B, into [lo, hi].
void parse_range(const json& v, const std::string& path, const std::string& field, std::uint64_t* lo,
                 std::uint64_t* hi) {
  if (v.is_number_unsigned()) {
    *lo = *hi = v.get<std::uint64_t>();
    return;
  }
  if (!v.is_string()) throw InputError(path, field, "expected a whole number or a range \"A-B\", got " + v.dump());
  const std::string t = v.get<std::string>();
  const auto dash = t.find('-');
  if (dash == std::string::npos || !parse_number_exact(std::string_view(t).substr(0, dash), lo) ||
      !parse_number_exact(std::string_view(t).substr(dash + 1), hi) || *lo > *hi)
    throw InputError(path, field, "expected a range \"A-B\" of whole numbers with A <= B, got " + v.dump());
}

std::vector<std::uint64_t> parse_seeds(const json& seeds, const std::string& path) {
  if (!seeds.is_array() || seeds.empty()) throw InputError(path, "seeds", "expected a non-empty list");
  std::vector<std::uint64_t> out;
  std::set<std::uint64_t> seen;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    const std::string field = "seeds[" + std::to_string(k) + "]";
    const json& s = seeds[k];
    std::uint64_t lo = 0, hi = 0;
    parse_range(s, path, field, &lo, &hi);
    if (hi > kMaxSeed)
      throw InputError(path, field, "seeds go up to " + std::to_string(kMaxSeed) + ", got " + s.dump());
    if (hi - lo >= kMaxSweepRuns || out.size() + (hi - lo) >= kMaxSweepRuns)
      throw InputError(path, field, "more than " + std::to_string(kMaxSweepRuns) + " seeds");
    for (std::uint64_t v = lo;; ++v) {
      if (!seen.insert(v).second) throw InputError(path, field, "seed " + std::to_string(v) + " given twice");
      out.push_back(v);
      if (v == hi) break;
    }
  }
  return out;
}

/// A path field of a query set; `fallback` when left out (empty: required).
std::string path_field(const json& set, const char* key, const std::string& fallback, const std::string& path,
                       const std::string& field) {
  if (!set.contains(key)) {
    if (fallback.empty()) throw InputError(path, field + "." + key, "missing");
    return fallback;
  }
  if (!set[key].is_string() || set[key].get<std::string>().empty())
    throw InputError(path, field + "." + key, "expected a path, got " + set[key].dump());
  return set[key].get<std::string>();
}

/// A positive number of metres; `fallback` when left out (NAN: required).
double metres_field(const json& set, const char* key, double fallback, const std::string& path,
                    const std::string& field) {
  if (!set.contains(key)) {
    if (std::isnan(fallback)) throw InputError(path, field + "." + key, "missing (MovingAI maps carry no scale)");
    return fallback;
  }
  constexpr double kMaxMetres = 1e4;
  const json& v = set[key];
  if (!v.is_number() || !(v.get<double>() > 0) || v.get<double>() > kMaxMetres)
    throw InputError(path, field + "." + key, "expected metres, more than 0 and at most 10000, got " + v.dump());
  return v.get<double>();
}

/// The scenario lines a query set takes: those in its buckets, `count` of them spread evenly.
std::vector<MovingAiScenario> pick_queries(const json& set, const std::string& scen_file, const std::string& map_file,
                                           const std::string& path, const std::string& field) {
  std::uint64_t lo = 0, hi = std::numeric_limits<std::uint64_t>::max();
  if (set.contains("buckets")) parse_range(set["buckets"], path, field + ".buckets", &lo, &hi);
  std::vector<MovingAiScenario> in_range;
  const std::string map_name = fs::path(map_file).filename().string();
  for (MovingAiScenario& q : load_movingai_scenarios(scen_file)) {
    if (q.map != map_name)
      throw InputError(scen_file, "line " + std::to_string(q.line),
                       "names map '" + q.map + "', not '" + map_name + "' (" + field + ".map)");
    if (static_cast<std::uint64_t>(q.bucket) >= lo && static_cast<std::uint64_t>(q.bucket) <= hi)
      in_range.push_back(std::move(q));
  }
  std::size_t count = in_range.size();
  if (set.contains("count")) {
    const json& c = set["count"];
    if (!c.is_number_unsigned() || c.get<std::uint64_t>() < 1)
      throw InputError(path, field + ".count", "expected a whole number of at least 1, got " + c.dump());
    if (c.get<std::uint64_t>() > in_range.size())
      throw InputError(path, field + ".count",
                       "asks for " + c.dump() + " queries, the buckets hold " + std::to_string(in_range.size()));
    count = c.get<std::size_t>();
  }
  if (in_range.empty()) throw InputError(path, field + ".buckets", "no scenario line in these buckets");
  std::vector<MovingAiScenario> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(in_range[i * in_range.size() / count]);
  return out;
}

/// The queries of the `movingai` sets, each a world on its map.
void parse_movingai(const json& sets, const fs::path& spec_dir, const std::string& path,
                    std::vector<SweepWorld>* worlds) {
  if (!sets.is_array() || sets.empty()) throw InputError(path, "movingai", "expected a non-empty list of query sets");
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const std::string field = "movingai[" + std::to_string(k) + "]";
    const json& set = sets[k];
    if (!set.is_object()) throw InputError(path, field, "expected an object, got " + set.dump());
    static const std::set<std::string> known{"map", "scen", "buckets", "count", "cell_size_m", "goal_tolerance_m"};
    for (auto it = set.begin(); it != set.end(); ++it)
      if (!known.count(it.key())) throw InputError(path, field + "." + it.key(), "unknown key");
    const std::string map = path_field(set, "map", "", path, field);
    const std::string scen = path_field(set, "scen", map + ".scen", path, field);
    const std::string map_file = resolve(map, spec_dir).string(), scen_file = resolve(scen, spec_dir).string();
    std::error_code ec;
    for (const auto& [key, file] : {std::pair{"map", map_file}, std::pair{"scen", scen_file}})
      if (!fs::is_regular_file(file, ec)) throw InputError(path, field + "." + key, "no such file '" + file + "'");
    WorldOverrides o;
    o.movingai_cell_size_m = metres_field(set, "cell_size_m", NAN, path, field);
    o.goal_tolerance_m = metres_field(set, "goal_tolerance_m", rules::kGoalToleranceM, path, field);
    for (const MovingAiScenario& q : pick_queries(set, scen_file, map_file, path, field)) {
      o.start_m = q.start_m(o.movingai_cell_size_m);
      o.goal_m = q.goal_m(o.movingai_cell_size_m);
      const std::string line = scen + " line " + std::to_string(q.line);
      o.start_field = "start of " + line;
      o.goal_field = "goal of " + line;
      const std::string name = fs::path(map).lexically_normal().string() + "#" +
                               fs::path(scen_file).filename().string() + ":" + std::to_string(q.line);
      worlds->push_back({name, map_file, o, scen_file, q.line, q.map_width, q.map_height});
    }
  }
}

std::vector<std::string> parse_racers(const json& list, const std::string& key, const std::string& path,
                                      const RacerRegistry& registry) {
  if (!list.is_array() || list.empty()) throw InputError(path, key, "expected a non-empty list of racer names");
  std::vector<std::string> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string field = key + "[" + std::to_string(k) + "]";
    if (!list[k].is_string()) throw InputError(path, field, "expected a racer name, got " + list[k].dump());
    const std::string name = list[k].get<std::string>();
    if (!registry.find(name)) throw InputError(path, field, "no racer named '" + name + "' (see vehsim racers)");
    if (std::find(out.begin(), out.end(), name) != out.end())
      throw InputError(path, field, "racer '" + name + "' given twice");
    out.push_back(name);
  }
  return out;
}

double option_value(const OptionSpec& o, const json& v, const std::string& path, const std::string& field) {
  if (o.kind == OptionKind::kFlag) {
    if (!v.is_boolean()) throw InputError(path, field, "expected true or false, got " + v.dump());
    return v.get<bool>() ? 1 : 0;
  }
  if (o.kind == OptionKind::kWhole ? !(v.is_number_integer() || v.is_number_unsigned()) : !v.is_number())
    throw InputError(path, field,
                     std::string(o.kind == OptionKind::kWhole ? "expected a whole number" : "expected a number") +
                         ", got " + v.dump());
  return checked_option_value(o, v.get<double>(), path, field);
}

/// The spec of option `name`: a race option, or a parameter every racer of the sweep declares
/// (the same kind and range for each). @throws InputError naming the field.
OptionSpec option_spec(const std::string& name, const std::vector<std::string>& racers, const RacerRegistry& registry,
                       const std::string& path, const std::string& field) {
  if (const OptionSpec* o = find_option_spec(race_option_specs(), name)) return *o;
  std::optional<OptionSpec> found;
  for (const std::string& racer : racers) {
    const std::vector<OptionSpec> params = registry.get(racer).params();
    const OptionSpec* p = find_option_spec(params, name);
    if (!p) {
      std::string known;
      for (const OptionSpec& o : race_option_specs()) known += (known.empty() ? "" : ", ") + o.name;
      throw InputError(path, field,
                       "no such option; race options are " + known + ", and racer '" + racer +
                           "' has no parameter of this name (vehsim racers --params)");
    }
    if (!found || p->min > found->min) found = *p;  // the narrowest range of the racers'
  }
  if (!found) throw InputError(path, field, "no such option");
  return *found;
}

std::vector<std::pair<std::string, std::vector<double>>> parse_options(const json& options, const std::string& path,
                                                                       const std::vector<std::string>& racers,
                                                                       const RacerRegistry& registry,
                                                                       std::set<std::string>& flags) {
  if (!options.is_object()) throw InputError(path, "options", "expected an object of option: [values]");
  std::vector<std::pair<std::string, std::vector<double>>> out;
  for (auto it = options.begin(); it != options.end(); ++it) {
    const std::string field = "options." + it.key();
    const OptionSpec o = option_spec(it.key(), racers, registry, path, field);
    if (o.kind == OptionKind::kFlag) flags.insert(o.name);
    if (!it->is_array() || it->empty()) throw InputError(path, field, "expected a non-empty list of values");
    std::vector<double> values;
    for (std::size_t k = 0; k < it->size(); ++k) {
      const double v = option_value(o, (*it)[k], path, field + "[" + std::to_string(k) + "]");
      if (std::find(values.begin(), values.end(), v) != values.end())
        throw InputError(path, field + "[" + std::to_string(k) + "]", "value given twice");
      values.push_back(v);
    }
    out.emplace_back(it.key(), std::move(values));  // in the order of their names (JSON objects are sorted)
  }
  return out;
}

}  // namespace

SweepSpec parse_sweep_spec(const std::string& text, const std::string& path, const RacerRegistry& registry) {
  check_json_document(text, path);
  const json j = json::parse(text);
  if (!j.is_object()) throw InputError(path, "(top level)", "expected a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    static const std::set<std::string> known{"worlds", "movingai", "racers", "vehicles", "seeds", "options"};
    if (!known.count(it.key())) throw InputError(path, it.key(), "unknown key");
  }
  SweepSpec spec;
  const fs::path spec_dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (!j.contains("worlds") && !j.contains("movingai"))
    throw InputError(path, "worlds", "missing (give worlds, movingai query sets or both)");
  if (j.contains("worlds")) {
    if (!j["worlds"].is_array() || j["worlds"].empty())
      throw InputError(path, "worlds", "expected a non-empty list of files, directories or globs");
    for (std::size_t k = 0; k < j["worlds"].size(); ++k) {
      const std::string field = "worlds[" + std::to_string(k) + "]";
      const json& e = j["worlds"][k];
      if (!e.is_string() || e.get<std::string>().empty())
        throw InputError(path, field, "expected a path, got " + e.dump());
      expand_world_entry(e.get<std::string>(), spec_dir, path, field, &spec.worlds);
    }
  }
  if (j.contains("movingai")) parse_movingai(j["movingai"], spec_dir, path, &spec.worlds);
  std::set<std::string> seen;
  for (const SweepWorld& w : spec.worlds)
    if (!seen.insert(w.is_query() ? w.name : w.file).second)
      throw InputError(path, w.is_query() ? "movingai" : "worlds", "world '" + w.name + "' given twice");
  if (j.contains("racers") == j.contains("vehicles"))
    throw InputError(path, "racers", "give the racers as either \"racers\" or \"vehicles\"");
  const std::string racer_key = j.contains("racers") ? "racers" : "vehicles";
  spec.racers = parse_racers(j[racer_key], racer_key, path, registry);
  if (!j.contains("seeds")) throw InputError(path, "seeds", "missing");
  spec.seeds = parse_seeds(j["seeds"], path);
  if (j.contains("options")) spec.options = parse_options(j["options"], path, spec.racers, registry, spec.flags);
  // The grid's size, without overflow.
  double runs = static_cast<double>(spec.worlds.size()) * spec.racers.size() * spec.seeds.size();
  for (const auto& [name, values] : spec.options) runs *= static_cast<double>(values.size());
  if (runs > static_cast<double>(kMaxSweepRuns))
    throw InputError(path, "(top level)", "the grid has more than " + std::to_string(kMaxSweepRuns) + " runs");
  return spec;
}

std::vector<SweepRun> expand_sweep(const SweepSpec& spec) {
  std::size_t combos = 1;
  for (const auto& [name, values] : spec.options) combos *= values.size();
  std::vector<SweepRun> runs;
  runs.reserve(spec.worlds.size() * spec.racers.size() * spec.seeds.size() * combos);
  for (std::size_t w = 0; w < spec.worlds.size(); ++w)
    for (const std::string& racer : spec.racers)
      for (std::uint64_t seed : spec.seeds)
        for (std::size_t c = 0; c < combos; ++c) {
          SweepRun r{runs.size(), w, racer, seed, {}};
          // Mixed radix, the last option fastest.
          std::size_t rest = c;
          r.options.resize(spec.options.size());
          for (std::size_t o = spec.options.size(); o-- > 0;) {
            const auto& values = spec.options[o].second;
            r.options[o] = {spec.options[o].first, values[rest % values.size()]};
            rest /= values.size();
          }
          runs.push_back(std::move(r));
        }
  return runs;
}

std::vector<SweepRun> sweep_shard(const std::vector<SweepRun>& runs, int k, int n) {
  if (n < 1 || k < 1 || k > n) throw std::invalid_argument("sweep_shard: expected 1 <= k <= n");
  std::vector<SweepRun> out;
  for (const SweepRun& r : runs)
    if (r.index % static_cast<std::size_t>(n) == static_cast<std::size_t>(k - 1)) out.push_back(r);
  return out;
}

RaceOptions sweep_race_options(const SweepRun& run, RaceOptions base) {
  base.seed = run.seed;
  for (const auto& [name, value] : run.options) apply_option(base, name, value);
  return base;
}

}  // namespace vehsim
