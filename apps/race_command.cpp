// `vehsim race`: racers over directories of worlds, leaderboards beside the course's times,
// snapshots, and lap-time baselines recorded or checked.
#include "cli_common.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/output_file.hpp"
#include "vehsim/sim/baseline.hpp"
#include "vehsim/sim/bound.hpp"
#include "vehsim/sim/race_io.hpp"
#include "vehsim/worlds/course_reference.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

namespace vehsim::cli {

namespace {

/// The circuits' laps under the leaderboard: each lap's time, the first from the standing start.
void print_laps(const std::vector<RaceResult>& results, int name_w) {
  bool header = false;
  for (const RaceResult& r : results) {
    if (r.laps == 0) continue;
    if (!header)
      std::printf("\n%-*s %5s %10s  %s\n", name_w, "circuit", "laps", "best_lap_s", "lap_times_s"), header = true;
    const std::optional<double> best = r.best_lap_s();
    std::printf("%-*s %5d %10s ", name_w, r.world.c_str(), r.laps, best ? fmt(*best).c_str() : "-");
    for (const double t : r.lap_times_s) std::printf(" %s", fmt(t).c_str());
    std::printf("\n");
  }
}

void print_leaderboard(const Racer& racer, const std::vector<RaceResult>& results, std::uint64_t seed) {
  const bool car = racer.vehicle().kind() == VehicleKind::kCar;
  int name_w = 10;
  for (const RaceResult& r : results) name_w = std::max(name_w, static_cast<int>(r.world.size()));
  std::printf("%s race (%s), seed %llu (times in seconds; course times from the DD2438 results table)\n",
              racer.name().c_str(), to_string(racer.vehicle().kind()), static_cast<unsigned long long>(seed));
  if (car)
    std::printf("%-*s %8s %6s %10s %7s %8s %6s %8s %9s %10s %8s %8s %8s %8s\n", name_w, "world", "time_s", "hits",
                "course_s", "ratio", "bound_s", "gap", "plan_ms", "path_m", "shortest_m", "rev_s", "min_r_m", "climb_m",
                "clear_m");
  else
    std::printf("%-*s %8s %6s %10s %7s %11s %8s %6s %8s %9s %10s %8s %8s\n", name_w, "world", "time_s", "hits",
                "course_s", "ratio", "achievable", "bound_s", "gap", "plan_ms", "path_m", "shortest_m", "climb_m",
                "clear_m");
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
    // The bound vehsim computes for this world and vehicle, and the race's gap to it.
    const std::string bound = r.lower_bound_s ? fmt(*r.lower_bound_s) : "-";
    const std::string gap = r.gap() ? fmt(*r.gap(), "%.3f") : "-";
    if (car)
      std::printf("%-*s %8s %6d %10s %7s %8s %6s %8.1f %9.1f %10s %8.2f %8.2f %8.1f %8.2f\n", name_w, r.world.c_str(),
                  time.c_str(), r.collisions, course_s.c_str(), ratio.c_str(), bound.c_str(), gap.c_str(),
                  r.planning_time_s * 1000, r.path_length_m, ref ? fmt(ref->car_shortest_path_m, "%.1f").c_str() : "-",
                  r.metric("reversing_s").value_or(NAN), r.metric("min_turn_radius_m").value_or(NAN), r.climb_m,
                  r.min_ground_clearance_m);
    else
      std::printf("%-*s %8s %6d %10s %7s %11s %8s %6s %8.1f %9.1f %10s %8.1f %8.2f\n", name_w, r.world.c_str(),
                  time.c_str(), r.collisions, course_s.c_str(), ratio.c_str(),
                  ref ? fmt(ref->drone_achievable_s).c_str() : "-", bound.c_str(), gap.c_str(),
                  r.planning_time_s * 1000, r.path_length_m,
                  ref ? fmt(ref->drone_shortest_path_m, "%.1f").c_str() : "-", r.climb_m, r.min_ground_clearance_m);
  }
  if (total_course > 0)
    std::printf("%-*s %8.2f %6s %10s\n", name_w, "course total", total, "", fmt(total_course).c_str());
  print_laps(results, name_w);
}

/// One race of a race command: a racer on a loaded world with a seed.
struct RaceTask {
  std::string racer;
  const World* world;
  std::uint64_t seed;
};

/// A finished race faster than its certified lower bound means the bound or the simulation is
/// wrong: `--check` counts it as a regression.
void beats_bound(const RaceResult& r, Comparison& cmp) {
  constexpr double kSameTimeS = 1e-9;  // a race may end exactly at its bound (a straight flight)
  if (!r.finished || !r.lower_bound_s || r.race_time_s + kSameTimeS >= *r.lower_bound_s) return;
  cmp.regression = true;
  cmp.verdict += " UNDER ITS BOUND " + fmt(*r.lower_bound_s) + " s";
}

/// Races every task on `jobs` threads; results in task order, identical for any `jobs`. The
/// threads go to the races first: a racer plans on its own threads only when races are fewer.
std::vector<RaceResult> race_all(const std::vector<RaceTask>& tasks, const CommonOptions& c, int jobs) {
  const int planner_threads = std::max<int>(1, jobs / std::max<std::size_t>(1, tasks.size()));
  BoundCache bounds;  // racers of one vehicle on one world share its bound
  return parallel_map<RaceResult>(tasks.size(), jobs, [&](std::size_t k) {
    const RaceTask& t = tasks[k];
    CommonOptions one = c;
    one.seed = t.seed;
    return race(*t.world, t.racer, one, planner_threads, &bounds);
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
    Comparison cmp = compare_run(old_run, now, tol);
    beats_bound(results[k], cmp);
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

}  // namespace

int cmd_race(const RaceSelection& sel, const CommonOptions& c, const PictureOptions& pic) {
  load_plugins(c.plugins);
  if (!sel.check.empty()) return check_baseline(sel, c);
  if (!sel.write_baseline.empty()) check_output_file(sel.write_baseline, "--write-baseline");
  const auto make_dir = [](const std::string& dir, const char* flag) {
    check_output_dir(dir, flag);
    std::error_code mk;
    std::filesystem::create_directories(dir, mk);
    if (mk) throw InputError(dir, flag, "cannot create directory (" + mk.message() + ")");
  };
  if (!sel.png_dir.empty()) pic.parsed(), make_dir(sel.png_dir, "--png-dir");
  if (!sel.video_dir.empty()) pic.video(), make_dir(sel.video_dir, "--video-dir");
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
    if (!all_json.empty()) all_json += ',';
    all_json += summary_json(r);
    baseline.runs.push_back(baseline_run(r));
    if (!sel.png_dir.empty())
      write_snapshot(*tasks[k].world, r, sel.png_dir + "/" + tasks[k].world->name + "_" + tasks[k].racer + ".png", pic);
    if (!sel.video_dir.empty())
      write_race_video(*tasks[k].world, r, sel.video_dir + "/" + tasks[k].world->name + "_" + tasks[k].racer + ".mp4",
                       pic);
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

}  // namespace vehsim::cli
