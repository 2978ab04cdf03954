// Hostile and extreme inputs through the command line: bounded memory and reads, whole outputs,
// checked writes, targets checked before racing, empty stdout on failure, strict values.
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

namespace fs = std::filesystem;

namespace {

using CliRun = vehsim::test::CommandRun;

/// Runs `vehsim ARGS` in bash, with `prefix` before it (limits, traps).
CliRun run_vehsim(const std::string& args, const std::string& prefix = "") {
  return vehsim::test::run_command("bash -c '" + prefix + std::string(VEHSIM_BIN) + " " + args + "'");
}

std::string terrain(const std::string& letter) { return vehsim::test::world_path(letter); }

/// A refused input: exit 2, one line on stderr naming `file` and `says`, nothing on stdout.
void expect_refused(const CliRun& r, const std::string& file, const std::string& says) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("vehsim: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

std::string write(const std::string& name, const std::string& text) {
  return vehsim::test::write_file(vehsim::test::scratch_dir("hardening"), name, text);
}

// 2 GB of address space: an input that made vehsim reserve gigabytes fails with bad_alloc, not
// with the one-line refusal. (AddressSanitizer reserves terabytes of shadow address space, so a
// sanitized build runs without the cap and shows the refusal only.)
#ifdef VEHSIM_SANITIZED
const std::string kMemoryCap;
#else
const std::string kMemoryCap = "ulimit -v 2000000; ";
#endif

}  // namespace

TEST(Hardening, ATinyMovingAiHeaderPromisingHugeDimensionsAllocatesNothing) {
  const std::string map = write("huge.map", "type octile\nheight 100000\nwidth 10000\nmap\n");
  expect_refused(run_vehsim("run --world " + map + " --cell-size 1 --start 1,1 --goal 2,2", kMemoryCap), map,
                 "field 'width': width * height is 1000000000 cells");
}

TEST(Hardening, ATinyCourseFileWithHugeCountsAllocatesNothing) {
  std::string rows = "[";
  for (int k = 0; k < 99999; ++k) rows += "[],";
  rows += "[]]";
  const std::string json = write("huge.json", R"({"x_low": 0, "x_high": 10, "x_N": 100000, "z_low": 0, "z_high": 10,
      "z_N": 10000, "start_pos": {"x": 1, "y": 0, "z": 1}, "goal_pos": {"x": 9, "y": 0, "z": 9},
      "traversability": )" + rows + "}");
  expect_refused(run_vehsim("run --world " + json, kMemoryCap), json, "x_N * z_N is 1000000000 cells");
}

TEST(Hardening, AnEndlessWorldFileIsCutOffAtTheLimit) {
  expect_refused(run_vehsim("run --world /dev/zero", kMemoryCap), "/dev/zero", "larger than 256 MB");
}

TEST(Hardening, ADirectoryAsWorldSaysSo) {
  const std::string dir = vehsim::test::scratch_dir("hardening_dir").string();
  expect_refused(run_vehsim("run --world " + dir), dir, "is a directory");
}

TEST(Hardening, OutputTargetsAreCheckedBeforeRacing) {
  const std::string dir = vehsim::test::scratch_dir("hardening_targets").string();
  const std::string file = write("plain.txt", "x");
  expect_refused(run_vehsim("run --world " + terrain("C") + " --png " + dir), dir, "field '--png': is a directory");
  expect_refused(run_vehsim("run --world " + terrain("C") + " --out " + file + "/sub"), file, "--out");
  expect_refused(run_vehsim("race --only terrainC --write-baseline /dev/full"), "/dev/full",
                 "exists and is not a regular file");
  expect_refused(run_vehsim("race --only terrainC --write-baseline /no/such/dir/b.json"), "/no/such/dir/b.json",
                 "does not exist");
  // Refused before racing: no progress line on stderr.
  const CliRun r = run_vehsim("race --only terrainC --write-baseline /dev/full");
  EXPECT_EQ(r.err.find("racing"), std::string::npos) << r.err;
}

TEST(Hardening, AWriteThatFailsIsReportedAndLeavesThePreviousRunWhole) {
  const fs::path out = vehsim::test::scratch_dir("hardening_full") / "run";
  ASSERT_EQ(run_vehsim("run --world " + terrain("C") + " --out " + out.string()).status, 0);
  const std::string before = vehsim::test::read_file(out / "trajectory.csv");
  const std::string summary_before = vehsim::test::read_file(out / "summary.json");
  // Files may grow to 30 kB: trajectory.csv (about 38 kB) cannot be written.
  const CliRun r =
      run_vehsim("run --world " + terrain("C") + " --seed 2 --out " + out.string(), "trap \"\" XFSZ; ulimit -f 30; ");
  expect_refused(r, "trajectory.csv", "cannot write");
  EXPECT_TRUE(vehsim::test::read_file(out / "trajectory.csv") == before);
  EXPECT_TRUE(vehsim::test::read_file(out / "summary.json") == summary_before);
  for (const auto& e : fs::directory_iterator(out))  // no temporaries left behind
    EXPECT_EQ(e.path().filename().string().rfind(".", 0), std::string::npos) << e.path();
}

TEST(Hardening, FailingChecksPrintNothingOnStdout) {
  const std::string empty = write("empty_baseline.json", R"({"runs": []})");
  expect_refused(run_vehsim("race --check " + empty), empty, "field 'runs'");
  const std::string unknown = write("unknown_world.json", R"({"runs": [{"world": "nowhere", "racer": "drone",
      "vehicle": "drone", "seed": 1, "finished": true, "race_time_s": 5, "collisions": 0, "path_length_m": 70,
      "trajectory_hash": "0"}]})");
  expect_refused(run_vehsim("race --check " + unknown), unknown, "world 'nowhere'");
}

TEST(Hardening, SeedsAreWholeNumbersInRange) {
  for (const char* bad : {"-1", "1180591620717411303424", "1.5", "x"})
    expect_refused(run_vehsim("run --world " + terrain("C") + " --seed " + bad), "--seed", "expected a whole number");
}

TEST(Hardening, BaselineValuesAreCheckedByField) {
  const std::string run =
      R"("world": "terrainC", "racer": "drone", "vehicle": VEH, "seed": SEED, "finished": true,
         "race_time_s": TIME, "collisions": COLL, "path_length_m": 70, "trajectory_hash": "0")";
  auto baseline = [&](const std::string& veh, const std::string& seed, const std::string& time, const std::string& coll,
                      const std::string& tol) {
    std::string r = run;
    for (auto [k, v] : {std::pair{"VEH", veh}, {"SEED", seed}, {"TIME", time}, {"COLL", coll}})
      r.replace(r.find(k), std::string(k).size(), v);
    return write("b.json", "{\"tolerance\": " + tol + ", \"runs\": [{" + r + "}]}");
  };
  const struct {
    std::string veh, seed, time, coll, tol, says;
  } cases[] = {
      {"\"boat\"", "1", "5", "0", "0.01", "field 'runs[0].vehicle': expected \"drone\" or \"car\""},
      {"\"drone\"", "1.7", "5", "0", "0.01", "field 'runs[0].seed': expected a whole number"},
      {"\"drone\"", "-1", "5", "0", "0.01", "field 'runs[0].seed': expected a whole number"},
      {"\"drone\"", "1", "0", "0", "0.01", "field 'runs[0].race_time_s': expected a positive"},
      {"\"drone\"", "1", "-3", "0", "0.01", "field 'runs[0].race_time_s'"},
      {"\"drone\"", "1", "5", "1e10", "0.01", "field 'runs[0].collisions'"},
      {"\"drone\"", "1", "5", "0", "1e308", "field 'tolerance': expected a share from 0 to 1"},
      {"\"drone\"", "1", "5", "0", "\"0.01\"", "field 'tolerance'"},
  };
  for (const auto& c : cases) {
    const std::string path = baseline(c.veh, c.seed, c.time, c.coll, c.tol);
    expect_refused(run_vehsim("race --check " + path), path, c.says);
  }
}

TEST(Hardening, MovingAiHeadersAreStrict) {
  const std::string rows = "map\n....\n....\n";
  const struct {
    std::string header, says;
  } cases[] = {
      {"type octile\nheight 4.5\nwidth 4\n", "field 'height': expected a positive integer"},
      {"type octile\nheight 2\nwidth 4 junk\n", "field 'width': expected a positive integer"},
      {"type hexagonal\nheight 2\nwidth 4\n", "field 'type': expected 'octile'"},
      {"type octile\nheight 2\nheight 2\nwidth 4\n", "field 'height': given twice"},
  };
  for (const auto& c : cases) {
    const std::string map = write("bad.map", c.header + rows);
    expect_refused(run_vehsim("run --world " + map + " --cell-size 4 --start 2,2 --goal 14,6"), map, c.says);
  }
}

TEST(Hardening, DuplicatedJsonKeysAreRefused) {
  std::string text = vehsim::test::read_file(terrain("C"));
  text.insert(1, "\"x_N\": 3, ");
  const std::string path = write("dup.json", text);
  expect_refused(run_vehsim("run --world " + path), path, "field 'x_N': given twice");
}

TEST(Hardening, RenderRefusesTruncatedRowsAndDirectories) {
  const fs::path out = vehsim::test::scratch_dir("hardening_render") / "run";
  ASSERT_EQ(run_vehsim("run --world " + terrain("C") + " --out " + out.string()).status, 0);
  std::string csv = vehsim::test::read_file(out / "trajectory.csv");
  csv = csv.substr(0, csv.find('\n', csv.find('\n') + 1));                      // header and one row
  csv = csv.substr(0, csv.rfind(',', csv.rfind(',', csv.rfind(',') - 1) - 1));  // the row cut short
  const std::string cut = write("cut.csv", csv + "\n");
  const std::string png = (vehsim::test::scratch_dir("hardening_render") / "x.png").string();
  expect_refused(run_vehsim("render --world " + terrain("C") + " --trajectory " + cut + " --png " + png), cut,
                 "field 'row 2'");
  const std::string dir = out.string();
  expect_refused(run_vehsim("render --world " + terrain("C") + " --trajectory " + (out / "trajectory.csv").string() +
                            " --plan " + dir + " --png " + png),
                 dir, "is a directory");
  EXPECT_FALSE(fs::exists(png));
}

TEST(Hardening, OneBadWorldAmongGoodOnesStopsTheRaceBeforeAnyRacing) {
  const fs::path dir = vehsim::test::scratch_dir("hardening_mixed");
  fs::copy_file(terrain("C"), dir / "good.json", fs::copy_options::overwrite_existing);
  vehsim::test::write_file(dir, "zbad.json", "{\"x_low\": 0}");
  const CliRun r = run_vehsim("race --worlds " + dir.string());
  expect_refused(r, "zbad.json", "field 'x_high': missing");
  EXPECT_EQ(r.err.find("racing"), std::string::npos) << r.err;
}

namespace {

/// A 2 x 2-cell course terrain `side_m` across, all free but for `walls` (cells as "i,j"), with a
/// 100 m race near its centre.
std::string square_world(const std::string& name, double side_m, const std::vector<std::string>& walls = {},
                         double start_y_m = 0) {
  auto cell = [&](int i, int j) {
    return std::find(walls.begin(), walls.end(), std::to_string(i) + "," + std::to_string(j)) != walls.end() ? "1.0"
                                                                                                             : "0.0";
  };
  char text[640];
  const double c = side_m / 2;
  std::snprintf(text, sizeof text,
                R"({"x_low": 0, "x_high": %.1f, "x_N": 2, "z_low": 0, "z_high": %.1f, "z_N": 2,
      "traversability": [[%s, %s], [%s, %s]],
      "start_pos": {"x": %.1f, "y": %g, "z": %.1f}, "goal_pos": {"x": %.1f, "y": 0, "z": %.1f}})",
                side_m, side_m, cell(0, 0), cell(0, 1), cell(1, 0), cell(1, 1), c - 300, start_y_m, c - 300, c - 200,
                c - 300);
  return write(name, text);
}

/// Largest resident set of any child process this test has waited for, in MB (each test runs in
/// a process of its own under CTest).
double peak_child_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_maxrss / 1024.0;
}

// A 100 m race needs tens of MB whatever the map's size; 1 GB leaves room for the sanitizers.
constexpr double kBoundedRaceMb = 1024;

}  // namespace

TEST(Hardening, AHugeMapRacesInMemoryBoundedByTheRaceRegion) {
  const std::string empty = square_world("empty_100km.json", 100e3);
  const std::string walled = square_world("walled_100km.json", 100e3, {"1,1"});  // a wall 50 km wide
  for (const std::string& world : {empty, walled})
    for (const char* vehicle : {"drone", "car"}) {
      const CliRun r = run_vehsim("run --world " + world + " --vehicle " + vehicle, kMemoryCap);
      EXPECT_EQ(r.status, 0) << world << " " << vehicle << ": " << r.err;
      EXPECT_NE(r.out.find("finished in"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find(" 0 collisions"), std::string::npos) << r.out;
    }
  EXPECT_LT(peak_child_rss_mb(), kBoundedRaceMb);
}

TEST(Hardening, AMapBeyondTheLimitsIsRefusedWhenItLoads) {
  const std::string wide = square_world("wide.json", 1000e3);
  expect_refused(run_vehsim("run --world " + wide), wide,
                 "field 'x_high': the map is 1000000 m across in x; vehsim takes at most 100000 m per side");
  std::string rows;
  for (int r = 0; r < 4; ++r) rows += "....\n";
  const std::string map = write("wide.map", "type octile\nheight 4\nwidth 4\nmap\n" + rows);
  expect_refused(run_vehsim("run --world " + map + " --cell-size 30000 --start 1,1 --goal 2,2"), map,
                 "field '--cell-size': the map is 120000 m across");
  const std::string far = write("far.json", R"({"x_low": 1e9, "x_high": 1.00001e9, "x_N": 1, "z_low": 0,
      "z_high": 10, "z_N": 1, "traversability": [[0]], "start_pos": {"x": 1e9, "y": 0, "z": 1},
      "goal_pos": {"x": 1e9, "y": 0, "z": 9}})");
  expect_refused(run_vehsim("run --world " + far), far, "field 'x_low': 1e+09 m lies beyond 1000000 m from the origin");
}

TEST(Hardening, AStartAboveTheWallsOfAFlatWorldIsRefused) {
  const std::string high = square_world("high.json", 1000, {}, 1e6);
  expect_refused(run_vehsim("run --world " + high + " --vehicle car"), high,
                 "field 'start_pos.y': 1e+06 m is not between the ground (0 m) and the walls' top (7.5 m)");
}

TEST(Hardening, ASpentPlanningBudgetIsBlamedOnTheBudget) {
  // A wall of 5.8 m cells with one free cell: a slit 0.28 m wider than the drone's sphere with
  // its thin margin, too narrow for any centre of the 2 m raster that guides RRT*, so only
  // sampling finds the way (it does, given the default budget), and one iteration does not.
  std::string rows;
  for (int i = 0; i < 9; ++i) {
    rows += i ? ",[" : "[";
    for (int j = 0; j < 9; ++j) rows += std::string(j ? "," : "") + (i == 4 && j != 1 ? "1" : "0");
    rows += "]";
  }
  const std::string slit = write("slit.json",
                                 R"({"x_low": 0, "x_high": 52.2, "x_N": 9, "z_low": 0, "z_high": 52.2, "z_N": 9,
      "start_pos": {"x": 8.7, "y": 0, "z": 30}, "goal_pos": {"x": 43.5, "y": 0, "z": 30},
      "traversability": [)" + rows + "]}");
  expect_refused(run_vehsim("run --world " + slit + " --iterations 1"), slit,
                 "field '--iterations': the drone's RRT* found no path within its budget of 1 iterations");
}

TEST(Hardening, ACarThatCannotTurnThroughABendIsRefusedSayingSo) {
  // A corridor one 3 m cell wide: the car's 2 m body passes the reachability check, but its
  // 4.5 m length cannot turn the corner (nor reverse round it).
  std::string rows;
  for (int r = 0; r < 12; ++r) {
    for (int c = 0; c < 12; ++c) rows += (c == 1 && r >= 1 && r <= 10) || (r == 10 && c >= 1 && c <= 10) ? '.' : '@';
    rows += '\n';
  }
  const std::string map = write("bend.map", "type octile\nheight 12\nwidth 12\nmap\n" + rows);
  expect_refused(run_vehsim("run --vehicle car --world " + map +
                            " --cell-size 3 --start 4.5,12 --goal 31.5,31.5 --goal-tolerance 1"),
                 map,
                 "field '--goal': car planner failed: a way as wide as the car exists, but no way to steer the car "
                 "(4.5 m x 2.0 m, turning radius 6.2 m) through it: every pose its search can reach was explored");
}

TEST(Hardening, JsonNestedBeyondTheLimitIsRefusedNotOverflowingTheStack) {
  const std::string deep =
      write("deep.json", "{\"x_low\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
  expect_refused(run_vehsim("run --world " + deep), deep, "nested deeper than 64 levels");
}
