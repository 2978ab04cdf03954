// vehsim: headless vehicle races on course terrains and grid maps.
//
// Exit status: 0 finished, 3 ran but did not finish, 2 bad input or usage.
#include "vehsim/sim/course_reference.hpp"
#include "vehsim/sim/race.hpp"
#include "vehsim/sim/race_io.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#ifndef VEHSIM_WORLDS_DIR
#define VEHSIM_WORLDS_DIR "worlds/dd2438"
#endif

namespace {

using namespace vehsim;

constexpr int kExitFinished = 0;
constexpr int kExitUsage = 2;
constexpr int kExitNotFinished = 3;

struct CommonOptions {
  std::string vehicle;  ///< "drone", "car"; empty: both (race), drone (run)
  std::uint64_t seed = 1;
  bool json = false;
  long iterations = RaceOptions{}.planner_iterations;
  long iterations_after_solution = RaceOptions{}.planner_iterations_after_solution;
  bool no_penalty = false;
};

GroundPoint parse_xz(const std::string& text, const char* flag) {
  double x = 0, z = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%c", &x, &z, &tail) != 2 || !std::isfinite(x) || !std::isfinite(z))
    throw InputError("(command line)", flag, "expected X,Z in metres, got '" + text + "'");
  return {x, z};
}

RaceOptions race_options(const CommonOptions& c) {
  RaceOptions o;
  o.seed = c.seed;
  o.planner_iterations = c.iterations;
  o.planner_iterations_after_solution = c.iterations_after_solution;
  o.collision_penalty = !c.no_penalty;
  return o;
}

RaceResult race(const World& w, const std::string& vehicle, const CommonOptions& c) {
  if (vehicle == "car") return run_car_race(w, race_options(c));
  return run_drone_race(w, race_options(c));
}

void add_common(CLI::App* cmd, CommonOptions& c) {
  cmd->add_option("--vehicle", c.vehicle, "Vehicle to race: drone or car (run: drone; race: both)")
      ->check(CLI::IsMember({"drone", "car"}));
  cmd->add_option("--seed", c.seed, "Planner seed; the same seed gives a bit-identical run")->capture_default_str();
  cmd->add_option("--iterations", c.iterations, "RRT* iteration budget (hard cap)")
      ->check(CLI::Range(1L, 10000000L))
      ->capture_default_str();
  cmd->add_option("--iterations-after-solution", c.iterations_after_solution,
                  "Stop RRT* this many iterations after its first solution (0: use the whole budget)")
      ->check(CLI::Range(0L, 10000000L))
      ->capture_default_str();
  cmd->add_flag("--no-penalty", c.no_penalty, "Do not halve the acceleration limit on a collision");
  cmd->add_flag("--json", c.json, "Print results as JSON on stdout");
}

std::string fmt(double v, const char* f = "%.2f") {
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

int cmd_run(const std::string& world_path, const WorldOverrides& ov, const CommonOptions& c, const std::string& out) {
  const World w = load_world(world_path, ov);
  const RaceResult r = race(w, c.vehicle.empty() ? "drone" : c.vehicle, c);
  if (!out.empty()) write_race_outputs(r, out);
  if (c.json) {
    std::cout << summary_json(r).dump() << "\n";
  } else {
    std::cout << r.world << " " << r.vehicle << ": " << (r.finished ? "finished" : "did not finish") << " in "
              << fmt(r.race_time_s) << " s, " << r.collisions << " collisions, planned in "
              << fmt(r.planning_time_s * 1000, "%.1f") << " ms, path " << fmt(r.path_length_m, "%.1f") << " m\n";
  }
  return r.finished ? kExitFinished : kExitNotFinished;
}

void print_leaderboard(const std::string& vehicle, const std::vector<RaceResult>& results, std::uint64_t seed) {
  const bool car = vehicle == "car";
  std::printf("%s race, seed %llu (times in seconds; course times from the DD2438 results table)\n", vehicle.c_str(),
              static_cast<unsigned long long>(seed));
  if (car)
    std::printf("%-10s %8s %6s %10s %7s %8s %9s %10s %8s %8s\n", "world", "time_s", "hits", "course_s", "ratio",
                "plan_ms", "path_m", "shortest_m", "rev_s", "min_r_m");
  else
    std::printf("%-10s %8s %6s %10s %7s %11s %8s %8s %9s %10s\n", "world", "time_s", "hits", "course_s", "ratio",
                "achievable", "bound_s", "plan_ms", "path_m", "shortest_m");
  double total = 0, total_course = 0;
  for (const RaceResult& r : results) {
    const auto ref = course_reference(r.world);
    const double course = ref ? (car ? ref->best_car_s : ref->best_drone_s) : NAN;
    total += r.race_time_s;
    total_course += course;
    const std::string time = r.finished ? fmt(r.race_time_s) : std::string("DNF");
    const std::string course_s = ref ? fmt(course) : "-", ratio = ref ? fmt(r.race_time_s / course, "%.3f") : "-";
    if (car)
      std::printf("%-10s %8s %6d %10s %7s %8.1f %9.1f %10s %8.2f %8.2f\n", r.world.c_str(), time.c_str(), r.collisions,
                  course_s.c_str(), ratio.c_str(), r.planning_time_s * 1000, r.path_length_m,
                  ref ? fmt(ref->car_shortest_path_m, "%.1f").c_str() : "-", r.reversing_s, r.min_turn_radius_m);
    else
      std::printf("%-10s %8s %6d %10s %7s %11s %8s %8.1f %9.1f %10s\n", r.world.c_str(), time.c_str(), r.collisions,
                  course_s.c_str(), ratio.c_str(), ref ? fmt(ref->drone_achievable_s).c_str() : "-",
                  ref ? fmt(ref->drone_lower_bound_s).c_str() : "-", r.planning_time_s * 1000, r.path_length_m,
                  ref ? fmt(ref->drone_shortest_path_m, "%.1f").c_str() : "-");
  }
  std::printf("%-10s %8.2f %6s %10s\n", "total", total, "", std::isnan(total_course) ? "-" : fmt(total_course).c_str());
}

int cmd_race(const std::string& dir, const CommonOptions& c) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  if (ec) throw InputError(dir, "--worlds", "cannot read directory (" + ec.message() + ")");
  if (files.empty()) throw InputError(dir, "--worlds", "no .json terrains in this directory");
  std::sort(files.begin(), files.end());

  const std::vector<std::string> vehicles =
      c.vehicle.empty() ? std::vector<std::string>{"drone", "car"} : std::vector<std::string>{c.vehicle};
  nlohmann::json all = nlohmann::json::array();
  bool all_finished = true;
  for (const std::string& vehicle : vehicles) {
    std::vector<RaceResult> results;
    for (const std::string& f : files) {
      std::cerr << "racing " << vehicle << " on " << f << "\n";
      const World w = load_world(f);
      results.push_back(race(w, vehicle, c));
      all_finished = all_finished && results.back().finished;
      all.push_back(summary_json(results.back()));
    }
    if (!c.json) {
      if (vehicle != vehicles.front()) std::printf("\n");
      print_leaderboard(vehicle, results, c.seed);
    }
  }
  if (c.json) std::cout << all.dump() << "\n";
  return all_finished ? kExitFinished : kExitNotFinished;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vehsim: headless, deterministic drone and car races on Bullet physics"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every command");

  CommonOptions run_opt, race_opt;
  std::string world_path, out_dir, start_text, goal_text;
  WorldOverrides ov;
  double goal_tol = 0, cell_size = 1.0;
  CLI::App* run = app.add_subcommand("run", "Run one race and report it");
  run->add_option("--world", world_path, "Course terrain (.json) or MovingAI map (.map)")->required();
  add_common(run, run_opt);
  run->add_option("--out", out_dir, "Write trajectory.csv, plan.json and summary.json here");
  run->add_option("--start", start_text, "Start X,Z in metres (overrides the world's)");
  run->add_option("--goal", goal_text, "Goal X,Z in metres (overrides the world's)");
  auto* tol_opt = run->add_option("--goal-tolerance", goal_tol, "Goal tolerance in metres (default 10)");
  run->add_option("--cell-size", cell_size, "MovingAI cell size in metres")->capture_default_str();

  std::string worlds_dir = VEHSIM_WORLDS_DIR;
  CLI::App* race_cmd = app.add_subcommand("race", "Race every terrain in a directory and print a leaderboard");
  add_common(race_cmd, race_opt);
  race_cmd->add_option("--worlds", worlds_dir, "Directory of course terrains")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }
  try {
    if (*run) {
      if (!start_text.empty()) ov.start_m = parse_xz(start_text, "--start");
      if (!goal_text.empty()) ov.goal_m = parse_xz(goal_text, "--goal");
      if (*tol_opt) ov.goal_tolerance_m = goal_tol;
      ov.movingai_cell_size_m = cell_size;
      return cmd_run(world_path, ov, run_opt, out_dir);
    }
    return cmd_race(worlds_dir, race_opt);
  } catch (const InputError& e) {
    std::cerr << "vehsim: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "vehsim: error: " << e.what() << "\n";
    return kExitUsage;
  }
}
