// Videos of races as a user checks them: ffprobe reads what was written (codec, size, rate,
// frames), decoded frames show the vehicle where its trajectory says, the same run gives the same
// file, and bad options are one line with no file left.
#include "test_util.hpp"
#include "vehsim/render/replay.hpp"
#include "vehsim/render/snapshot.hpp"
#include "vehsim/render/video.hpp"
#include "vehsim/worlds/track.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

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

TEST(Video, GhostStandingsOrderTheRunsAndGiveTheGapInSecondsAndMetres) {
  // Two runs up an open square from (50, 50) toward the goal at (50, 350): one at 10 m/s, one at
  // 8 m/s. At time t the second is 2 t metres behind, where the first was 0.2 t seconds before.
  const vehsim::World w = vehsim::test::open_square(350);
  std::vector<vehsim::VideoRun> runs(2);
  const double speed[2] = {10, 8};
  for (int r = 0; r < 2; ++r) {
    runs[r].scene.world = &w;
    for (int k = 0; k <= 1000; ++k) {
      const double t = k * 0.02;
      runs[r].scene.driven.push_back({t, {50, 50 + speed[r] * t}, speed[r], M_PI / 2});
    }
  }
  const vehsim::GhostStandings standings(runs);
  for (double t : {2.0, 5.0, 10.0, 15.0}) {
    const std::vector<vehsim::Standing> s = standings.at(t);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_EQ(s[0].run, 0u) << t;
    EXPECT_EQ(s[1].run, 1u) << t;
    EXPECT_EQ(s[0].gap_s, 0);
    EXPECT_NEAR(s[0].progress_m, 10 * t, 0.03 * 10 * t) << t;
    EXPECT_NEAR(s[1].gap_m, 2 * t, 0.03 * 10 * t) << t;
    EXPECT_NEAR(s[1].gap_s, 0.2 * t, 0.03 * t) << t;
  }
  // The first to finish leads from then on, the other's gap its time behind at the line.
  runs[0].finish_s = 29.0, runs[1].finish_s = 36.25;
  const vehsim::GhostStandings done(runs);
  const std::vector<vehsim::Standing> s = done.at(40);
  EXPECT_TRUE(s[0].finished && s[1].finished);
  EXPECT_EQ(s[0].run, 0u);
  EXPECT_DOUBLE_EQ(s[1].gap_s, 7.25);
}

TEST(Video, OnACircuitGhostStandingsGoByTheWayAlongTheTrackLapAfterLap) {
  // Two runs round the shipped Norisring's centre line, at 30 and 25 m/s, for 2 laps.
  vehsim::WorldOverrides two;
  two.laps = 2;
  const vehsim::World w = vehsim::load_world(vehsim::test::circuit_path("Norisring.csv"), two);
  const vehsim::Track& track = *w.track;
  // The point `s_m` along the closed centre line.
  const std::size_t n = track.points.size();
  auto on_centre = [&](double s_m) {
    s_m = std::fmod(s_m, track.length_m);
    for (std::size_t i = 0;; ++i) {
      const vehsim::GroundPoint a = track.points[i % n].centre_m, b = track.points[(i + 1) % n].centre_m;
      const double piece = (b - a).norm();
      if (s_m <= piece || i + 1 >= n) return vehsim::GroundPoint(a + std::min(1.0, s_m / piece) * (b - a));
      s_m -= piece;
    }
  };
  std::vector<vehsim::VideoRun> runs(2);
  const double speed[2] = {30, 25};
  for (int r = 0; r < 2; ++r) {
    runs[r].scene.world = &w;
    runs[r].scene.laps = 2;
    for (int k = 0; k <= 10000; ++k) {
      const double t = k * 0.02, s = speed[r] * t;
      runs[r].scene.driven.push_back({t, on_centre(s), speed[r], 0});
      if (runs[r].scene.lap_end_s.empty() && s >= track.length_m) runs[r].scene.lap_end_s.push_back(t);
    }
  }
  const vehsim::GhostStandings standings(runs);
  for (const double t : {10.0, 60.0, 80.0, 100.0, 150.0}) {  // the faster laps at 77 s, the slower at 92 s
    const std::vector<vehsim::Standing> s = standings.at(t);
    EXPECT_EQ(s[0].run, 0u) << t;
    EXPECT_NEAR(s[0].progress_m, std::min(30 * t, 2 * track.length_m), 3.0) << t;
    EXPECT_NEAR(s[1].gap_m, std::min(30 * t, 2 * track.length_m) - 25 * t, 6.0) << t;
  }
}

TEST(Video, AGhostReplayDrawsEachRunWhereItIsOnOneClock) {
  const fs::path dir = vehsim::test::scratch_dir("video_ghost");
  const std::string world = vehsim::test::world_path("A");  // wide enough for the runs to part
  for (const char* v : {"drone", "car"})
    ASSERT_EQ(run_vehsim("run --world " + world + " --vehicle " + v + " --out " + (dir / v).string()).status, 0);
  const std::string mp4 = (dir / "ghost.mp4").string();
  const CommandRun r = run_vehsim("replay " + (dir / "drone").string() + " " + (dir / "car").string() + " --world " +
                                  world + " --video " + mp4 + " --size 640x360 --fps 10");
  ASSERT_EQ(r.status, 0) << r.err;
  const vehsim::World w = vehsim::load_world(world);
  vehsim::SnapshotScene runs[2];
  double longest_s = 0;
  for (int k = 0; k < 2; ++k) {
    vehsim::read_trajectory_csv((dir / (k == 0 ? "drone" : "car") / "trajectory.csv").string(), runs[k]);
    longest_s = std::max(longest_s, runs[k].driven.back().t_s);
  }
  EXPECT_NEAR(std::stol(probe(mp4, "nb_read_packets")), std::ceil(longest_s * 10), 1);
  const vehsim::TopViewProjection top = vehsim::top_view_projection(w, 640, 360);
  // The markers in the runs' colours (red, then blue), their trails lighter.
  const auto red = [](const std::uint8_t* p) { return p[0] > 190 && p[1] < 70 && p[2] < 70; };
  const auto blue = [](const std::uint8_t* p) { return p[2] > 190 && p[0] < 90 && p[1] < 130; };
  // Looked for near where each should be (the goal, in red, and the leaderboard's swatches also
  // wear the runs' colours), at times when neither is near the goal or the other.
  constexpr double kWindowPx = 30;
  double goal_col = 0, goal_row = 0;
  top.to_pixel(w.goal_ground(), &goal_col, &goal_row);
  int checked = 0;
  for (long k = 20; k <= 240; k += 20) {
    const vehsim::Image img = frame(mp4, k, dir);
    double at[2][2];
    for (int run = 0; run < 2; ++run)
      top.to_pixel(position_at(runs[run], std::min(k / 10.0, runs[run].driven.back().t_s)), &at[run][0], &at[run][1]);
    if (std::hypot(at[0][0] - at[1][0], at[0][1] - at[1][1]) < kWindowPx) continue;  // one covers the other
    for (int run = 0; run < 2; ++run) {
      const double col = at[run][0], row = at[run][1];
      if (std::hypot(col - goal_col, row - goal_row) < 2 * kWindowPx) continue;
      double sx = 0, sy = 0;
      long n = 0;
      for (int y = std::max(0, static_cast<int>(row - kWindowPx));
           y < std::min(img.height, static_cast<int>(row + kWindowPx)); ++y)
        for (int x = std::max(0, static_cast<int>(col - kWindowPx));
             x < std::min(img.width, static_cast<int>(col + kWindowPx)); ++x)
          if (run == 0 ? red(img.pixel(x, y)) : blue(img.pixel(x, y))) sx += x, sy += y, ++n;
      ASSERT_GT(n, 0) << "frame " << k << " run " << run;
      EXPECT_NEAR(sx / n + 0.5, col, 2.0) << "frame " << k << " run " << run;
      EXPECT_NEAR(sy / n + 0.5, row, 2.0) << "frame " << k << " run " << run;
      ++checked;
    }
  }
  EXPECT_GE(checked, 4);
  const std::string other = vehsim::test::world_path("C");
  const CommandRun refused = run_vehsim("replay " + (dir / "drone").string() + " " + (dir / "car").string() +
                                        " --world " + other + " --video " + (dir / "x.mp4").string());
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("field 'world': raced on terrainA; the replay's world is terrainC"), std::string::npos)
      << refused.err;
  EXPECT_FALSE(fs::exists(dir / "x.mp4"));
}

TEST(Video, AGhostReplayRacesLinesOfASweepAndRunsOfTheDatabaseAgainCheckedByTheirHash) {
  const fs::path dir = vehsim::test::scratch_dir("video_lines");
  const std::string world = vehsim::test::world_path("C");
  const std::string spec = vehsim::test::write_file(
      dir, "spec.json", R"({"worlds": [")" + world + R"("], "racers": ["drone", "car"], "seeds": [1]})");
  const std::string results = (dir / "results.jsonl").string(), db = (dir / "laps.sqlite").string();
  ASSERT_EQ(run_vehsim("sweep " + spec + " --out " + results).status, 0);
  ASSERT_EQ(run_vehsim("db merge " + results + " --db " + db).status, 0);
  const std::string mp4 = (dir / "ghost.mp4").string();
  const CommandRun r = run_vehsim("replay " + results + ":1 " + db + ":2 --world " + world + " --video " + mp4 +
                                  " --size 320x180 --fps 10");
  ASSERT_EQ(r.status, 0) << r.err;
  double longest_s = 0;  // the longer of the two races, as the results say
  std::istringstream lines(vehsim::test::read_file(results));
  for (std::string l; std::getline(lines, l);)
    longest_s = std::max(longest_s, nlohmann::json::parse(l)["race_time_s"].get<double>());
  EXPECT_NEAR(std::stol(probe(mp4, "nb_read_packets")), std::ceil(longest_s * 10), 1);
  // A line whose trajectory this build does not reproduce is refused, naming it.
  std::string line = vehsim::test::read_file(results);
  line = line.substr(0, line.find('\n'));
  const std::size_t at = line.find("\"trajectory_hash\":\"") + 19;
  line.replace(at, 16, "0000000000000000");
  const std::string other = vehsim::test::write_file(dir, "other.jsonl", line + "\n");
  const CommandRun refused =
      run_vehsim("replay " + other + ":1 " + results + ":2 --world " + world + " --video " + (dir / "x.mp4").string());
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find(other + ": field 'line 1': raced again, the run's trajectory differs"), std::string::npos)
      << refused.err;
  EXPECT_FALSE(fs::exists(dir / "x.mp4"));
}

TEST(Video, GhostStandingsOfTwoRealRunsAgreeWithTheirTrajectories) {
  // In an open square the path distance to the goal is the straight one, so the standings follow
  // from the two trajectories alone.
  const fs::path dir = vehsim::test::scratch_dir("video_standings");
  const std::string world = vehsim::test::write_file(
      dir, "open.json",
      R"({"x_low": 0, "x_high": 400, "x_N": 2, "z_low": 0, "z_high": 400, "z_N": 2, "traversability": [[0, 0], [0, 0]],
          "start_pos": {"x": 50, "y": 0, "z": 50}, "goal_pos": {"x": 300, "y": 0, "z": 330}})");
  const vehsim::World w = vehsim::load_world(world);
  std::vector<vehsim::VideoRun> runs(2);
  for (int k = 0; k < 2; ++k) {
    const std::string out = (dir / (k == 0 ? "drone" : "car")).string();
    ASSERT_EQ(run_vehsim("run --world " + world + " --vehicle " + (k == 0 ? "drone" : "car") + " --out " + out).status,
              0);
    runs[k].scene.world = &w;
    vehsim::read_trajectory_csv(out + "/trajectory.csv", runs[k].scene);
  }
  const vehsim::GroundPoint goal = w.goal_ground();
  const auto to_goal = [&](const vehsim::GroundPoint& p) {
    return std::max(0.0, (p - goal).norm() - w.goal_tolerance_m);
  };
  const double whole = to_goal(w.start_ground());
  const vehsim::GhostStandings standings(runs);
  for (double t : {1.0, 3.0, 6.0, 9.0, 12.0}) {
    double progress[2];
    for (int k = 0; k < 2; ++k) progress[k] = whole - to_goal(position_at(runs[k].scene, t));
    const int lead = progress[0] >= progress[1] ? 0 : 1;
    const std::vector<vehsim::Standing> s = standings.at(t);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_EQ(static_cast<int>(s[0].run), lead) << t;
    EXPECT_NEAR(s[1].gap_m, progress[lead] - progress[1 - lead], 0.03 * whole) << t;
    // When the leader was as far as the other is now, from the leader's own samples.
    double then = 0;
    for (const auto& q : runs[lead].scene.driven)
      if (whole - to_goal(q.p_m) >= progress[1 - lead]) {
        then = q.t_s;
        break;
      }
    // Within the field's 3% of the way, which is as much of the leader's time to get there.
    EXPECT_NEAR(s[1].gap_s, t - then, 0.03 * then + 0.02) << t;
  }
}
