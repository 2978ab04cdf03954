// Every file vehsim reads or writes has a stated limit, and what vehsim holds stays near what the
// input holds: results files are merged a line at a time, plans are parsed as they are read, and
// inputs over their limit are refused before they are held. (Peak memory is checked in the
// Release build only: the sanitizers' own bookkeeping dwarfs what is measured here.)
#include "test_util.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {

using vehsim::test::CommandRun;

const std::string kPlugin = std::string(VEHSIM_TEST_PLUGIN_DIR) + "/libvehsim_test_evil_plugin.so";

std::string vehsim_line(const std::string& args) { return vehsim::test::command_line(VEHSIM_BIN, args); }
CommandRun run_vehsim(const std::string& args) { return vehsim::test::run_command(vehsim_line(args)); }

/// Exit 2 and one line on stderr that says `says`.
void expect_one_line_refusal(const CommandRun& r, const std::string& says) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err.substr(0, 2000);
  EXPECT_NE(r.err.find(says), std::string::npos) << r.err.substr(0, 2000);
}

/// Checks a peak against its bound, where the measurement means something.
void expect_peak_below(double peak_mb, double bound_mb, const std::string& what) {
#ifdef VEHSIM_SANITIZED
  (void)peak_mb, (void)bound_mb, (void)what;
#else
  EXPECT_LT(peak_mb, bound_mb) << what;
  std::printf("%s: peak %.0f MB (bound %.0f MB)\n", what.c_str(), peak_mb, bound_mb);
#endif
}

/// A results line as a sweep writes it, for race `seed`, padded with `pad` bytes of a note.
std::string result_line(std::uint64_t seed, std::size_t pad = 0) {
  nlohmann::json j{{"run", seed},
                   {"seed", seed},
                   {"git_commit", "abc"},
                   {"world_file", "worlds/dd2438/terrainC.json"},
                   {"racer", "drone"},
                   {"vehicle", "drone"},
                   {"trajectory_hash", "cddafaa3a02ccf3b"},
                   {"vehsim_version", "1"},
                   {"host", "node"},
                   {"started_utc", "2026-12-23T00:00:00Z"},
                   {"finished", true},
                   {"options", nlohmann::json::object()},
                   {"race_time_s", 5.5},
                   {"collisions", 0}};
  if (pad) j["note"] = std::string(pad, 'n');
  return j.dump();
}

std::string write_lines(const fs::path& dir, const std::string& name, std::size_t lines, std::size_t pad) {
  const std::string path = (dir / name).string();
  std::ofstream out(path);
  for (std::size_t k = 0; k < lines; ++k) out << result_line(k, pad) << "\n";
  return path;
}

}  // namespace

TEST(Limits, ARegularInputFileOverTheLimitIsRefusedBeforeItIsRead) {
  const fs::path big = vehsim::test::scratch_dir("limits_big") / "big.json";
  { std::ofstream(big.string()); }
  fs::resize_file(big, 300ull << 20);  // sparse: no disk used
  const auto [status, peak_mb] = vehsim::test::peak_memory_mb(vehsim_line("run --world " + big.string()));
  EXPECT_EQ(status, 2);
  expect_one_line_refusal(run_vehsim("run --world " + big.string()), "larger than 256 MB");
  expect_peak_below(peak_mb, 100, "a file over the limit is refused by its size, unread");
}

TEST(Limits, AnEndlessDeviceIsHeldNoFurtherThanTheLimit) {
  const auto [status, peak_mb] = vehsim::test::peak_memory_mb(vehsim_line("run --world /dev/zero"));
  EXPECT_EQ(status, 2);
  expect_peak_below(peak_mb, 256 + 100, "a device is cut off at 256 MB, with no doubling beyond it");
}

TEST(Limits, DbMergeHoldsOneLineOfTheResultsNotTheFiles) {
  const fs::path dir = vehsim::test::scratch_dir("limits_merge");
  const std::string small = write_lines(dir, "small.jsonl", 1, 0);
  const std::string large = write_lines(dir, "large.jsonl", 60'000, 1000);  // 66 MB
  const auto [small_status, small_mb] =
      vehsim::test::peak_memory_mb(vehsim_line("db merge " + small + " --db " + (dir / "small.sqlite").string()));
  const auto [large_status, large_mb] =
      vehsim::test::peak_memory_mb(vehsim_line("db merge " + large + " --db " + (dir / "large.sqlite").string()));
  EXPECT_EQ(small_status, 0);
  EXPECT_EQ(large_status, 0);
  expect_peak_below(large_mb, small_mb + 30, "merging 66 MB of results");
}

TEST(Limits, AResultsLineOverAMegabyteIsRefusedNamingItsLine) {
  const fs::path dir = vehsim::test::scratch_dir("limits_line");
  const std::string path = (dir / "long.jsonl").string();
  {
    std::ofstream out(path);
    out << result_line(1) << "\n" << result_line(2, 2 << 20) << "\n";
  }
  const CommandRun r = run_vehsim("db merge " + path + " --db " + (dir / "db.sqlite").string());
  expect_one_line_refusal(r, path + ": field 'line 2': is longer than 1048576 bytes");
  EXPECT_FALSE(fs::exists(dir / "db.sqlite"));
}

TEST(Limits, RenderOfAMillionPointPlanHoldsItsPathNotItsText) {
  const fs::path dir = vehsim::test::scratch_dir("limits_plan");
  const std::string world = vehsim::test::world_path("C");
  ASSERT_EQ(run_vehsim("run --world " + world + " --out " + (dir / "run").string()).status, 0);
  const std::string plan = (dir / "huge_plan.json").string();
  {
    std::ofstream out(plan);
    out << "{\"vehicle\": \"drone\", \"path\": [";
    for (int k = 0; k < 1'000'000; ++k) out << (k ? ", " : "") << "[" << 1 + k * 1e-5 << ", " << 2 + k * 1e-5 << "]";
    out << "], \"trajectory\": [";
    for (int k = 0; k < 300'000; ++k) out << (k ? ", " : "") << "[0.25, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5]";
    out << "]}\n";
  }
  ASSERT_GT(fs::file_size(plan), 25u << 20);
  const std::string render = "render --world " + world + " --trajectory " + (dir / "run" / "trajectory.csv").string();
  const auto [small_status, small_mb] = vehsim::test::peak_memory_mb(
      vehsim_line(render + " --plan " + (dir / "run" / "plan.json").string() + " --png " + (dir / "a.png").string()));
  const auto [huge_status, huge_mb] =
      vehsim::test::peak_memory_mb(vehsim_line(render + " --plan " + plan + " --png " + (dir / "b.png").string()));
  EXPECT_EQ(small_status, 0);
  EXPECT_EQ(huge_status, 0);
  expect_peak_below(huge_mb, small_mb + 16 + 30, "a 1 M-point path is 16 MB of points");
}

TEST(Limits, APlanOfMoreThanAMillionPointsIsRefusedNamingTheRacer) {
  const CommandRun r =
      run_vehsim("run --world " + vehsim::test::world_path("C") + " --plugin " + kPlugin +
                 " --racer evil-huge-plan --out " + (vehsim::test::scratch_dir("limits_huge_plan") / "out").string());
  expect_one_line_refusal(r, "racer 'evil-huge-plan' planned more than 1000000 points in its path");
  EXPECT_FALSE(fs::exists(vehsim::test::scratch_dir("limits_huge_plan") / "out" / "plan.json"));
}

TEST(Limits, ARacersLongMessageIsCutToOneShortLine) {
  const CommandRun r = run_vehsim("run --world " + vehsim::test::world_path("C") + " --plugin " + kPlugin +
                                  " --racer evil-long-message");
  expect_one_line_refusal(r, "failed in plan(): a\\x0amessage xxx");
  EXPECT_NE(r.err.find("more bytes cut)"), std::string::npos) << r.err.substr(0, 2000);
  EXPECT_LT(r.err.size(), 1500u);
}

TEST(Limits, SeedsAbove2To63AreRefusedInOneLine) {
  const std::string world = vehsim::test::world_path("C");
  expect_one_line_refusal(run_vehsim("run --world " + world + " --seed 9223372036854775808"), "--seed");
  const fs::path dir = vehsim::test::scratch_dir("limits_seed");
  const std::string spec = vehsim::test::write_file(
      dir, "spec.json",
      R"({"worlds": [")" + world + R"("], "racers": ["drone"], "seeds": ["9223372036854775806-9223372036854775808"]})");
  expect_one_line_refusal(run_vehsim("sweep " + spec + " --out " + (dir / "r.jsonl").string()),
                          "field 'seeds[0]': seeds go up to 9223372036854775807");
}

TEST(Limits, ATrajectoryOfMoreRowsThanTheLongestRaceIsRefused) {
  const fs::path dir = vehsim::test::scratch_dir("limits_rows");
  const std::string csv = (dir / "long.csv").string();
  {
    std::ofstream out(csv);
    out << "t,x,y,z,vx,vy,vz,ax,ay,az,collisions,ground_y\n";
    for (int k = 0; k <= 180'001; ++k) out << k * 0.02 << ",1,3,2,0,0,0,0,0,0,0,0\n";
  }
  const CommandRun r = run_vehsim("render --world " + vehsim::test::world_path("C") + " --trajectory " + csv +
                                  " --png " + (dir / "x.png").string());
  expect_one_line_refusal(r, csv + ": field 'row 180003': more than 180001 rows");
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}
