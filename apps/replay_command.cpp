#include "replay_command.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/input_file.hpp"
#include "vehsim/render/race_snapshot.hpp"
#include "vehsim/render/replay.hpp"
#include "vehsim/sim/options.hpp"
#include "vehsim/sim/race_io.hpp"
#include "vehsim/sweeps/lap_db.hpp"

#include <filesystem>
#include <set>

namespace vehsim {

namespace fs = std::filesystem;

namespace {

/// A run of the replay: what it draws, and what labels it (racer, seed, the commit of a line).
struct SavedRun {
  VideoRun video;
  RaceResult result;
  std::string commit;
};

/// A directory of `run --out`: its trajectory and plan drawn, its summary for the label.
SavedRun read_saved_run(const std::string& dir, const World& w) {
  SavedRun run;
  const std::string summary = (fs::path(dir) / "summary.json").string();
  run.result = parse_summary_json(read_input_file(summary), summary);
  if (run.result.world != w.name)
    throw InputError(summary, "world", "raced on " + run.result.world + "; the replay's world is " + w.name);
  SnapshotScene& s = run.video.scene;
  s.world = &w;
  s.vehicle = run.result.vehicle;
  s.goal_radius_m = w.goal_tolerance_m;
  read_trajectory_csv((fs::path(dir) / "trajectory.csv").string(), s);
  const std::string plan = (fs::path(dir) / "plan.json").string();
  if (fs::exists(plan)) read_plan_json(plan, s);
  if (run.result.finished) run.video.finish_s = run.result.race_time_s;
  return run;
}

/// A results line (of a sweep's file or the database) raced again on `w`: the same trajectory,
/// checked by its hash, since races are deterministic.
SavedRun race_line_again(const std::string& text, const std::string& file, std::size_t line, const World& w) {
  const ResultRow row = parse_result_line(text, line, file);
  const std::string field = "line " + std::to_string(line);
  if (!row.refused.empty()) throw InputError(file, field, "a refused run has no race to replay");
  if (row.world.find('#') != std::string::npos)
    throw InputError(file, field, "a MovingAI query is replayed from its directory of run --out only");
  if (fs::path(row.world).stem().string() != w.name)
    throw InputError(file, field, "raced on " + row.world + "; the replay's world is " + w.name);
  const Racer& racer = cli::racer_named(row.racer);
  RaceOptions options;
  options.seed = row.seed;
  for (const auto& [name, value] : row.option_values) set_option(options, racer, name, value, file, field);
  SavedRun run;
  run.result = run_race(w, racer, options);
  if (run.result.trajectory_hash != row.trajectory_hash)
    throw InputError(file, field,
                     "raced again, the run's trajectory differs from the line's (hash " + run.result.trajectory_hash +
                         ", the line's " + row.trajectory_hash + "): the line is of commit " + row.git_commit +
                         ", which this build does not reproduce");
  run.video = race_video_run(w, run.result);
  run.commit = row.git_commit;
  return run;
}

/// The text of line `n` of a results file.
std::string results_line(const std::string& file, std::size_t n) {
  LineReader in(file, kMaxResultLineBytes);
  std::string text;
  while (in.next(text))
    if (in.line_number() == n) return text;
  throw InputError(file, "line " + std::to_string(n), "the file has " + std::to_string(in.line_number()) + " lines");
}

/// A run named on the command line: a directory, FILE:LINE of a results file, or DB:ID.
SavedRun read_run(const std::string& arg, const World& w) {
  if (fs::is_directory(arg)) return read_saved_run(arg, w);
  const std::size_t colon = arg.rfind(':');
  std::size_t n = 0;
  if (colon == std::string::npos || colon + 1 == arg.size() ||
      arg.find_first_not_of("0123456789", colon + 1) != std::string::npos ||
      (n = std::stoull(arg.substr(colon + 1))) == 0)
    throw InputError(arg, "run", "expected a directory of run --out, RESULTS.jsonl:LINE or DB.sqlite:ID");
  const std::string file = arg.substr(0, colon);
  const std::string ext = fs::path(file).extension().string();
  if (ext == ".sqlite" || ext == ".db")
    return race_line_again(stored_result_line(file, static_cast<long long>(n)), file, n, w);
  return race_line_again(results_line(file, n), file, n, w);
}

/// Each run's label: its racer, its seed and its commit, those that tell the runs apart; else
/// its name on the command line.
void label_runs(std::vector<SavedRun>& runs, const std::vector<std::string>& args) {
  std::set<std::string> racers, commits;
  std::set<std::uint64_t> seeds;
  for (const SavedRun& r : runs) racers.insert(r.result.racer), seeds.insert(r.result.seed), commits.insert(r.commit);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::string label;
    const auto add = [&](const std::string& part) { label += (label.empty() ? "" : " ") + part; };
    if (racers.size() > 1) add(runs[k].result.racer);
    if (seeds.size() > 1) add("SEED " + std::to_string(runs[k].result.seed));
    if (commits.size() > 1 && !runs[k].commit.empty()) add(runs[k].commit.substr(0, 7));
    if (label.empty()) {  // the same racer and seed: another build, say; its name tells
      fs::path p = fs::path(args[k]).lexically_normal();
      if (p.filename().empty()) p = p.parent_path();
      label = p.filename().string();
    }
    runs[k].video.label = label;
  }
}

}  // namespace

int cmd_replay(const ReplayArgs& a) {
  cli::load_plugins(a.plugins);
  const World w = load_world(a.world, a.world_overrides);
  check_video_target(a.video, "--video", a.pic);
  std::vector<SavedRun> runs;
  for (const std::string& arg : a.runs) runs.push_back(read_run(arg, w));
  label_runs(runs, a.runs);
  std::vector<VideoRun> videos;
  for (const SavedRun& r : runs) videos.push_back(r.video);
  write_video(videos, a.pic.video(), a.video);
  return cli::kExitFinished;
}

}  // namespace vehsim
