// The vehsim command line as a user runs it: exit statuses, one-line errors, outputs.
#include "test_util.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace {

using CliRun = vehsim::test::CommandRun;

CliRun run_vehsim(const std::string& args) {
  return vehsim::test::run_command(vehsim::test::command_line(VEHSIM_BIN, args));
}

std::string terrain(const std::string& letter) { return vehsim::test::world_path(letter); }

}  // namespace

TEST(Cli, RunJsonPrintsOneObjectWithTheFields) {
  const CliRun r = run_vehsim("run --world " + terrain("C") + " --vehicle drone --seed 3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"world", "vehicle", "seed", "finished", "race_time_s", "planning_time_s", "collisions",
                          "path_length_m", "max_speed_mps", "max_accel_mps2"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["world"], "terrainC");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["finished"], true);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
}

TEST(Cli, OutWritesTrajectoryPlanAndSummary) {
  const auto dir = vehsim::test::scratch_dir("cli_out") / "run";
  const CliRun r = run_vehsim("run --world " + terrain("C") + " --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream csv(dir / "trajectory.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t,x,y,z,vx,vy,vz,ax,ay,az", 0), 0u);
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  const auto summary = nlohmann::json::parse(vehsim::test::read_file((dir / "summary.json").string()));
  EXPECT_EQ(rows, summary["steps"].get<int>() + 1);
  EXPECT_NEAR(summary["race_time_s"].get<double>(), 0.02 * summary["steps"].get<int>(), 1e-9);
  const auto plan = nlohmann::json::parse(vehsim::test::read_file((dir / "plan.json").string()));
  EXPECT_GE(plan["path"].size(), 2u);
  EXPECT_GT(plan["trajectory"].size(), 10u);
}

TEST(Cli, BadInputIsOneLineExitTwo) {
  const auto dir = vehsim::test::scratch_dir("cli_bad");
  const std::string broken = vehsim::test::write_file(dir, "broken.json", "{\"x_low\": 50, ");
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"run --world " + broken, "broken.json: field '(document)'"},
      {"run --world /nonexistent.json", "/nonexistent.json: field 'file'"},
      {"run --world " + terrain("A") + " --start 55,155", "field '--start'"},  // inside a wall
      {"run --world " + terrain("A") + " --goal 9999,0", "field '--goal'"},
      {"run --world " + terrain("A") + " --start abc", "field '--start'"},
      {"run --world " + terrain("A") + " --goal-tolerance -1", "field '--goal-tolerance'"},
      {"run --world " + terrain("A") + " --goal-tolerance 2", "field 'goal_tolerance'"},  // below the 3 m altitude
  };
  for (const Case& c : cases) {
    const CliRun r = run_vehsim(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(Cli, UsageErrorsExitTwoAndHelpExitsZero) {
  EXPECT_EQ(run_vehsim("").status, 2);
  EXPECT_EQ(run_vehsim("fly").status, 2);
  EXPECT_EQ(run_vehsim("run").status, 2);  // --world is required
  EXPECT_EQ(run_vehsim("run --world x --vehicle boat").status, 2);
  EXPECT_EQ(run_vehsim("--help").status, 0);
  EXPECT_EQ(run_vehsim("run --help").status, 0);
  EXPECT_EQ(run_vehsim("race --help").status, 0);
}

TEST(Cli, MovingAiMapWithStartAndGoal) {
  const std::string map = std::string(VEHSIM_TEST_CORPUS) + "/movingai/room-32-32-4.map";
  if (!std::filesystem::exists(map)) GTEST_SKIP();
  // 32 x 32 cells of 8 m: rooms with one-cell doors, wide enough for the 5.4 m drone.
  const CliRun ok = run_vehsim("run --world " + map + " --cell-size 8 --start 20,20 --goal 236,236 --json");
  EXPECT_EQ(ok.status, 0) << ok.err;
  // 6 m doors leave 0.6 m to spare: only the thin planning margin gets through.
  const CliRun narrow = run_vehsim("run --world " + map + " --cell-size 6 --start 15,15 --goal 177,177 --json");
  EXPECT_EQ(narrow.status, 0) << narrow.err;
  const CliRun missing = run_vehsim("run --world " + map + " --cell-size 8 --start 20,20");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("field '--goal'"), std::string::npos) << missing.err;
}

TEST(Cli, ARunOnAMovingAiMapRendersWithTheSameStartAndGoal) {
  const std::string map = std::string(VEHSIM_TEST_CORPUS) + "/movingai/room-32-32-4.map";
  if (!std::filesystem::exists(map)) GTEST_SKIP();
  const auto dir = vehsim::test::scratch_dir("cli_movingai_png");
  const std::string place = " --cell-size 8 --start 20,20 --goal 236,236";
  const CliRun r = run_vehsim("run --world " + map + place + " --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string png = (dir / "room.png").string(), saved = " --trajectory " + (dir / "out/trajectory.csv").string();
  const CliRun re = run_vehsim("render --world " + map + place + saved + " --png " + png + " --size 400x300");
  ASSERT_EQ(re.status, 0) << re.err;
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  // Without them the map has no start or goal, and render says so.
  const CliRun bare = run_vehsim("render --world " + map + " --cell-size 8" + saved + " --png " + png);
  EXPECT_EQ(bare.status, 2);
  EXPECT_NE(bare.err.find("field '--start'"), std::string::npos) << bare.err;
}

TEST(Cli, RaceLeaderboardCoversEveryTerrain) {
  const CliRun r = run_vehsim("race --vehicle drone");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* w : {"terrainA", "terrainB", "terrainC", "terrainD", "terrainE"})
    EXPECT_NE(r.out.find(w), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("DNF"), std::string::npos) << r.out;
}

TEST(Cli, CarRunReportsTurnRadiusAndReversing) {
  // Start 6 m short of terrain A's border wall, facing it: too close to turn without backing up.
  const CliRun r = run_vehsim("run --world " + terrain("A") + " --vehicle car --start 230,234 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vehicle"], "car");
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_GT(j["min_turn_radius_m"].get<double>(), 0.0);
  EXPECT_GT(j["reversing_s"].get<double>(), 0.0);
  EXPECT_LT(j["reversing_s"].get<double>(), j["race_time_s"].get<double>());
  EXPECT_EQ(j["finished"], true);
}

TEST(Cli, ATrackFileIsAWorldRacedForTheLapsAskedWithEachLapInTheJson) {
  const CliRun r =
      run_vehsim("run --world " + vehsim::test::circuit_path("Norisring.csv") + " --vehicle car --laps 3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["world"], "Norisring");
  EXPECT_EQ(j["laps"], 3);
  ASSERT_EQ(j["lap_times_s"].size(), 3u);
  double total = 0, best = 1e9;
  for (const auto& t : j["lap_times_s"]) total += t.get<double>(), best = std::min(best, t.get<double>());
  EXPECT_NEAR(total, j["race_time_s"].get<double>(), 1e-9);
  EXPECT_EQ(j["best_lap_s"].get<double>(), best);
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_GT(j["lower_bound_s"].get<double>(), 0);
  EXPECT_LE(j["lower_bound_s"].get<double>(), j["race_time_s"].get<double>());
}

TEST(Cli, LapsAreRefusedOffACircuitAndAStartOrGoalOnOne) {
  const std::pair<std::string, const char*> cases[] = {
      {"run --world " + terrain("A") + " --laps 2", "laps"},
      {"run --world " + vehsim::test::circuit_path("Monza.csv") + " --laps 0", "laps"},
      {"run --world " + vehsim::test::circuit_path("Monza.csv") + " --laps 7", "more than an hour"},
      {"run --world " + vehsim::test::circuit_path("Monza.csv") + " --start 0,0", "--start"},
      {"run --world " + vehsim::test::circuit_path("Monza.csv") + " --goal 0,0", "--goal"}};
  for (const auto& [args, field] : cases) {
    const CliRun r = run_vehsim(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(field), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(Cli, RaceWithoutVehicleRacesBothOnEveryShippedWorld) {
  // The five course terrains, the four heightfield worlds and the three circuits (2 laps each).
  const CliRun r = run_vehsim("race --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 24u);
  int cars = 0, hills = 0, circuits = 0;
  for (const auto& e : j) {
    cars += e["vehicle"] == "car";
    hills += e["climb_m"].get<double>() > 0.5;  // raced in 3D over the hills
    EXPECT_TRUE(e["finished"].get<bool>()) << e.dump();
    EXPECT_EQ(e["collisions"], 0) << e.dump();
    if (e.contains("laps")) {
      ++circuits;
      EXPECT_EQ(e["laps"], 2) << e.dump();
      EXPECT_EQ(e["lap_times_s"].size(), 2u) << e.dump();
    }
  }
  EXPECT_EQ(cars, 12);
  EXPECT_EQ(hills, 8);
  EXPECT_EQ(circuits, 6);
}

TEST(Cli, SnapshotsFromRunAndFromSavedFiles) {
  const auto dir = vehsim::test::scratch_dir("cli_png");
  const std::string run_png = (dir / "run.png").string(), replay_png = (dir / "replay.png").string();
  const CliRun r = run_vehsim("run --world " + terrain("C") + " --out " + (dir / "out").string() + " --png " + run_png +
                              " --size 400x300");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(run_png));
  const CliRun re =
      run_vehsim("render --world " + terrain("C") + " --trajectory " + (dir / "out/trajectory.csv").string() +
                 " --plan " + (dir / "out/plan.json").string() + " --png " + replay_png + " --view oblique");
  ASSERT_EQ(re.status, 0) << re.err;
  EXPECT_GT(std::filesystem::file_size(replay_png), 1000u);
  const CliRun bad = run_vehsim("run --world " + terrain("C") + " --png " + run_png + " --size 12xbig");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("field '--size'"), std::string::npos) << bad.err;
  const CliRun missing =
      run_vehsim("render --world " + terrain("C") + " --trajectory /nonexistent.csv --png " + replay_png);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("/nonexistent.csv: field 'file'"), std::string::npos) << missing.err;
}

TEST(Cli, BaselineCheckFlagsSlowerRunsAndPassesFasterOnes) {
  const auto dir = vehsim::test::scratch_dir("cli_baseline");
  const std::string base = (dir / "base.json").string();
  ASSERT_EQ(run_vehsim("race --vehicle drone --only terrainC --write-baseline " + base + " --seeds 1").status, 0);
  auto doc = nlohmann::json::parse(vehsim::test::read_file(base));
  ASSERT_EQ(doc["runs"].size(), 1u);
  const double t = doc["runs"][0]["race_time_s"].get<double>();
  auto check = [&](double old_time, const std::string& hash) {
    doc["runs"][0]["race_time_s"] = old_time;
    if (!hash.empty()) doc["runs"][0]["trajectory_hash"] = hash;
    std::ofstream(base) << doc.dump();
    return run_vehsim("race --check " + base);
  };
  const CliRun same = check(t, "");
  EXPECT_EQ(same.status, 0) << same.out;
  EXPECT_NE(same.out.find(" ok"), std::string::npos) << same.out;
  const CliRun slower = check(t / 1.02, "");  // the baseline was 2% faster: we regressed
  EXPECT_EQ(slower.status, 4) << slower.out;
  EXPECT_NE(slower.out.find("SLOWER"), std::string::npos) << slower.out;
  EXPECT_NE(slower.err.find("regression"), std::string::npos) << slower.err;
  const CliRun within = check(t / 1.005, "");  // within the 1% tolerance
  EXPECT_EQ(within.status, 0) << within.out;
  const CliRun faster = check(t * 1.1, "");
  EXPECT_EQ(faster.status, 0);
  EXPECT_NE(faster.out.find("faster"), std::string::npos) << faster.out;
  const CliRun other = check(t, "0000000000000000");
  EXPECT_EQ(other.status, 0);
  EXPECT_NE(other.out.find("note: same time, different trajectory"), std::string::npos) << other.out;
}

namespace {
std::string test_plugin(const char* name) { return std::string(VEHSIM_TEST_PLUGIN_DIR) + "/lib" + name + ".so"; }

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }
}  // namespace

TEST(Cli, RacersListsTheBuiltInsAndAPluginsRacers) {
  const CliRun plain = run_vehsim("racers");
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.out.rfind("drone\tdrone\t", 0), 0u) << plain.out;
  EXPECT_NE(plain.out.find("\ncar\tcar\t"), std::string::npos) << plain.out;
  EXPECT_EQ(lines(plain.out), 2);
  const CliRun with = run_vehsim("racers --plugin " + test_plugin("vehsim_test_good_plugin"));
  ASSERT_EQ(with.status, 0) << with.err;
  EXPECT_NE(with.out.find("\ntest-soft-drone\tdrone\t"), std::string::npos) << with.out;
  EXPECT_EQ(lines(with.out), 3);
}

TEST(Cli, APluginRacerRunsWithOutPngAndCheck) {
  const auto dir = vehsim::test::scratch_dir("cli_plugin");
  const std::string plug = " --plugin " + test_plugin("vehsim_test_good_plugin");
  const CliRun r = run_vehsim("run --world " + terrain("C") + " --racer test-soft-drone" + plug + " --json --out " +
                              (dir / "out").string() + " --png " + (dir / "c.png").string() + " --size 320x240");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["racer"], "test-soft-drone");
  EXPECT_EQ(j["vehicle"], "drone");
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "c.png"));
  const std::string base = (dir / "base.json").string();
  ASSERT_EQ(
      run_vehsim("race --racer test-soft-drone" + plug + " --only terrainC --write-baseline " + base + " --seeds 1")
          .status,
      0);
  const CliRun check = run_vehsim("race --racer test-soft-drone" + plug + " --only terrainC --check " + base);
  EXPECT_EQ(check.status, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("test-soft-drone"), std::string::npos) << check.out;
}

TEST(Cli, PluginErrorsAreOneLineAndExitTwo) {
  const std::string world = " --world " + terrain("C");
  const struct {
    std::string args, says;
  } cases[] = {
      {"racers --plugin /nonexistent/libx.so", "no such file"},
      {"racers --plugin " + test_plugin("vehsim_test_no_entry_plugin"), "not a vehsim plugin"},
      {"racers --plugin " + test_plugin("vehsim_test_old_abi_plugin"), "built for plugin ABI 999"},
      {"run" + world + " --racer boat", "unknown racer 'boat'"},
      {"run" + world + " --racer \"$(printf 'bo\\nat')\"", "unknown racer 'bo\\x0aat'"},
      {"run" + world + " --set nope=1", "field '--set': no option or parameter of racer 'drone' named 'nope'"},
      {"run" + world + " --vehicle car --set slow_share=2", "field '--set': slow_share: expected 0.01 to 1, got 2"},
      {"race --racer boat", "unknown racer 'boat'"},
      {"run" + world + " --racer car --vehicle drone", "either --racer or --vehicle"},
  };
  for (const auto& c : cases) {
    const CliRun r = run_vehsim(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(lines(r.err), 1) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

TEST(Cli, RacesOnSeveralThreadsGiveWhatOneThreadGives) {
  // Drones and cars, several seeds, a heightfield world among flat ones: every result but the
  // wall-clock planning time is identical, in the same order.
  const std::string args = " --only terrainC --only terrainD --only limits --seeds 1 --seeds 2 --json";
  const CliRun one = run_vehsim("race --jobs 1" + args + " --write-baseline " +
                                (vehsim::test::scratch_dir("cli_jobs") / "one.json").string());
  const CliRun four = run_vehsim("race --jobs 4" + args + " --write-baseline " +
                                 (vehsim::test::scratch_dir("cli_jobs") / "four.json").string());
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(four.status, 0) << four.err;
  auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(four.out);
  ASSERT_EQ(a.size(), 12u);  // 2 racers x 3 worlds x 2 seeds
  for (auto* runs : {&a, &b})
    for (auto& r : *runs) r.erase("planning_time_s");
  EXPECT_EQ(a, b);
  EXPECT_EQ(vehsim::test::read_file((vehsim::test::scratch_dir("cli_jobs") / "one.json").string()),
            vehsim::test::read_file((vehsim::test::scratch_dir("cli_jobs") / "four.json").string()));
  EXPECT_EQ(run_vehsim("race --jobs 0 --only terrainC").status, 2);
}

namespace {

/// A sweep over terrain C: drone and car, seeds 1 and 2 (four runs).
std::string sweep_spec(const std::filesystem::path& dir) {
  return vehsim::test::write_file(
      dir, "spec.json",
      "{\"worlds\": [\"" + terrain("C") + "\"], \"racers\": [\"drone\", \"car\"], \"seeds\": [\"1-2\"]}");
}

/// The lines of a results file without the fields that differ from run to run (wall clock).
std::vector<nlohmann::json> sweep_lines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::istringstream in(vehsim::test::read_file(path));
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("planning_time_s");
    j.erase("started_utc");
    out.push_back(j);
  }
  return out;
}

}  // namespace

TEST(Cli, SweepResultsDoNotDependOnJobsAndItsShardsMakeTheWhole) {
  const auto dir = vehsim::test::scratch_dir("cli_sweep");
  const std::string spec = sweep_spec(dir);
  const std::string one = (dir / "one.jsonl").string(), two = (dir / "two.jsonl").string();
  ASSERT_EQ(run_vehsim("sweep " + spec + " --out " + one + " --jobs 1").status, 0);
  ASSERT_EQ(run_vehsim("sweep " + spec + " --out " + two + " --jobs 2").status, 0);
  const auto whole = sweep_lines(one);
  ASSERT_EQ(whole.size(), 4u);
  EXPECT_EQ(sweep_lines(two), whole);
  for (std::size_t k = 0; k < whole.size(); ++k) {
    EXPECT_EQ(whole[k]["run"], k);
    EXPECT_EQ(whole[k]["finished"], true);
    for (const char* key :
         {"world_file", "racer", "seed", "options", "trajectory_hash", "vehsim_version", "git_commit", "host"})
      EXPECT_TRUE(whole[k].contains(key)) << key;
  }
  EXPECT_EQ(whole[2]["racer"], "car");
  std::vector<nlohmann::json> merged;
  for (int k = 1; k <= 3; ++k) {
    const std::string part = (dir / ("shard" + std::to_string(k) + ".jsonl")).string();
    ASSERT_EQ(run_vehsim("sweep " + spec + " --out " + part + " --shard " + std::to_string(k) + "/3").status, 0);
    for (auto& j : sweep_lines(part)) merged.push_back(j);
  }
  std::sort(merged.begin(), merged.end(), [](const auto& a, const auto& b) { return a["run"] < b["run"]; });
  EXPECT_EQ(merged, whole);
  const CliRun list = run_vehsim("sweep " + spec + " --list --shard 2/3");
  EXPECT_EQ(list.status, 0);
  EXPECT_EQ(std::count(list.out.begin(), list.out.end(), '\n'), 1);  // run 1 only
  EXPECT_NE(list.out.find("\"run\":1"), std::string::npos);
}

TEST(Cli, SweepResumesAnInterruptedShardKeepingItsWholeLines) {
  const auto dir = vehsim::test::scratch_dir("cli_sweep_resume");
  const std::string spec = sweep_spec(dir);
  const std::string full = (dir / "full.jsonl").string(), out = (dir / "out.jsonl").string();
  ASSERT_EQ(run_vehsim("sweep " + spec + " --out " + full).status, 0);
  std::string first;
  std::getline(std::istringstream(vehsim::test::read_file(full)) >> std::ws, first);
  // What a killed run leaves: no results file, a partial one with a whole line and a cut one.
  vehsim::test::write_file(dir, "out.jsonl.partial", first + "\n{\"run\": 3, \"fini");
  const CliRun r = run_vehsim("sweep " + spec + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("1 already done"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  std::string again;
  std::getline(std::istringstream(vehsim::test::read_file(out)) >> std::ws, again);
  EXPECT_EQ(again, first) << "the line raced before is kept, not raced again";
  EXPECT_EQ(sweep_lines(out), sweep_lines(full));
  // A finished shard is left alone; another shard's file is refused.
  EXPECT_EQ(run_vehsim("sweep " + spec + " --out " + out).status, 0);
  const CliRun other = run_vehsim("sweep " + spec + " --out " + out + " --shard 1/2");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("--out"), std::string::npos) << other.err;
}

TEST(Cli, SweepRefusesABadSpecInOneLine) {
  const auto dir = vehsim::test::scratch_dir("cli_sweep_bad");
  const std::string spec =
      vehsim::test::write_file(dir, "spec.json", R"({"worlds": ["x.json"], "racers": ["drone"], "seeds": [1]})");
  const CliRun r = run_vehsim("sweep " + spec + " --out " + (dir / "r.jsonl").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("worlds[0]"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "r.jsonl"));
  EXPECT_EQ(run_vehsim("sweep " + spec + " --shard 3/2 --list").status, 2);
}

TEST(Cli, SweepRefusesAQueryWhoseScenarioStatesAnotherMapSize) {
  const auto dir = vehsim::test::scratch_dir("cli_sweep_map_size");
  vehsim::test::write_file(dir, "q.map", "type octile\nheight 4\nwidth 6\nmap\n......\n......\n......\n......\n");
  vehsim::test::write_file(dir, "q.map.scen", "version 1\n1\tq.map\t32\t32\t1\t1\t4\t2\t3.5\n");
  const std::string spec = vehsim::test::write_file(
      dir, "spec.json", R"({"movingai": [{"map": "q.map", "cell_size_m": 8}], "racers": ["drone"], "seeds": [1]})");
  const CliRun r = run_vehsim("sweep " + spec + " --out " + (dir / "r.jsonl").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("q.map.scen: field 'line 2': for a 32 x 32 map"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "r.jsonl"));
}
