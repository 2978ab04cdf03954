// A racer that misbehaves costs only its own run: what a plugin's racer throws, a null
// controller, plans and commands that are not finite, and sweeps that share a results file.
// Each racer of tests/plugins/evil_plugin.cpp misbehaves one way.
#include "test_util.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace {

using vehsim::test::CommandRun;

const std::string kPlugin = std::string(VEHSIM_TEST_PLUGIN_DIR) + "/libvehsim_test_evil_plugin.so";

CommandRun run_vehsim(const std::string& args) {
  return vehsim::test::run_command(vehsim::test::command_line(VEHSIM_BIN, args));
}

std::string terrain_c() { return vehsim::test::world_path("C"); }

/// One line on stderr, exit status 2, the racer and what it did named.
void expect_one_line_refusal(const CommandRun& r, const std::string& racer, const std::string& what) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("racer '" + racer + "'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

std::vector<nlohmann::json> lines_of(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

}  // namespace

TEST(Misbehaviour, ARacerThatThrowsInPlanningIsRefusedInOneLineNamingIt) {
  const std::string run = "run --world " + terrain_c() + " --plugin " + kPlugin + " --racer ";
  expect_one_line_refusal(run_vehsim(run + "evil-throw-plan"), "evil-throw-plan", "failed in plan(): plan exploded");
  expect_one_line_refusal(run_vehsim(run + "evil-throw-int"), "evil-throw-int", "not a std::exception");
}

TEST(Misbehaviour, ANullControllerANonFinitePlanAndAThrowingControllerAreRefused) {
  const std::string run = "run --world " + terrain_c() + " --plugin " + kPlugin + " --racer ";
  expect_one_line_refusal(run_vehsim(run + "evil-null-controller"), "evil-null-controller", "made no controller");
  expect_one_line_refusal(run_vehsim(run + "evil-nan-plan"), "evil-nan-plan", "not finite (racing_line[");
  expect_one_line_refusal(run_vehsim(run + "evil-throw-command"), "evil-throw-command", "command exploded");
}

TEST(Misbehaviour, ANonFiniteCommandRetiresTheRunAndEveryOutputStaysFinite) {
  for (const char* racer : {"evil-nan-command", "evil-inf-command"}) {
    const auto dir = vehsim::test::scratch_dir(std::string("misbehaviour_") + racer);
    const CommandRun r = run_vehsim("run --world " + terrain_c() + " --plugin " + kPlugin + " --racer " + racer +
                                    " --json --out " + (dir / "out").string() + " --png " + (dir / "c.png").string());
    EXPECT_EQ(r.status, 3) << r.err;  // raced, did not finish
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["finished"], false);
    EXPECT_EQ(j["retired"], "the controller's command at step 11 is not finite") << j.dump();
    EXPECT_EQ(j["steps"], 10);  // the ten steps before it
    const std::string csv = vehsim::test::read_file((dir / "out" / "trajectory.csv").string());
    EXPECT_EQ(csv.find("nan"), std::string::npos);
    EXPECT_EQ(csv.find("inf"), std::string::npos);
    EXPECT_TRUE(std::filesystem::file_size(dir / "c.png") > 0);
    // vehsim's own render reads back what it wrote.
    const CommandRun again =
        run_vehsim("render --world " + terrain_c() + " --trajectory " + (dir / "out" / "trajectory.csv").string() +
                   " --plan " + (dir / "out" / "plan.json").string() + " --png " + (dir / "r.png").string());
    EXPECT_EQ(again.status, 0) << again.err;
  }
}

TEST(Misbehaviour, ASweepWithRacersThatThrowRacesEveryOtherRunAndRecordsTheirFaults) {
  const auto dir = vehsim::test::scratch_dir("misbehaviour_sweep");
  const std::string spec = vehsim::test::write_file(
      dir, "spec.json",
      R"({"worlds": [")" + terrain_c() +
          R"("], "racers": ["drone", "evil-throw-plan", "evil-throw-int", "evil-null-controller", "car"],
              "seeds": ["1-2"]})");
  const std::string out = (dir / "r.jsonl").string();
  const CommandRun r = run_vehsim("sweep " + spec + " --out " + out + " --jobs 2 --plugin " + kPlugin);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<nlohmann::json> lines = lines_of(out);
  ASSERT_EQ(lines.size(), 10u);
  std::set<std::string> finished, refused;
  for (const auto& j : lines) {
    if (j.value("finished", false)) finished.insert(j["racer"].get<std::string>());
    if (j.contains("refused")) {
      refused.insert(j["racer"].get<std::string>());
      EXPECT_NE(j["refused"].get<std::string>().find("racer '" + j["racer"].get<std::string>() + "'"),
                std::string::npos)
          << j.dump();
    }
  }
  EXPECT_EQ(finished, (std::set<std::string>{"drone", "car"}));
  EXPECT_EQ(refused, (std::set<std::string>{"evil-throw-plan", "evil-throw-int", "evil-null-controller"}));
  // The results merge into the lap-time database like any others.
  const CommandRun merged = run_vehsim("db merge " + out + " --db " + (dir / "db.sqlite").string());
  EXPECT_EQ(merged.status, 0) << merged.err;
}

TEST(Misbehaviour, ASecondSweepWritingTheSameResultsFileIsRefusedInOneLine) {
  const auto dir = vehsim::test::scratch_dir("misbehaviour_lock");
  const std::string spec = vehsim::test::write_file(
      dir, "spec.json", R"({"worlds": [")" + terrain_c() + R"("], "racers": ["drone"], "seeds": [1]})");
  const std::string out = (dir / "r.jsonl").string();
  // A sweep already writing it holds its lock.
  const int fd = ::open((out + ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const CommandRun second = run_vehsim("sweep " + spec + " --out " + out);
  EXPECT_EQ(second.status, 2);
  EXPECT_NE(second.err.find("another sweep is writing it"), std::string::npos) << second.err;
  EXPECT_EQ(std::count(second.err.begin(), second.err.end(), '\n'), 1) << second.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  ::close(fd);
  const CommandRun after = run_vehsim("sweep " + spec + " --out " + out);
  EXPECT_EQ(after.status, 0) << after.err;
  EXPECT_EQ(lines_of(out).size(), 1u);
  EXPECT_FALSE(std::filesystem::exists(out + ".lock"));
}

TEST(Misbehaviour, AKeptLineThatAMergeWouldRefuseIsRacedAgainOnResume) {
  const auto dir = vehsim::test::scratch_dir("misbehaviour_resume");
  const std::string spec = vehsim::test::write_file(
      dir, "spec.json", R"({"worlds": [")" + terrain_c() + R"("], "racers": ["drone"], "seeds": [1, 2]})");
  const std::string out = (dir / "r.jsonl").string();
  ASSERT_EQ(run_vehsim("sweep " + spec + " --out " + out).status, 0);
  std::vector<nlohmann::json> good = lines_of(out);
  ASSERT_EQ(good.size(), 2u);
  // As a kill left it: the first run's line, spoiled, in the partial file.
  nlohmann::json spoiled = good[0];
  spoiled["race_time_s"] = "fast";
  std::filesystem::remove(out);
  vehsim::test::write_file(dir, "r.jsonl.partial", spoiled.dump() + "\n");
  const CommandRun resumed = run_vehsim("sweep " + spec + " --out " + out);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  const std::vector<nlohmann::json> lines = lines_of(out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["race_time_s"], good[0]["race_time_s"]);  // raced again, not kept
  EXPECT_EQ(run_vehsim("db merge " + out + " --db " + (dir / "db.sqlite").string()).status, 0);
}

TEST(Misbehaviour, AnEmptyShardIsRefusedRatherThanRacingEverything) {
  const auto dir = vehsim::test::scratch_dir("misbehaviour_shard");
  const std::string spec = vehsim::test::write_file(
      dir, "spec.json", R"({"worlds": [")" + terrain_c() + R"("], "racers": ["drone"], "seeds": [1]})");
  const CommandRun r = run_vehsim("sweep " + spec + " --list --shard ''");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("field '--shard'"), std::string::npos) << r.err;
}

TEST(Misbehaviour, AGiveUpTimeOverAnHourIsRefusedSoThatARaceStaysBoundedInMemory) {
  const CommandRun r = run_vehsim("run --world " + terrain_c() + " --set give_up_s=1000000");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("give_up_s: expected 0.001 to 3600"), std::string::npos) << r.err;
}

TEST(Misbehaviour, UnderIsolateARacerThatCrashesOrExitsCostsOnlyItsOwnRuns) {
  const auto dir = vehsim::test::scratch_dir("misbehaviour_isolate");
  const std::string spec = vehsim::test::write_file(
      dir, "spec.json",
      R"({"worlds": [")" + terrain_c() + R"("], "racers": ["drone", "evil-crash", "evil-exit", "car"], "seeds": [1]})");
  const std::string out = (dir / "r.jsonl").string();
  const CommandRun r = run_vehsim("sweep " + spec + " --out " + out + " --jobs 2 --isolate --plugin " + kPlugin);
  ASSERT_EQ(r.status, 0) << r.err;
  std::map<std::string, nlohmann::json> by_racer;
  for (const auto& j : lines_of(out)) by_racer[j["racer"].get<std::string>()] = j;
  ASSERT_EQ(by_racer.size(), 4u);
  EXPECT_EQ(by_racer["drone"]["finished"], true);
  EXPECT_EQ(by_racer["car"]["finished"], true);
  EXPECT_NE(by_racer["evil-crash"]["refused"].get<std::string>().find("crashed: signal 9"), std::string::npos)
      << by_racer["evil-crash"].dump();
  EXPECT_NE(by_racer["evil-exit"]["refused"].get<std::string>().find("ended its process"), std::string::npos)
      << by_racer["evil-exit"].dump();
  // The same races isolated or not: the built-in racers' lines are the same race.
  const std::string plain_out = (dir / "plain.jsonl").string();
  const std::string plain_spec = vehsim::test::write_file(
      dir, "plain.json", R"({"worlds": [")" + terrain_c() + R"("], "racers": ["drone", "car"], "seeds": [1]})");
  ASSERT_EQ(run_vehsim("sweep " + plain_spec + " --out " + plain_out).status, 0);
  for (const auto& j : lines_of(plain_out))
    EXPECT_EQ(j["trajectory_hash"], by_racer[j["racer"].get<std::string>()]["trajectory_hash"]);
}

TEST(Misbehaviour, WithoutIsolateARacerThatExitsEndsTheSweepWithStatusTwoKeepingWhatFinished) {
  const auto dir = vehsim::test::scratch_dir("misbehaviour_exit");
  const std::string spec = vehsim::test::write_file(
      dir, "spec.json", R"({"worlds": [")" + terrain_c() + R"("], "racers": ["drone", "evil-exit"], "seeds": [1]})");
  const std::string out = (dir / "r.jsonl").string();
  const CommandRun r = run_vehsim("sweep " + spec + " --out " + out + " --jobs 1 --plugin " + kPlugin);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("a racer ended the process in the middle of the sweep"), std::string::npos) << r.err;
  const std::vector<nlohmann::json> kept = lines_of(out + ".partial");
  ASSERT_EQ(kept.size(), 1u);  // the drone's run, written as it finished
  EXPECT_EQ(kept[0]["racer"], "drone");
}

TEST(Misbehaviour, AVehicleThatUnderstatesItsLimitsBeatsItsBoundAndRaceCheckCallsThatARegression) {
  const auto dir = vehsim::test::scratch_dir("misbehaviour_understated");
  const std::string worlds = std::filesystem::path(terrain_c()).parent_path().string();
  const std::string race =
      "race --racer evil-understated-limits --only terrainC --worlds " + worlds + " --plugin " + kPlugin;
  const std::string baseline = (dir / "b.json").string();
  const CommandRun written = run_vehsim(race + " --write-baseline " + baseline);
  ASSERT_EQ(written.status, 0) << written.err;
  const CommandRun checked = run_vehsim(race + " --check " + baseline);
  EXPECT_EQ(checked.status, 4) << checked.out << checked.err;  // the same time, but under its bound
  EXPECT_NE(checked.out.find("UNDER ITS BOUND"), std::string::npos) << checked.out;
  const nlohmann::json j = nlohmann::json::parse(
      run_vehsim("run --world " + terrain_c() + " --plugin " + kPlugin + " --racer evil-understated-limits --json")
          .out);
  EXPECT_LT(j["gap"].get<double>(), 1.0) << j.dump();
}
