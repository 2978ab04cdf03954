// Videos of races: one run, or several raced against each other on one clock (a ghost replay),
// rendered off-screen and encoded with FFmpeg's libraries as H.264 in MP4 or an animated GIF.
#pragma once

#include "vehsim/render/snapshot.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vehsim {

/// top: the map from above; oblique: the whole map from its south-west, above; chase: a camera
/// behind and above the vehicle, turning with its heading (smoothed), following it.
enum class VideoView { kTop, kOblique, kChase };
std::optional<VideoView> video_view(std::string_view name);  ///< "top", "oblique", "chase"
const char* to_string(VideoView view);

/// How a video is made. The clock: frame k shows the race at min(k * speed / fps, T), T the
/// longest run's last sample, so a video has ceil(T * fps / speed) + 1 frames.
struct VideoOptions {
  int width_px = 1280, height_px = 720;  ///< even, kMinSnapshotSidePx..kMaxSnapshotSidePx
  double fps = 30;                       ///< frames per second, 1..120
  double speed = 1;                      ///< playback factor: 2 plays a race at twice real time; 0.05..100
  VideoView view = VideoView::kTop;
  int supersample = 2;  ///< rendered at this multiple and averaged down (antialiasing), 1..4
};
constexpr double kMinVideoFps = 1, kMaxVideoFps = 120;
constexpr double kMinVideoSpeed = 0.05, kMaxVideoSpeed = 100;

/// Refuses options out of their ranges. @throws InputError(path, field, ...) naming "fps",
/// "speed", "size" or "supersample".
void check_video_options(const VideoOptions& options, const std::string& path);

/// Refuses a video file whose name does not end in ".mp4" or ".gif".
/// @throws InputError(path, field, ...).
void check_video_file(const std::string& path, const std::string& field);

/// One run as a video shows it: its scene (the world, the vehicle, its planned path drawn faint,
/// its driven samples with their collision counts), its label in a ghost replay, and its finish.
struct VideoRun {
  SnapshotScene scene;
  std::string label;               ///< "drone", "seed 4", "a1b2c3": what tells the runs apart
  std::optional<double> finish_s;  ///< when it finished; none for a run that did not
};

/// Where one run of a ghost replay stands at a time.
struct Standing {
  std::size_t run = 0;  ///< index into the runs
  bool finished = false;
  /// Way covered toward the goal: the start's path distance to the goal region (the shortest way
  /// around the walls) less the vehicle's, metres; the whole distance once finished.
  double progress_m = 0;
  /// Behind the leader: how long ago the leader was as far as this run is now (for two finished
  /// runs, the difference of their finish times), and the path distance between them. 0 for the
  /// leader.
  double gap_s = 0, gap_m = 0;
};

/// The standings of a ghost replay over its clock. Path distances to the goal come from a
/// shortest-path field over a raster of the world (at most 512 cells a side, 16 neighbours a
/// cell, within 3% of the true path distance in the open). On a circuit, progress is the way
/// along the track: the laps driven and the arc length of the centre-line point nearest the run,
/// followed along the track.
class GhostStandings {
 public:
  /// @throws std::invalid_argument for no runs or runs of different worlds.
  explicit GhostStandings(const std::vector<VideoRun>& runs);
  /// The runs in race order at time t: the finished by finish time, then the others by progress.
  std::vector<Standing> at(double t_s) const;
  /// Path distance from p to the goal region, metres.
  double to_goal_m(const GroundPoint& p) const;

 private:
  double progress_at(std::size_t run, double t_s) const;
  void build_field();
  void follow_laps();
  /// When run `leader` first had made `progress_m`, seconds.
  double time_reaching(std::size_t leader, double progress_m) const;

  const std::vector<VideoRun>& runs_;
  const World* world_;
  double cell_m_ = 1, x0_ = 0, z0_ = 0;
  int nx_ = 0, nz_ = 0;
  std::vector<double> field_m_;  ///< path distance to the goal per raster node, infinity in walls
  double start_m_ = 0;           ///< the start's
  /// Per run and sample: the most progress made by that sample.
  std::vector<std::vector<double>> best_progress_m_;
  /// On a circuit, per run and sample: the way along the track.
  std::vector<std::vector<double>> along_m_;
};

/// Frames of the runs written to `path` (".mp4": H.264; ".gif": animated GIF), streamed to the
/// encoder a frame at a time and put in place whole (nothing is left on an error). One run is
/// drawn with its trail in speed colours and a readout of time, speed and collisions; several
/// are drawn each in its own colour with a live leaderboard. All runs must share one world.
/// @throws InputError(path, ...) for bad options or a failed write; std::invalid_argument for
/// no runs or runs of different worlds.
void write_video(const std::vector<VideoRun>& runs, const VideoOptions& options, const std::string& path);

/// Number of frames write_video() makes for a race of `duration_s`.
long video_frame_count(double duration_s, const VideoOptions& options);

}  // namespace vehsim
