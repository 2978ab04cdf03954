// vehsim: headless vehicle races on course terrains and grid maps.
//
// Exit status: 0 finished, 3 ran but did not finish, 2 bad input or usage, 4 lap-time regression.
#include "db_command.hpp"
#include "flag_errors.hpp"
#include "sweep_command.hpp"
#include "vehsim/core/output_file.hpp"
#include "vehsim/core/parallel.hpp"
#include "vehsim/core/parse_number.hpp"
#include "vehsim/render/race_snapshot.hpp"
#include "vehsim/render/replay.hpp"
#include "vehsim/sim/baseline.hpp"
#include "vehsim/sim/plugin.hpp"
#include "vehsim/sim/options.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/race_io.hpp"
#include "vehsim/worlds/course_reference.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#ifndef VEHSIM_WORLDS_DIR
#define VEHSIM_WORLDS_DIR "worlds/dd2438"
#endif
#ifndef VEHSIM_HEIGHTFIELD_WORLDS_DIR
#define VEHSIM_HEIGHTFIELD_WORLDS_DIR "worlds/heightfield"
#endif

namespace {

using namespace vehsim;

constexpr int kExitFinished = 0;
constexpr int kExitUsage = 2;
constexpr int kExitNotFinished = 3;
constexpr int kExitRegression = 4;
constexpr int kMaxJobs = 256;  // races a command may run at once

struct PictureOptions {
  std::string view = "top";
  std::string size = "1600x1200";
  SnapshotOptions parsed() const {
    SnapshotOptions o;
    o.view = view == "oblique" ? SnapshotView::kOblique : SnapshotView::kTop;
    char x = 0, tail = 0;
    if (std::sscanf(size.c_str(), "%d%c%d%c", &o.width, &x, &o.height, &tail) != 3 || (x != 'x' && x != 'X') ||
        !snapshot_size_ok(o.width, o.height))
      throw InputError("(command line)", "--size",
                       "expected WxH with sides of " + std::to_string(kMinSnapshotSidePx) + " to " +
                           std::to_string(kMaxSnapshotSidePx) + " pixels, got '" + size + "'");
    return o;
  }
};

void add_picture(CLI::App* cmd, PictureOptions& p) {
  cmd->add_option("--view", p.view, "Snapshot view")->check(CLI::IsMember({"top", "oblique"}))->capture_default_str();
  cmd->add_option("--size", p.size, "Snapshot size WxH in pixels")->capture_default_str();
}

void write_snapshot(const World& w, const RaceResult& r, const std::string& png, const PictureOptions& p) {
  write_png(render_snapshot(race_scene(w, r), p.parsed()), png);
}

struct CommonOptions {
  std::string vehicle;               ///< --vehicle: a built-in racer, "drone" or "car"
  std::vector<std::string> racers;   ///< --racer; empty: --vehicle, else drone (run) or both (race)
  std::vector<std::string> plugins;  ///< --plugin libraries, loaded before anything races
  std::uint64_t seed = 1;
  bool json = false;
  long iterations = RaceOptions{}.planner_iterations;
  long iterations_after_solution = RaceOptions{}.planner_iterations_after_solution;
  bool no_penalty = false;
  std::vector<std::string> sets;  ///< --set NAME=VALUE: race options and racer parameters by name
};

GroundPoint parse_xz(const std::string& text, const char* flag) {
  double x = 0, z = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%c", &x, &z, &tail) != 2 || !std::isfinite(x) || !std::isfinite(z))
    throw InputError("(command line)", flag, "expected X,Z in metres, got '" + text + "'");
  return {x, z};
}

/// The registered racer of that name; an unknown name is the --racer flag's error.
const Racer& racer_named(const std::string& name) {
  try {
    return RacerRegistry::global().get(name);
  } catch (const UnknownRacer& e) {
    throw InputError("(command line)", "--racer", e.what());
  }
}

RaceOptions race_options(const CommonOptions& c) {
  RaceOptions o;
  o.seed = c.seed;
  o.planner_iterations = c.iterations;
  o.planner_iterations_after_solution = c.iterations_after_solution;
  o.collision_penalty = !c.no_penalty;
  return o;
}

/// One race; its racer plans on `planner_threads` (0: the machine's).
RaceResult race(const World& w, const std::string& racer, const CommonOptions& c, int planner_threads = 0) {
  const Racer& r = racer_named(racer);
  RaceOptions o = race_options(c);
  o.planner_threads = planner_threads;
  for (const std::string& text : c.sets) set_option_text(o, r, text, "(command line)", "--set");
  return run_race(w, r, o);
}

void load_plugins(const std::vector<std::string>& plugins) {
  for (const std::string& p : plugins) load_plugin(p, RacerRegistry::global());
}

/// The racers a command races: --racer, else --vehicle's built-in, else `fallback`.
std::vector<std::string> chosen_racers(const CommonOptions& c, const std::vector<std::string>& fallback) {
  if (!c.racers.empty() && !c.vehicle.empty())
    throw InputError("(command line)", "--vehicle", "give either --racer or --vehicle, not both");
  std::vector<std::string> names = !c.racers.empty()    ? c.racers
                                   : !c.vehicle.empty() ? std::vector<std::string>{c.vehicle}
                                                        : fallback;
  for (const std::string& n : names) racer_named(n);  // unknown names fail here
  return names;
}

void add_plugin_option(CLI::App* cmd, std::vector<std::string>& plugins) {
  cmd->add_option("--plugin", plugins, "Shared library that registers racers (repeatable)");
}

/// Seeds are whole numbers from 0 to 2^64 - 1, written as such: no sign, no wrapping.
CLI::Validator seed_check() {
  return CLI::Validator(
      [](std::string& text) {
        std::uint64_t v = 0;
        if (!parse_number_exact(text, &v))
          return "expected a whole number from 0 to 18446744073709551615, got '" + text + "'";
        return std::string();
      },
      "SEED");
}

void add_common(CLI::App* cmd, CommonOptions& c) {
  cmd->add_option("--vehicle", c.vehicle, "Built-in racer: drone or car (run: drone; race: both)")
      ->check(CLI::IsMember({"drone", "car"}));
  cmd->add_option("--racer", c.racers, "Racer by name, built-in or from a --plugin (see vehsim racers)");
  add_plugin_option(cmd, c.plugins);
  cmd->add_option("--seed", c.seed, "Planner seed; the same seed gives a bit-identical run")
      ->capture_default_str()
      ->check(seed_check());
  cmd->add_option("--iterations", c.iterations, "RRT* iteration budget (hard cap)")
      ->check(CLI::Range(1L, 10000000L))
      ->capture_default_str();
  cmd->add_option("--iterations-after-solution", c.iterations_after_solution,
                  "Stop RRT* this many iterations after its first solution (0: use the whole budget)")
      ->check(CLI::Range(0L, 10000000L))
      ->capture_default_str();
  cmd->add_flag("--no-penalty", c.no_penalty, "Do not halve the acceleration limit on a collision");
  cmd->add_option("--set", c.sets,
                  "NAME=VALUE: a race option or a parameter of the racer, by name (repeatable; vehsim racers --params)");
  cmd->add_flag("--json", c.json, "Print results as JSON on stdout");
}

std::string fmt(double v, const char* f = "%.2f") {
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

int cmd_run(const std::string& world_path, const WorldOverrides& ov, const CommonOptions& c, const std::string& out,
            const std::string& png, const PictureOptions& pic) {
  load_plugins(c.plugins);
  const std::vector<std::string> racers = chosen_racers(c, {"drone"});
  if (racers.size() != 1) throw InputError("(command line)", "--racer", "run races one racer; use race for several");
  const World w = load_world(world_path, ov);
  // Every output target and picture option is checked before the race, not after it.
  if (!png.empty()) pic.parsed(), check_output_file(png, "--png");
  if (!out.empty()) check_output_dir(out, "--out");
  const RaceResult r = race(w, racers.front(), c);
  if (!out.empty()) write_race_outputs(r, out);
  if (!png.empty()) write_snapshot(w, r, png, pic);
  if (c.json) {
    std::cout << summary_json(r) << "\n";
  } else {
    std::cout << r.world << " " << r.racer << ": " << (r.finished ? "finished" : "did not finish") << " in "
              << fmt(r.race_time_s) << " s, " << r.collisions << " collisions, planned in "
              << fmt(r.planning_time_s * 1000, "%.1f") << " ms, path " << fmt(r.path_length_m, "%.1f") << " m\n";
  }
  return r.finished ? kExitFinished : kExitNotFinished;
}

void print_leaderboard(const Racer& racer, const std::vector<RaceResult>& results, std::uint64_t seed) {
  const bool car = racer.vehicle().kind() == VehicleKind::kCar;
  int name_w = 10;
  for (const RaceResult& r : results) name_w = std::max(name_w, static_cast<int>(r.world.size()));
  std::printf("%s race (%s), seed %llu (times in seconds; course times from the DD2438 results table)\n",
              racer.name().c_str(), to_string(racer.vehicle().kind()), static_cast<unsigned long long>(seed));
  if (car)
    std::printf("%-*s %8s %6s %10s %7s %8s %9s %10s %8s %8s %8s %8s\n", name_w, "world", "time_s", "hits", "course_s",
                "ratio", "plan_ms", "path_m", "shortest_m", "rev_s", "min_r_m", "climb_m", "clear_m");
  else
    std::printf("%-*s %8s %6s %10s %7s %11s %8s %8s %9s %10s %8s %8s\n", name_w, "world", "time_s", "hits", "course_s",
                "ratio", "achievable", "bound_s", "plan_ms", "path_m", "shortest_m", "climb_m", "clear_m");
  // Totals over the worlds the course raced, beside the course's.
  double total = 0, total_course = 0;
  for (const RaceResult& r : results) {
    const auto ref = course_reference(r.world);
    const double course = ref ? (car ? ref->best_car_s : ref->best_drone_s) : NAN;
    if (ref) total += r.race_time_s, total_course += course;
    const std::string time = r.finished ? fmt(r.race_time_s) : std::string("DNF");
    // A race that did not finish has no time to compare: its ratio is "-".
    const std::string course_s = ref ? fmt(course) : "-";
    const std::string ratio = ref && r.finished ? fmt(r.race_time_s / course, "%.3f") : "-";
    if (car)
      std::printf("%-*s %8s %6d %10s %7s %8.1f %9.1f %10s %8.2f %8.2f %8.1f %8.2f\n", name_w, r.world.c_str(),
                  time.c_str(), r.collisions, course_s.c_str(), ratio.c_str(), r.planning_time_s * 1000,
                  r.path_length_m, ref ? fmt(ref->car_shortest_path_m, "%.1f").c_str() : "-",
                  r.metric("reversing_s").value_or(NAN), r.metric("min_turn_radius_m").value_or(NAN), r.climb_m,
                  r.min_ground_clearance_m);
    else
      std::printf("%-*s %8s %6d %10s %7s %11s %8s %8.1f %9.1f %10s %8.1f %8.2f\n", name_w, r.world.c_str(),
                  time.c_str(), r.collisions, course_s.c_str(), ratio.c_str(),
                  ref ? fmt(ref->drone_achievable_s).c_str() : "-", ref ? fmt(ref->drone_lower_bound_s).c_str() : "-",
                  r.planning_time_s * 1000, r.path_length_m,
                  ref ? fmt(ref->drone_shortest_path_m, "%.1f").c_str() : "-", r.climb_m, r.min_ground_clearance_m);
  }
  if (total_course > 0)
    std::printf("%-*s %8.2f %6s %10s\n", name_w, "course total", total, "", fmt(total_course).c_str());
}

struct RaceSelection {
  std::vector<std::string> worlds_dirs;  ///< --worlds, in order
  std::string png_dir, check, write_baseline;
  std::vector<std::string> only;  ///< world names; empty: all
  std::vector<std::uint64_t> seeds;
  double tolerance = -1;       ///< < 0: the baseline's
  int jobs = hardware_jobs();  ///< races at once; results do not depend on it
};

/// One race of a race command: a racer on a loaded world with a seed.
struct RaceTask {
  std::string racer;
  const World* world;
  std::uint64_t seed;
};

/// Races every task on `jobs` threads; results in task order, identical for any `jobs`. The
/// threads go to the races first: a racer plans on its own threads only when races are fewer.
std::vector<RaceResult> race_all(const std::vector<RaceTask>& tasks, const CommonOptions& c, int jobs) {
  const int planner_threads = std::max<int>(1, jobs / std::max<std::size_t>(1, tasks.size()));
  return parallel_map<RaceResult>(tasks.size(), jobs, [&](std::size_t k) {
    const RaceTask& t = tasks[k];
    CommonOptions one = c;
    one.seed = t.seed;
    return race(*t.world, t.racer, one, planner_threads);
  });
}

/// The .json terrains of each directory, sorted within it, directories in the order given.
std::vector<std::string> terrain_files(const std::vector<std::string>& dirs) {
  std::vector<std::string> all;
  for (const std::string& dir : dirs) {
    const std::vector<std::string> files = terrain_files_in(dir, dir, "--worlds");
    all.insert(all.end(), files.begin(), files.end());
  }
  return all;
}

/// The terrain a baseline names: NAME.json in the first --worlds directory that has one.
std::string baseline_world_file(const RaceSelection& sel, const std::string& world) {
  for (const std::string& dir : sel.worlds_dirs) {
    const std::string file = dir + "/" + world + ".json";
    if (std::filesystem::exists(file)) return file;
  }
  throw InputError(sel.check, "runs", "world '" + world + "' is in none of the --worlds directories");
}

/// `race --check`: runs what the baseline holds (within --racer, --vehicle and --only) and compares.
int check_baseline(const RaceSelection& sel, const CommonOptions& c) {
  const Baseline base = read_baseline(sel.check);
  const double tol = sel.tolerance >= 0 ? sel.tolerance : base.tolerance;
  // The table goes to stdout only once every run has raced: on failure stdout stays empty.
  std::string table;
  char line[256];
  std::snprintf(line, sizeof line, "%-10s %-6s %5s %9s %9s %8s  %s\n", "world", "racer", "seed", "old_s", "new_s",
                "delta", "verdict");
  table += line;
  int regressions = 0, compared = 0;
  const std::vector<std::string> racers = chosen_racers(c, {});
  // Every world is loaded before the first race, once however many runs it has (map nodes stay
  // where they are, so the tasks may point at them).
  std::vector<const BaselineRun*> chosen;
  std::vector<RaceTask> tasks;
  std::map<std::string, World> worlds;
  for (const BaselineRun& old_run : base.runs) {
    if (!racers.empty() && std::find(racers.begin(), racers.end(), old_run.racer) == racers.end()) continue;
    if (!sel.only.empty() && std::find(sel.only.begin(), sel.only.end(), old_run.world) == sel.only.end()) continue;
    const std::string file = baseline_world_file(sel, old_run.world);
    auto loaded = worlds.find(file);
    if (loaded == worlds.end()) loaded = worlds.emplace(file, load_world(file)).first;
    std::cerr << "checking " << old_run.racer << " on " << file << " seed " << old_run.seed << "\n";
    chosen.push_back(&old_run);
    tasks.push_back({old_run.racer, &loaded->second, old_run.seed});
  }
  const std::vector<RaceResult> results = race_all(tasks, c, sel.jobs);
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const BaselineRun& old_run = *chosen[k];
    const BaselineRun now = baseline_run(results[k]);
    const Comparison cmp = compare_run(old_run, now, tol);
    const double delta = old_run.race_time_s > 0 ? (now.race_time_s / old_run.race_time_s - 1) * 100 : 0.0;
    std::snprintf(line, sizeof line, "%-10s %-6s %5llu %9.2f %9.2f %+7.2f%%  %s\n", old_run.world.c_str(),
                  old_run.racer.c_str(), static_cast<unsigned long long>(old_run.seed), old_run.race_time_s,
                  now.race_time_s, delta, cmp.verdict.c_str());
    table += line;
    regressions += cmp.regression;
    ++compared;
  }
  if (compared == 0) throw InputError(sel.check, "runs", "no baseline run matches --racer/--vehicle/--only");
  std::snprintf(line, sizeof line, "%d of %d runs regressed (tolerance %.1f%%)\n", regressions, compared, tol * 100);
  table += line;
  std::fputs(table.c_str(), stdout);
  if (regressions > 0)
    std::fprintf(stderr, "vehsim: %d lap-time regression(s) against %s; see the table above\n", regressions,
                 sel.check.c_str());
  return regressions > 0 ? kExitRegression : kExitFinished;
}

int cmd_race(const RaceSelection& sel, const CommonOptions& c, const PictureOptions& pic) {
  load_plugins(c.plugins);
  if (!sel.check.empty()) return check_baseline(sel, c);
  if (!sel.write_baseline.empty()) check_output_file(sel.write_baseline, "--write-baseline");
  if (!sel.png_dir.empty()) {
    pic.parsed();
    check_output_dir(sel.png_dir, "--png-dir");
    std::error_code mk;
    std::filesystem::create_directories(sel.png_dir, mk);
    if (mk) throw InputError(sel.png_dir, "--png-dir", "cannot create directory (" + mk.message() + ")");
  }
  std::vector<std::string> files = terrain_files(sel.worlds_dirs);
  if (!sel.only.empty())
    files.erase(std::remove_if(files.begin(), files.end(),
                               [&](const std::string& f) {
                                 const std::string n = std::filesystem::path(f).stem().string();
                                 return std::find(sel.only.begin(), sel.only.end(), n) == sel.only.end();
                               }),
                files.end());
  if (files.empty()) throw InputError(sel.worlds_dirs.front(), "--only", "no terrain of that name in --worlds");

  const std::vector<std::string> racers = chosen_racers(c, {"drone", "car"});
  // Every world is loaded and checked for every racer before the first race: one bad world
  // among good ones stops the command up front, not after the others have raced.
  std::vector<World> worlds;
  for (const std::string& f : files) worlds.push_back(load_world(f));
  for (const std::string& name : racers)
    for (const World& w : worlds) racer_named(name).check(w);
  struct Board {
    const Racer* racer;
    std::vector<RaceResult> results;
    std::uint64_t seed;
  };
  std::vector<Board> boards;
  std::string all_json;
  bool all_finished = true;
  Baseline baseline;
  if (sel.tolerance >= 0) baseline.tolerance = sel.tolerance;
  // Every race of every racer, in board order: racer, world, seed.
  std::vector<RaceTask> tasks;
  std::vector<std::size_t> board_of;  // per task
  for (const std::string& name : racers) {
    const Racer& racer = racer_named(name);
    // The car's planner draws no random numbers: one seed says all there is to say about it.
    std::vector<std::uint64_t> seeds{c.seed};
    if (!sel.write_baseline.empty())
      seeds = !sel.seeds.empty()                              ? sel.seeds
              : racer.vehicle().kind() == VehicleKind::kDrone ? std::vector<std::uint64_t>{1, 2, 3}
                                                              : std::vector<std::uint64_t>{1};
    for (const World& w : worlds)
      for (std::uint64_t seed : seeds) {
        std::cerr << "racing " << name << " on " << w.source_path << " seed " << seed << "\n";
        tasks.push_back({name, &w, seed});
        board_of.push_back(boards.size());
      }
    boards.push_back({&racer, {}, seeds.front()});
  }
  std::vector<RaceResult> raced = race_all(tasks, c, sel.jobs);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    RaceResult& r = raced[k];
    Board& board = boards[board_of[k]];
    all_finished = all_finished && r.finished;
    all_json += (all_json.empty() ? "" : ",") + summary_json(r);
    baseline.runs.push_back(baseline_run(r));
    if (!sel.png_dir.empty())
      write_snapshot(*tasks[k].world, r, sel.png_dir + "/" + tasks[k].world->name + "_" + tasks[k].racer + ".png", pic);
    if (tasks[k].seed == board.seed) board.results.push_back(std::move(r));
  }
  // Results go to stdout only once everything has raced and the baseline is written.
  if (!sel.write_baseline.empty()) {
    write_baseline(baseline, sel.write_baseline);
    std::cerr << "wrote " << baseline.runs.size() << " runs to " << sel.write_baseline << "\n";
  }
  if (c.json) {
    std::cout << "[" << all_json << "]\n";
  } else {
    for (std::size_t k = 0; k < boards.size(); ++k) {
      if (k) std::printf("\n");
      print_leaderboard(*boards[k].racer, boards[k].results, boards[k].seed);
    }
  }
  return all_finished ? kExitFinished : kExitNotFinished;
}

int cmd_render(const std::string& world_path, const WorldOverrides& ov, const std::string& csv,
               const std::string& plan_path, const std::string& png, std::string vehicle, const PictureOptions& pic) {
  const World w = load_world(world_path, ov);
  pic.parsed();
  check_output_file(png, "--png");
  SnapshotScene s;
  s.world = &w;
  s.goal_radius_m = w.goal_tolerance_m;
  parse_trajectory_csv(read_input_file(csv), csv, s);
  std::optional<VehicleKind> kind = vehicle_kind(vehicle);  // --vehicle, when given
  if (!plan_path.empty()) {
    const std::optional<VehicleKind> planned = parse_plan_json(read_input_file(plan_path), plan_path, s);
    if (!kind) kind = planned;
  }
  s.vehicle = kind.value_or(VehicleKind::kDrone);
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s  %s  REPLAY %.2f S", w.name.c_str(), to_string(s.vehicle), s.driven.back().t_s);
  s.title = buf;
  write_png(render_snapshot(s, pic.parsed()), png);
  return kExitFinished;
}

/// Tabs and line breaks of a description as spaces, so that each racer stays one line.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}

int cmd_racers(const std::vector<std::string>& plugins, bool params) {
  load_plugins(plugins);
  if (params) std::printf("# race options (--set NAME=VALUE)\n%s", describe_options(race_option_specs()).c_str());
  for (const Racer* r : RacerRegistry::global().racers()) {
    if (params) {
      std::printf("# racer %s\n%s", r->name().c_str(), describe_options(r->params()).c_str());
      continue;
    }
    std::printf("%s\t%s\t%s\n", r->name().c_str(), to_string(r->vehicle().kind()), one_line(r->description()).c_str());
  }
  return kExitFinished;
}

/// Every subcommand's options, filled by CLI11.
struct Cli {
  CommonOptions run_opt, race_opt;
  std::string world_path, out_dir, start_text, goal_text, run_png;
  double goal_tol = 0, cell_size = 1.0;
  CLI::Option* tol_opt = nullptr;
  PictureOptions run_pic, race_pic, render_pic;
  RaceSelection sel;
  std::string render_world, render_csv, render_plan, render_png, render_vehicle;
  std::vector<std::string> racers_plugins;
  bool racers_params = false;
  SweepArgs sweep;
  std::vector<std::string> sweep_plugins;
  DbMergeArgs db_merge;
  DbReportArgs db_report;
  CLI::App *run = nullptr, *race = nullptr, *render = nullptr, *racers = nullptr, *sweep_cmd = nullptr;
  CLI::App *db_merge_cmd = nullptr, *db_report_cmd = nullptr;
};

void add_run_command(CLI::App& app, Cli& o) {
  o.run = app.add_subcommand("run", "Run one race and report it");
  o.run->add_option("--world", o.world_path, "Course terrain (.json) or MovingAI map (.map)")->required();
  add_common(o.run, o.run_opt);
  o.run->add_option("--out", o.out_dir, "Write trajectory.csv, plan.json and summary.json here");
  o.run->add_option("--start", o.start_text, "Start X,Z in metres (overrides the world's)");
  o.run->add_option("--goal", o.goal_text, "Goal X,Z in metres (overrides the world's)");
  o.tol_opt = o.run->add_option("--goal-tolerance", o.goal_tol, "Goal tolerance in metres (default 10)");
  o.run->add_option("--cell-size", o.cell_size, "MovingAI cell size in metres")->capture_default_str();
  o.run->add_option("--png", o.run_png, "Write a snapshot of the run to this PNG file");
  add_picture(o.run, o.run_pic);
}

void add_race_command(CLI::App& app, Cli& o) {
  o.sel.worlds_dirs = {VEHSIM_WORLDS_DIR, VEHSIM_HEIGHTFIELD_WORLDS_DIR};
  CLI::App* r = o.race = app.add_subcommand("race", "Race every terrain in a directory and print a leaderboard");
  add_common(r, o.race_opt);
  r->add_option("--worlds", o.sel.worlds_dirs, "Directories of course terrains (repeatable)")->capture_default_str();
  r->add_option("--only", o.sel.only, "Race only these terrains (file names without .json)");
  r->add_option("--png-dir", o.sel.png_dir, "Write one snapshot per terrain and racer here");
  r->add_option("--check", o.sel.check,
                "Compare with a lap-time baseline; exit 4 on a regression (slower, collided, DNF)");
  r->add_option("--write-baseline", o.sel.write_baseline, "Record a lap-time baseline to this file");
  r->add_option("--seeds", o.sel.seeds, "Seeds to record with --write-baseline (default: drones 1 2 3, cars 1)")
      ->check(seed_check());
  r->add_option("--tolerance", o.sel.tolerance, "Allowed slow-down as a share, e.g. 0.01 (default: baseline's)")
      ->check(CLI::Range(0.0, 10.0));
  r->add_option("--jobs", o.sel.jobs, "Races run at once (default: the machine's threads); results do not depend on it")
      ->check(CLI::Range(1, kMaxJobs))
      ->capture_default_str();
  add_picture(r, o.race_pic);
}

void add_render_command(CLI::App& app, Cli& o) {
  CLI::App* r = o.render = app.add_subcommand("render", "Render a saved run (trajectory.csv, plan.json) to PNG");
  r->add_option("--world", o.render_world, "Course terrain (.json) or MovingAI map (.map)")->required();
  r->add_option("--trajectory", o.render_csv, "trajectory.csv from run --out")->required();
  r->add_option("--plan", o.render_plan, "plan.json from run --out (draws the planned path)");
  r->add_option("--png", o.render_png, "PNG file to write")->required();
  r->add_option("--vehicle", o.render_vehicle, "drone or car (default: from the plan, else drone)")
      ->check(CLI::IsMember({"drone", "car"}));
  r->add_option("--cell-size", o.cell_size, "MovingAI cell size in metres");
  add_picture(r, o.render_pic);
}

void add_racers_command(CLI::App& app, Cli& o) {
  o.racers = app.add_subcommand("racers", "List the racers: NAME<TAB>VEHICLE<TAB>description, one per line");
  add_plugin_option(o.racers, o.racers_plugins);
  o.racers->add_flag("--params", o.racers_params,
                     "List the race options and each racer's parameters: NAME<TAB>KIND<TAB>RANGE<TAB>DEFAULT<TAB>help");
}

void add_sweep_command(CLI::App& app, Cli& o) {
  CLI::App* s = o.sweep_cmd =
      app.add_subcommand("sweep", "Race a grid of worlds x racers x seeds x options into JSON Lines");
  s->add_option("spec", o.sweep.spec, "Sweep spec (.json)")->required();
  s->add_option("--out", o.sweep.out, "Results, one JSON object per run (written whole at the end; resumable)");
  s->add_option("--shard", o.sweep.shard, "Race only shard K of N (runs whose index is K-1 modulo N)");
  o.sweep.jobs = hardware_jobs();
  s->add_option("--jobs", o.sweep.jobs,
                "Races run at once (default: the machine's threads); results do not depend on it")
      ->check(CLI::Range(1, kMaxJobs))
      ->capture_default_str();
  s->add_flag("--list", o.sweep.list, "Print the runs (one JSON object each) instead of racing them");
  add_plugin_option(s, o.sweep_plugins);
}

int dispatch(Cli& o) {
  if (*o.run) {
    WorldOverrides ov;
    if (!o.start_text.empty()) ov.start_m = parse_xz(o.start_text, "--start");
    if (!o.goal_text.empty()) ov.goal_m = parse_xz(o.goal_text, "--goal");
    if (*o.tol_opt) ov.goal_tolerance_m = o.goal_tol;
    ov.movingai_cell_size_m = o.cell_size;
    return cmd_run(o.world_path, ov, o.run_opt, o.out_dir, o.run_png, o.run_pic);
  }
  if (*o.render) {
    WorldOverrides rov;
    rov.movingai_cell_size_m = o.cell_size;
    return cmd_render(o.render_world, rov, o.render_csv, o.render_plan, o.render_png, o.render_vehicle, o.render_pic);
  }
  if (*o.racers) return cmd_racers(o.racers_plugins, o.racers_params);
  if (*o.db_merge_cmd) return cmd_db_merge(o.db_merge);
  if (*o.db_report_cmd) return cmd_db_report(o.db_report);
  if (*o.sweep_cmd) {
    load_plugins(o.sweep_plugins);
    return cmd_sweep(o.sweep);
  }
  return cmd_race(o.sel, o.race_opt, o.race_pic);
}

}  // namespace

void add_db_command(CLI::App& app, Cli& o) {
  CLI::App* db = app.add_subcommand("db", "The lap-time database (SQLite) of sweep results");
  db->require_subcommand(1);
  CLI::App* m = o.db_merge_cmd = db->add_subcommand("merge", "Merge sweep results into the database");
  m->add_option("results", o.db_merge.results, "Results files of vehsim sweep (.jsonl)")->required();
  m->add_option("--db", o.db_merge.db, "The database (created when missing)")->required();
  m->add_option("--ompl-logs", o.db_merge.ompl_logs,
                "Also write OMPL benchmark logs here (for ompl_benchmark_statistics and Planner Arena)");
  CLI::App* r = o.db_report_cmd = db->add_subcommand("report", "Plots and a summary table of the database");
  r->add_option("db", o.db_report.db, "The database")->required();
  r->add_option("--png-dir", o.db_report.png_dir, "Write the plots and report.md here")->required();
  r->add_option("--commit", o.db_report.commit, "The commit to report (default: the last merged)");
  r->add_option("--baseline", o.db_report.baseline, "A commit to compare with (the regression view)");
}

int main(int argc, char** argv) {
  CLI::App app{"vehsim: headless, deterministic drone and car races on Bullet physics"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every command");
  Cli o;
  add_run_command(app, o);
  add_race_command(app, o);
  add_render_command(app, o);
  add_racers_command(app, o);
  add_sweep_command(app, o);
  add_db_command(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, as every other error: what CLI11 says, without its "run with --help" advice.
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    std::cerr << "vehsim: error: " << what << "\n";
    return e.get_exit_code() == 0 ? 0 : kExitUsage;
  }
  try {
    register_builtin_racers();
    return with_flag_names({{"planner_iterations", "--iterations"}}, [&] { return dispatch(o); });
  } catch (const std::exception& e) {
    std::cerr << "vehsim: error: " << e.what() << "\n";
    return kExitUsage;
  }
}
