// vehsim: headless vehicle races on course terrains and grid maps.
//
// Exit status: 0 finished, 3 ran but did not finish, 2 bad input or usage, 4 lap-time regression.
#include "cli_common.hpp"
#include "db_command.hpp"
#include "flag_errors.hpp"
#include "replay_command.hpp"
#include "sweep_command.hpp"
#include "vehsim/core/output_file.hpp"
#include "vehsim/core/parallel.hpp"
#include "vehsim/core/parse_number.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/render/race_snapshot.hpp"
#include "vehsim/render/replay.hpp"
#include "vehsim/sim/baseline.hpp"
#include "vehsim/sim/bound.hpp"
#include "vehsim/sim/options.hpp"
#include "vehsim/sim/plugin.hpp"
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
#ifndef VEHSIM_CIRCUIT_WORLDS_DIR
#define VEHSIM_CIRCUIT_WORLDS_DIR "worlds/circuits"
#endif

namespace {

using namespace vehsim;
using namespace vehsim::cli;

void add_picture(CLI::App* cmd, PictureOptions& p) {
  cmd->add_option("--view", p.view, "View of pictures and videos: top, oblique, or chase (videos only)")
      ->check(CLI::IsMember({"top", "oblique", "chase"}))
      ->capture_default_str();
  cmd->add_option("--size", p.size, "Size WxH in pixels (default: 1600x1200 for pictures, 1280x720 for videos)");
  cmd->add_option("--fps", p.fps, "Video frames per second")->capture_default_str();
  cmd->add_option("--speed", p.speed, "Video playback factor: 2 plays the race at twice real time")
      ->capture_default_str();
}

void add_plugin_option(CLI::App* cmd, std::vector<std::string>& plugins) {
  cmd->add_option("--plugin", plugins, "Shared library that registers racers (repeatable)");
}

/// Seeds are whole numbers from 0 to kMaxSeed, written as such: no sign, no wrapping.
CLI::Validator seed_check() {
  return CLI::Validator(
      [](std::string& text) {
        std::uint64_t v = 0;
        if (!parse_number_exact(text, &v) || v > kMaxSeed)
          return "expected a whole number from 0 to " + std::to_string(kMaxSeed) + ", got '" + text + "'";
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
  cmd->add_option(
      "--set", c.sets,
      "NAME=VALUE: a race option or a parameter of the racer, by name (repeatable; vehsim racers --params)");
  cmd->add_flag("--json", c.json, "Print results as JSON on stdout");
}

int cmd_run(const std::string& world_path, const WorldOverrides& ov, const CommonOptions& c, const std::string& out,
            const std::string& png, const std::string& video, const PictureOptions& pic) {
  load_plugins(c.plugins);
  const std::vector<std::string> racers = chosen_racers(c, {"drone"});
  if (racers.size() != 1) throw InputError("(command line)", "--racer", "run races one racer; use race for several");
  const World w = load_world(world_path, ov);
  // Every output target and picture option is checked before the race, not after it.
  if (!png.empty()) pic.parsed(), check_output_file(png, "--png");
  if (!out.empty()) check_output_dir(out, "--out");
  if (!video.empty()) check_video_target(video, "--video", pic);
  const RaceResult r = race(w, racers.front(), c);
  if (!out.empty()) write_race_outputs(r, out);
  if (!png.empty()) write_snapshot(w, r, png, pic);
  if (!video.empty()) write_race_video(w, r, video, pic);
  if (c.json) {
    std::cout << summary_json(r) << "\n";
  } else {
    const std::string outcome = r.finished           ? "finished in " + fmt(r.race_time_s) + " s"
                                : !r.retired.empty() ? "retired after " + fmt(r.end_time_s()) + " s (" + r.retired + ")"
                                                     : "did not finish in " + fmt(r.race_time_s) + " s";
    std::cout << r.world << " " << r.racer << ": " << outcome << ", " << r.collisions << " collisions, planned in "
              << fmt(r.planning_time_s * 1000, "%.1f") << " ms, path " << fmt(r.path_length_m, "%.1f") << " m\n";
  }
  return r.finished ? kExitFinished : kExitNotFinished;
}

int cmd_render(const std::string& world_path, const WorldOverrides& ov, const std::string& csv,
               const std::string& plan_path, const std::string& png, const std::string& video, std::string vehicle,
               const PictureOptions& pic) {
  const World w = load_world(world_path, ov);
  if (png.empty() && video.empty()) throw InputError("(command line)", "--png", "render needs --png or --video");
  if (!png.empty()) pic.parsed(), check_output_file(png, "--png");
  if (!video.empty()) check_video_target(video, "--video", pic);
  SnapshotScene s;
  s.world = &w;
  s.goal_radius_m = w.goal_tolerance_m;
  read_trajectory_csv(csv, s);
  std::optional<VehicleKind> kind = vehicle_kind(vehicle);  // --vehicle, when given
  if (!plan_path.empty()) {
    const std::optional<VehicleKind> planned = read_plan_json(plan_path, s);
    if (!kind) kind = planned;
  }
  s.vehicle = kind.value_or(VehicleKind::kDrone);
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s  %s  REPLAY %.2f S", w.name.c_str(), to_string(s.vehicle), s.driven.back().t_s);
  s.title = buf;
  if (!png.empty()) write_png(render_snapshot(s, pic.parsed()), png);
  if (!video.empty()) {
    std::snprintf(buf, sizeof buf, "%s  %s  REPLAY", w.name.c_str(), to_string(s.vehicle));
    s.title = buf;
    write_video({VideoRun{s, to_string(s.vehicle), std::nullopt}}, pic.video(), video);
  }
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
  std::string world_path, out_dir, start_text, goal_text, run_png, run_video;
  double goal_tol = 0, cell_size = 1.0;
  PictureOptions run_pic, race_pic, render_pic;
  RaceSelection sel;
  std::string render_world, render_csv, render_plan, render_png, render_video, render_vehicle;
  std::vector<std::string> racers_plugins;
  bool racers_params = false;
  SweepArgs sweep;
  std::vector<std::string> sweep_plugins;
  DbMergeArgs db_merge;
  DbReportArgs db_report;
  ReplayArgs replay;
  CLI::App *run = nullptr, *race = nullptr, *render = nullptr, *racers = nullptr, *sweep_cmd = nullptr;
  CLI::App *db_merge_cmd = nullptr, *db_report_cmd = nullptr, *replay_cmd = nullptr, *bound_cmd = nullptr;
  std::string bound_world, bound_vehicle;
  int laps = 1;
  /// A command's --goal-tolerance, --cell-size and --laps, to tell whether they were given.
  struct WorldFlags {
    CLI::Option *tolerance = nullptr, *cell = nullptr, *laps = nullptr;
  };
  WorldFlags run_flags, bound_flags, render_flags, replay_flags;

  /// The --start, --goal, --goal-tolerance, --cell-size and --laps that `run`, `bound`,
  /// `render` and `replay` share; a --cell-size given replaces a ROS map's resolution too.
  WorldOverrides overrides(const WorldFlags& f) const {
    WorldOverrides ov;
    if (!start_text.empty()) ov.start_m = parse_xz(start_text, "--start");
    if (!goal_text.empty()) ov.goal_m = parse_xz(goal_text, "--goal");
    if (*f.tolerance) ov.goal_tolerance_m = goal_tol;
    ov.movingai_cell_size_m = cell_size;
    if (*f.cell) ov.map_resolution_m = cell_size;
    if (*f.laps) ov.laps = laps;
    return ov;
  }
};

/// Adds the options that place a race on a world (Cli::overrides reads them) to `a`.
Cli::WorldFlags add_world_flags(CLI::App* a, Cli& o) {
  a->add_option("--start", o.start_text, "Start X,Z in metres (overrides the world's; a MovingAI map needs it)");
  a->add_option("--goal", o.goal_text, "Goal X,Z in metres (overrides the world's; a MovingAI map needs it)");
  Cli::WorldFlags f;
  f.tolerance = a->add_option("--goal-tolerance", o.goal_tol, "Goal tolerance in metres (default 10)");
  f.cell = a->add_option("--cell-size", o.cell_size,
                         "Metres per cell of a MovingAI map (default 1), or of a ROS map in place of its resolution")
               ->capture_default_str();
  f.laps = a->add_option("--laps", o.laps, "Laps of a circuit (a TUM track file, .csv; default 1)");
  return f;
}

void add_run_command(CLI::App& app, Cli& o) {
  o.run = app.add_subcommand("run", "Run one race and report it");
  o.run
      ->add_option("--world", o.world_path,
                   "Course terrain (.json), MovingAI map (.map), ROS map (.yaml) or circuit (.csv)")
      ->required();
  add_common(o.run, o.run_opt);
  o.run->add_option("--out", o.out_dir, "Write trajectory.csv, plan.json and summary.json here");
  o.run_flags = add_world_flags(o.run, o);
  o.run->add_option("--png", o.run_png, "Write a snapshot of the run to this PNG file");
  o.run->add_option("--video", o.run_video, "Write a video of the run to this file (.mp4: H.264; .gif)");
  add_picture(o.run, o.run_pic);
}

void add_race_command(CLI::App& app, Cli& o) {
  o.sel.worlds_dirs = {VEHSIM_WORLDS_DIR, VEHSIM_HEIGHTFIELD_WORLDS_DIR, VEHSIM_CIRCUIT_WORLDS_DIR};
  CLI::App* r = o.race = app.add_subcommand("race", "Race every terrain in a directory and print a leaderboard");
  add_common(r, o.race_opt);
  r->add_option("--worlds", o.sel.worlds_dirs,
                "Directories of worlds (.json files: course terrains, circuits; repeatable)")
      ->capture_default_str();
  r->add_option("--only", o.sel.only, "Race only these terrains (file names without .json)");
  r->add_option("--png-dir", o.sel.png_dir, "Write one snapshot per terrain and racer here");
  r->add_option("--video-dir", o.sel.video_dir, "Write one video per terrain and racer here (WORLD_RACER.mp4)");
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
  CLI::App* r = o.render =
      app.add_subcommand("render", "Render a saved run (trajectory.csv, plan.json) to a PNG or a video");
  r->add_option("--world", o.render_world,
                "Course terrain (.json), MovingAI map (.map), ROS map (.yaml) or circuit (.csv)")
      ->required();
  r->add_option("--trajectory", o.render_csv, "trajectory.csv from run --out")->required();
  r->add_option("--plan", o.render_plan, "plan.json from run --out (draws the planned path)");
  r->add_option("--png", o.render_png, "PNG file to write");
  r->add_option("--video", o.render_video, "Video file to write (.mp4: H.264; .gif)");
  r->add_option("--vehicle", o.render_vehicle, "drone or car (default: from the plan, else drone)")
      ->check(CLI::IsMember({"drone", "car"}));
  o.render_flags = add_world_flags(r, o);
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
  s->add_flag("--isolate", o.sweep.isolate,
              "Race each run in a child process: a racer that crashes costs only its own run (recorded as refused)");
  add_plugin_option(s, o.sweep_plugins);
}

/// `vehsim bound`: each vehicle's certified lower bound on the world, with what it assumes.
int cmd_bound(const std::string& world_path, const WorldOverrides& ov, const std::string& vehicle) {
  const World w = load_world(world_path, ov);
  for (const char* name : {"drone", "car"}) {
    if (!vehicle.empty() && vehicle != name) continue;
    const RaceBound b = race_bound(w, racer_named(name).vehicle());
    std::cout << w.name << " " << name << ": "
              << (b.lower_bound_s ? "lower bound " + fmt(*b.lower_bound_s) + " s (" + b.assumes + ")" : b.assumes)
              << "\n";
  }
  return kExitFinished;
}

void add_bound_command(CLI::App& app, Cli& o) {
  CLI::App* b = o.bound_cmd = app.add_subcommand("bound", "Print the certified lower bound on a world's race time");
  b->add_option("--world", o.bound_world,
                "Course terrain (.json), MovingAI map (.map), ROS map (.yaml) or circuit (.csv)")
      ->required();
  b->add_option("--vehicle", o.bound_vehicle, "drone or car (default: both)")->check(CLI::IsMember({"drone", "car"}));
  o.bound_flags = add_world_flags(b, o);
}

void add_replay_command(CLI::App& app, Cli& o) {
  CLI::App* r = o.replay_cmd =
      app.add_subcommand("replay", "Race saved runs against each other on one clock, as a video (a ghost replay)");
  r->add_option("runs", o.replay.runs,
                "Runs: directories of vehsim run --out, RESULTS.jsonl:LINE or DB.sqlite:ID (raced again)")
      ->required();
  add_plugin_option(r, o.replay.plugins);
  r->add_option("--world", o.replay.world, "The world they raced on")->required();
  r->add_option("--video", o.replay.video, "Video file to write (.mp4: H.264; .gif)")->required();
  o.replay_flags = add_world_flags(r, o);
  add_picture(r, o.replay.pic);
}

int dispatch(Cli& o) {
  if (*o.run) {
    return cmd_run(o.world_path, o.overrides(o.run_flags), o.run_opt, o.out_dir, o.run_png, o.run_video, o.run_pic);
  }
  if (*o.render) {
    return cmd_render(o.render_world, o.overrides(o.render_flags), o.render_csv, o.render_plan, o.render_png,
                      o.render_video, o.render_vehicle, o.render_pic);
  }
  if (*o.racers) return cmd_racers(o.racers_plugins, o.racers_params);
  if (*o.replay_cmd) {
    o.replay.world_overrides = o.overrides(o.replay_flags);
    return cmd_replay(o.replay);
  }
  if (*o.bound_cmd) return cmd_bound(o.bound_world, o.overrides(o.bound_flags), o.bound_vehicle);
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
  add_replay_command(app, o);
  add_bound_command(app, o);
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
    // The library names the fields its errors are about; here they are the flags that set them.
    return with_flag_names({{"planner_iterations", "--iterations"},
                            {"start", "--start"},
                            {"goal", "--goal"},
                            {"goal_tolerance_m", "--goal-tolerance"},
                            {"cell_size_m", "--cell-size"},
                            {"output directory", "--out"},
                            {"plugin", "--plugin"}},
                           [&] { return dispatch(o); });
  } catch (const std::exception& e) {
    std::cerr << "vehsim: error: " << e.what() << "\n";
    return kExitUsage;
  }
}
