#include "replay_command.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/render/replay.hpp"
#include "vehsim/sim/race_io.hpp"

#include <filesystem>
#include <set>

namespace vehsim {

namespace fs = std::filesystem;

namespace {

/// A saved run: its trajectory and plan drawn, its summary for the label and the finish.
struct SavedRun {
  VideoRun video;
  RaceResult summary;
};

SavedRun read_saved_run(const std::string& dir, const World& w) {
  if (!fs::is_directory(dir)) throw InputError(dir, "run", "expected a directory written by vehsim run --out");
  SavedRun run;
  const std::string summary = (fs::path(dir) / "summary.json").string();
  run.summary = parse_summary_json(read_input_file(summary), summary);
  if (run.summary.world != w.name)
    throw InputError(summary, "world", "raced on " + run.summary.world + "; the replay's world is " + w.name);
  SnapshotScene& s = run.video.scene;
  s.world = &w;
  s.vehicle = run.summary.vehicle;
  s.goal_radius_m = w.goal_tolerance_m;
  read_trajectory_csv((fs::path(dir) / "trajectory.csv").string(), s);
  const std::string plan = (fs::path(dir) / "plan.json").string();
  if (fs::exists(plan)) read_plan_json(plan, s);
  if (run.summary.finished) run.video.finish_s = run.summary.race_time_s;
  return run;
}

/// Each run's label: its racer, its seed, or both, whichever tells the runs apart; else its
/// directory's name.
void label_runs(std::vector<SavedRun>& runs, const std::vector<std::string>& dirs) {
  std::set<std::string> racers;
  std::set<std::uint64_t> seeds;
  for (const SavedRun& r : runs) racers.insert(r.summary.racer), seeds.insert(r.summary.seed);
  const bool by_racer = racers.size() > 1, by_seed = seeds.size() > 1;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::string label;
    if (by_racer) label = runs[k].summary.racer;
    if (by_seed) label += (label.empty() ? "SEED " : " SEED ") + std::to_string(runs[k].summary.seed);
    if (label.empty()) {  // the same racer and seed: another build, say; the directory tells
      fs::path p = fs::path(dirs[k]).lexically_normal();
      if (p.filename().empty()) p = p.parent_path();
      label = p.filename().string();
    }
    runs[k].video.label = label;
  }
}

}  // namespace

int cmd_replay(const ReplayArgs& a) {
  WorldOverrides ov;
  ov.movingai_cell_size_m = a.cell_size_m;
  const World w = load_world(a.world, ov);
  check_video_target(a.video, "--video", a.pic);
  std::vector<SavedRun> runs;
  for (const std::string& dir : a.runs) runs.push_back(read_saved_run(dir, w));
  label_runs(runs, a.runs);
  std::vector<VideoRun> videos;
  for (const SavedRun& r : runs) videos.push_back(r.video);
  write_video(videos, a.pic.video(), a.video);
  return cli::kExitFinished;
}

}  // namespace vehsim
