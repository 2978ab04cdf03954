// Videos of races as a user checks them: ffprobe reads what was written (codec, size, rate,
// frames), decoded frames show the vehicle where its trajectory says, the same run gives the same
// file, and bad options are one line with no file left.
#include "test_util.hpp"
#include "vehsim/render/replay.hpp"
#include "vehsim/render/snapshot.hpp"
#include "vehsim/render/video.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace {

using vehsim::test::CommandRun;

CommandRun run_vehsim(const std::string& args) {
  return vehsim::test::run_command(vehsim::test::command_line(VEHSIM_BIN, args));
}

/// One field of the video stream as ffprobe reports it ("codec_name", "width", ...).
std::string probe(const std::string& video, const std::string& field) {
  const CommandRun r = vehsim::test::run_command(
      "ffprobe -v error -select_streams v:0 -count_packets -show_entries "
      "stream=" +
      field + " -of default=nw=1:nk=1 " + video);
  std::string out = r.out;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

/// Frame k of the video, decoded into a PNG.
vehsim::Image frame(const std::string& video, long k, const fs::path& dir) {
  const std::string png = (dir / ("frame_" + std::to_string(k) + ".png")).string();
  const CommandRun r = vehsim::test::run_command("ffmpeg -v error -y -i " + video + " -vf \"select=eq(n\\," +
                                                 std::to_string(k) + ")\" -vframes 1 " + png);
  EXPECT_EQ(r.status, 0) << r.err;
  return vehsim::read_png(png);
}

/// Centroid of the pixels near the marker's colour (magenta), or none.
std::optional<std::pair<double, double>> marker_centroid(const vehsim::Image& img) {
  double sx = 0, sy = 0;
  long n = 0;
  for (int row = 0; row < img.height; ++row)
    for (int col = 0; col < img.width; ++col) {
      const std::uint8_t* p = img.pixel(col, row);
      if (p[0] > 190 && p[1] < 90 && p[2] > 190) sx += col, sy += row, ++n;
    }
  if (n == 0) return std::nullopt;
  return std::pair{sx / n, sy / n};
}

/// The driven position at time t, interpolated between the samples of a saved run.
vehsim::GroundPoint position_at(const vehsim::SnapshotScene& s, double t) {
  const auto& d = s.driven;
  for (std::size_t k = 1; k < d.size(); ++k)
    if (d[k].t_s >= t) {
      const double f = (t - d[k - 1].t_s) / (d[k].t_s - d[k - 1].t_s);
      return d[k - 1].p_m + f * (d[k].p_m - d[k - 1].p_m);
    }
  return d.back().p_m;
}

/// Terrain C raced once into `dir`/run (trajectory.csv and the rest).
fs::path raced_run() {
  static const fs::path dir = [] {
    const fs::path d = vehsim::test::scratch_dir("video_run");
    EXPECT_EQ(run_vehsim("run --world " + vehsim::test::world_path("C") + " --out " + (d / "run").string()).status, 0);
    return d;
  }();
  return dir;
}

}  // namespace

TEST(Video, AnMp4OfARunHasTheCodecSizeRateAndFramesOfTheRace) {
  const fs::path dir = vehsim::test::scratch_dir("video_mp4");
  const std::string mp4 = (dir / "c.mp4").string();
  const CommandRun r = run_vehsim("run --world " + vehsim::test::world_path("C") + " --json --video " + mp4 +
                                  " --size 640x360 --fps 20 --speed 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // FFmpeg says nothing
  const double race_s = std::stod(r.out.substr(r.out.find("\"race_time_s\":") + 14));
  EXPECT_EQ(probe(mp4, "codec_name"), "h264");
  EXPECT_EQ(probe(mp4, "width"), "640");
  EXPECT_EQ(probe(mp4, "height"), "360");
  EXPECT_EQ(probe(mp4, "r_frame_rate"), "20/1");
  const long expected = static_cast<long>(std::ceil(race_s * 20 / 2));
  EXPECT_NEAR(std::stol(probe(mp4, "nb_read_packets")), expected, 1);
  EXPECT_NEAR(std::stod(probe(mp4, "duration")), race_s / 2, 0.1);
}

TEST(Video, AGifOfASavedRunIsAnAnimatedGifOfItsFrames) {
  const fs::path run = raced_run() / "run";
  const std::string gif = (vehsim::test::scratch_dir("video_gif") / "c.gif").string();
  const CommandRun r = run_vehsim("render --world " + vehsim::test::world_path("C") + " --trajectory " +
                                  (run / "trajectory.csv").string() + " --plan " + (run / "plan.json").string() +
                                  " --video " + gif + " --size 320x180 --fps 10");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(probe(gif, "codec_name"), "gif");
  EXPECT_EQ(probe(gif, "width"), "320");
  EXPECT_NEAR(std::stol(probe(gif, "nb_read_packets")), std::ceil(5.5 * 10), 1);
}

TEST(Video, TheVehicleIsDrawnWhereItsTrajectoryIsAtTheFramesTime) {
  const fs::path run = raced_run() / "run";
  const fs::path dir = vehsim::test::scratch_dir("video_marker");
  const std::string mp4 = (dir / "c.mp4").string();
  constexpr int kWidth = 640, kHeight = 360;
  constexpr double kFps = 10;
  ASSERT_EQ(run_vehsim("render --world " + vehsim::test::world_path("C") + " --trajectory " +
                       (run / "trajectory.csv").string() + " --video " + mp4 + " --size 640x360 --fps 10")
                .status,
            0);
  const vehsim::World w = vehsim::load_world(vehsim::test::world_path("C"));
  vehsim::SnapshotScene s;
  vehsim::read_trajectory_csv((run / "trajectory.csv").string(), s);
  const vehsim::TopViewProjection top = vehsim::top_view_projection(w, kWidth, kHeight);
  for (long k : {0L, 12L, 27L, 41L, 54L}) {
    const vehsim::Image img = frame(mp4, k, dir);
    const auto centroid = marker_centroid(img);
    ASSERT_TRUE(centroid) << "frame " << k;
    double col = 0, row = 0;
    top.to_pixel(position_at(s, k / kFps), &col, &row);
    // Pixel (c, r) covers [c, c + 1): its centre is c + 0.5.
    EXPECT_NEAR(centroid->first + 0.5, col, 2.0) << "frame " << k;
    EXPECT_NEAR(centroid->second + 0.5, row, 2.0) << "frame " << k;
  }
}

TEST(Video, TheSameRunGivesTheSameFile) {
  const fs::path run = raced_run() / "run";
  const fs::path dir = vehsim::test::scratch_dir("video_same");
  std::string bytes[2];
  for (int k = 0; k < 2; ++k) {
    const std::string mp4 = (dir / (k == 0 ? "first.mp4" : "second.mp4")).string();
    ASSERT_EQ(run_vehsim("render --world " + vehsim::test::world_path("C") + " --trajectory " +
                         (run / "trajectory.csv").string() + " --video " + mp4 + " --size 320x180 --view oblique")
                  .status,
              0);
    bytes[k] = vehsim::test::read_file(mp4);
  }
  EXPECT_FALSE(bytes[0].empty());
  EXPECT_TRUE(bytes[0] == bytes[1]);
}

TEST(Video, BadOptionsAreOneLineWithExitTwoAndNoFile) {
  const fs::path dir = vehsim::test::scratch_dir("video_bad");
  const std::string run = "run --world " + vehsim::test::world_path("C") + " ";
  const std::string mp4 = (dir / "x.mp4").string();
  const struct {
    std::string args, says;
  } cases[] = {
      {"--video " + mp4 + " --fps 0", "field '--fps': 0 frames per second is not between 1 and 120"},
      {"--video " + mp4 + " --speed 1000", "field '--speed': 1000 is not between 0.05 and 100"},
      {"--video " + mp4 + " --size 641x360", "field '--size': 641x360: each side must be even"},
      {"--video " + (dir / "x.avi").string(), "field '--video': expected a file ending in .mp4 (H.264) or .gif"},
      {"--video " + (dir / "no" / "x.mp4").string(), "does not exist"},
      {"--png " + (dir / "x.png").string() + " --view chase", "field '--view': chase is a view of videos"},
  };
  for (const auto& c : cases) {
    const CommandRun r = run_vehsim(run + c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Video, RaceWritesOneVideoPerWorldAndRacer) {
  const fs::path dir = vehsim::test::scratch_dir("video_race") / "videos";
  const CommandRun r = run_vehsim("race --only terrainC --video-dir " + dir.string() + " --size 320x180 --fps 10");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"terrainC_drone.mp4", "terrainC_car.mp4"}) {
    const std::string mp4 = (dir / name).string();
    ASSERT_TRUE(fs::exists(mp4)) << name;
    EXPECT_EQ(probe(mp4, "codec_name"), "h264") << name;
  }
}
