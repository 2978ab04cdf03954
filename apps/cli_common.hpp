// What the command line's race commands share: exit codes, the options of run and race, and the
// one race they all go through. Internal to the vehsim program.
#pragma once

#include "vehsim/core/parallel.hpp"
#include "vehsim/render/snapshot.hpp"
#include "vehsim/render/video.hpp"
#include "vehsim/sim/racer.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace vehsim::cli {

constexpr int kExitFinished = 0;
constexpr int kExitUsage = 2;
constexpr int kExitNotFinished = 3;
constexpr int kExitRegression = 4;
constexpr int kMaxJobs = 256;  // races a command may run at once

/// --view and --size, shared by snapshots and videos, and a video's --fps and --speed.
struct PictureOptions {
  std::string view = "top";
  std::string size;  ///< WxH; empty: 1600x1200 for a snapshot, 1280x720 for a video
  double fps = VideoOptions{}.fps, speed = VideoOptions{}.speed;
  /// @throws InputError naming --size for a size that is not WxH within the limits, or --view
  /// for the chase view (a view of videos only).
  SnapshotOptions parsed() const;
  /// @throws InputError naming --size, --fps or --speed for a value out of its range.
  VideoOptions video() const;
};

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

struct RaceSelection {
  std::vector<std::string> worlds_dirs;  ///< --worlds, in order
  std::string png_dir, video_dir, check, write_baseline;
  std::vector<std::string> only;  ///< world names; empty: all
  std::vector<std::uint64_t> seeds;
  double tolerance = -1;       ///< < 0: the baseline's
  int jobs = hardware_jobs();  ///< races at once; results do not depend on it
};

/// Draws the race's snapshot into `png`. @throws InputError for a bad --size or file.
void write_snapshot(const World& w, const RaceResult& r, const std::string& png, const PictureOptions& p);
/// Before any race: refuses a video file that is not .mp4 or .gif, or cannot be written, and bad
/// video options. @throws InputError naming `flag` or the option.
void check_video_target(const std::string& path, const std::string& flag, const PictureOptions& p);
/// The race's video into `path`.
void write_race_video(const World& w, const RaceResult& r, const std::string& path, const PictureOptions& p);
/// "X,Z" in metres. @throws InputError naming `flag`.
GroundPoint parse_xz(const std::string& text, const char* flag);
/// The registered racer of that name; an unknown name is the --racer flag's error.
const Racer& racer_named(const std::string& name);
RaceOptions race_options(const CommonOptions& c);
/// One race; its racer plans on `planner_threads` (0: the machine's). --set is applied here.
/// One race of the named racer; `bounds` (optional) keeps its world's bound for the next races.
RaceResult race(const World& w, const std::string& racer, const CommonOptions& c, int planner_threads = 0,
                BoundCache* bounds = nullptr);
void load_plugins(const std::vector<std::string>& plugins);
/// The racers a command races: --racer, else --vehicle's built-in, else `fallback`.
std::vector<std::string> chosen_racers(const CommonOptions& c, const std::vector<std::string>& fallback);
std::string fmt(double v, const char* f = "%.2f");

/// `vehsim race`: the selection's worlds for each racer, leaderboards, pictures, baselines.
int cmd_race(const RaceSelection& sel, const CommonOptions& c, const PictureOptions& pic);

}  // namespace vehsim::cli
