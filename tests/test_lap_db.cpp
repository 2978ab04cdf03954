// The lap-time database as a user builds it: sweep results merged (idempotently, shards into the
// whole), bad results refused in one line, OMPL benchmark logs the Debian OMPL script reads, and
// the report's plots and table.
#include "test_util.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using vehsim::test::CommandRun;

CommandRun vehsim_cmd(const std::string& args) {
  return vehsim::test::run_command(vehsim::test::command_line(VEHSIM_BIN, args));
}

/// The rows of a query, each as one text of its columns ("|" between them).
std::vector<std::string> query(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  std::vector<std::string> rows;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << "cannot open " << db;
    sqlite3_close(h);
    return rows;
  }
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) ADD_FAILURE() << sqlite3_errmsg(h);
  while (st && sqlite3_step(st) == SQLITE_ROW) {
    std::string row;
    for (int c = 0; c < sqlite3_column_count(st); ++c) {
      const auto* t = sqlite3_column_text(st, c);
      if (c > 0) row += '|';
      row += t ? reinterpret_cast<const char*>(t) : "NULL";
    }
    rows.push_back(row);
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return rows;
}

/// What a race did, per row, without where and when it ran (host, start, planning wall clock).
std::vector<std::string> outcomes(const std::string& db) {
  return query(db,
               "SELECT git_commit, world, vehicle, racer, seed, options, finished, refused, race_time_s, collisions, "
               "path_length_m, trajectory_hash, sweep_run FROM runs ORDER BY world, racer, seed, options");
}

/// A sweep of terrain C, drone and car, seeds 1-2, planner_iterations_after_solution 500 and 1000.
std::string spec_in(const fs::path& dir) {
  return vehsim::test::write_file(dir, "spec.json",
                                  "{\"worlds\": [\"" + vehsim::test::world_path("C") +
                                      "\"], \"racers\": [\"drone\", \"car\"], \"seeds\": [\"1-2\"], \"options\": "
                                      "{\"planner_iterations_after_solution\": [500, 1000]}}");
}

/// The spec raced once whole (--jobs 1) into `whole.jsonl`, and as two shards.
struct Sweep {
  fs::path dir;
  std::string whole, shard1, shard2;
};

const Sweep& raced() {
  static const Sweep s = [] {
    Sweep s{vehsim::test::scratch_dir("lap_db_sweep"), "", "", ""};
    const std::string spec = spec_in(s.dir);
    s.whole = (s.dir / "whole.jsonl").string();
    s.shard1 = (s.dir / "results-1.jsonl").string();
    s.shard2 = (s.dir / "results-2.jsonl").string();
    EXPECT_EQ(vehsim_cmd("sweep " + spec + " --out " + s.whole + " --jobs 1").status, 0);
    EXPECT_EQ(vehsim_cmd("sweep " + spec + " --out " + s.shard1 + " --shard 1/2 --jobs 2").status, 0);
    EXPECT_EQ(vehsim_cmd("sweep " + spec + " --out " + s.shard2 + " --shard 2/2 --jobs 2").status, 0);
    return s;
  }();
  return s;
}

TEST(LapDb, ShardsMergeIntoTheDatabaseOfTheWholeSweepAndMergingAgainChangesNothing) {
  const Sweep& s = raced();
  const std::string one = (s.dir / "one.sqlite").string(), sharded = (s.dir / "sharded.sqlite").string();
  fs::remove(one), fs::remove(sharded);
  ASSERT_EQ(vehsim_cmd("db merge " + s.whole + " --db " + one).status, 0);
  ASSERT_EQ(vehsim_cmd("db merge " + s.shard2 + " --db " + sharded).status, 0);
  const CommandRun again = vehsim_cmd("db merge " + s.shard1 + " " + s.shard2 + " --db " + sharded);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("4 runs added, 4 already there"), std::string::npos) << again.err;
  const std::vector<std::string> rows = outcomes(one);
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(outcomes(sharded), rows);
  // The schema's columns and the options one per row.
  EXPECT_EQ(query(one, "SELECT value FROM meta WHERE key = 'schema_version'"), std::vector<std::string>{"3"});
  // Every race of terrain C has its bound, and none beats it.
  EXPECT_EQ(query(one,
                  "SELECT count(*) FROM runs WHERE lower_bound_s > 0 AND gap >= 1 AND "
                  "abs(gap - race_time_s / lower_bound_s) < 1e-9"),
            std::vector<std::string>{"8"});
  EXPECT_EQ(query(one, "SELECT count(*) FROM runs WHERE finished = 1 AND collisions = 0"),
            std::vector<std::string>{"8"});
  EXPECT_EQ(query(one, "SELECT DISTINCT options FROM runs ORDER BY options"),
            (std::vector<std::string>{R"({"planner_iterations_after_solution":1000})",
                                      R"({"planner_iterations_after_solution":500})"}));
  EXPECT_EQ(query(one, "SELECT count(*) FROM run_options WHERE name = 'planner_iterations_after_solution'"),
            std::vector<std::string>{"8"});
}

TEST(LapDb, BadResultsAreRefusedInOneLineLeavingTheDatabaseAsItWas) {
  const Sweep& s = raced();
  const fs::path dir = vehsim::test::scratch_dir("lap_db_bad");
  const std::string db = (dir / "db.sqlite").string();
  ASSERT_EQ(vehsim_cmd("db merge " + s.shard1 + " --db " + db).status, 0);
  const std::vector<std::string> before = outcomes(db);
  std::string first, second;
  {
    std::istringstream in(vehsim::test::read_file(s.shard2));
    std::getline(in, first);
    std::getline(in, second);
  }
  std::string raced_before;  // a line of shard 1, now with another outcome
  std::getline(std::istringstream(vehsim::test::read_file(s.shard1)), raced_before);
  nlohmann::json changed = nlohmann::json::parse(raced_before);
  changed["trajectory_hash"] = "0000000000000000";
  const struct {
    std::string name, text, field;
  } cases[] = {
      {"cut.jsonl", first + "\n" + second.substr(0, second.size() / 2) + "\n", "line 2"},
      {"no_commit.jsonl",
       [&] {
         nlohmann::json j = nlohmann::json::parse(first);
         j.erase("git_commit");
         return j.dump() + "\n";
       }(),
       "line 1"},
      {"other_outcome.jsonl", changed.dump() + "\n", "line 1"},
  };
  for (const auto& c : cases) {
    const std::string path = vehsim::test::write_file(dir, c.name, c.text);
    const CommandRun r = vehsim_cmd("db merge " + s.shard2 + " " + path + " --db " + db);
    EXPECT_EQ(r.status, 2) << c.name;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(path + ": field '" + c.field + "'"), std::string::npos) << r.err;
    if (c.name == "other_outcome.jsonl") {  // the stored run came from the database, not this merge
      EXPECT_NE(r.err.find("is in " + db + " with another outcome"), std::string::npos) << r.err;
    }
    EXPECT_EQ(outcomes(db), before) << c.name << ": the good file's runs must not land either";
    const std::string fresh = (dir / ("new_" + c.name + ".sqlite")).string();
    EXPECT_EQ(vehsim_cmd("db merge " + path + " --db " + fresh).status, c.name == "other_outcome.jsonl" ? 0 : 2);
    if (c.name != "other_outcome.jsonl") {
      EXPECT_FALSE(fs::exists(fresh)) << "no database is left behind";
    }
  }
  const std::string not_ours = vehsim::test::write_file(dir, "not_ours.sqlite", "just text");
  EXPECT_EQ(vehsim_cmd("db merge " + s.shard1 + " --db " + not_ours).status, 2);
}

TEST(LapDb, AMergeIntoANewDatabaseThatFailsInItsTransactionLeavesNoFile) {
  const Sweep& s = raced();
  const fs::path dir = vehsim::test::scratch_dir("lap_db_new");
  std::string line;
  std::getline(std::istringstream(vehsim::test::read_file(s.shard1)), line);
  nlohmann::json other = nlohmann::json::parse(line);
  other["trajectory_hash"] = "0000000000000000";
  // Each file reads well alone; the second's run conflicts with the first's inside the merge.
  const std::string a = vehsim::test::write_file(dir, "a.jsonl", line + "\n");
  const std::string b = vehsim::test::write_file(dir, "b.jsonl", other.dump() + "\n");
  const std::string db = (dir / "new.sqlite").string();
  const CommandRun r = vehsim_cmd("db merge " + a + " " + b + " --db " + db);
  EXPECT_EQ(r.status, 2);
  // The conflict is between the two files: the error names the earlier line, not the database
  // being made (nor the temporary it is made in).
  EXPECT_NE(r.err.find("is at " + a + " line 1 with another outcome"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(".new-"), std::string::npos) << r.err;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().extension() == ".jsonl", true) << "left behind: " << e.path();
  ASSERT_EQ(vehsim_cmd("db merge " + a + " --db " + db).status, 0);
  EXPECT_EQ(query(db, "SELECT COUNT(*) FROM runs"), std::vector<std::string>{"1"});
}

TEST(LapDb, ADatabaseOfAnotherSchemaIsRefusedInOneLineWithoutSqlitesChatter) {
  const Sweep& s = raced();
  const fs::path dir = vehsim::test::scratch_dir("lap_db_schema");
  const std::string db = (dir / "other.sqlite").string();
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h,
                         "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT); "
                         "INSERT INTO meta VALUES ('schema_version', '99');",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(h);
  const CommandRun r = vehsim_cmd("db merge " + s.shard1 + " --db " + db);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("schema version '99'"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("another row"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(LapDb, OmplBenchmarkLogsAreReadByTheDebianOmplScript) {
  const char* tool = "/usr/bin/ompl_benchmark_statistics";
  if (!fs::exists(tool)) GTEST_SKIP() << tool << " is not installed (Debian package ompl-demos)";
  const Sweep& s = raced();
  const fs::path dir = vehsim::test::scratch_dir("lap_db_ompl");
  const std::string db = (dir / "db.sqlite").string(), logs = (dir / "logs").string(), odb = (dir / "ompl.db").string();
  ASSERT_EQ(vehsim_cmd("db merge " + s.whole + " --db " + db + " --ompl-logs " + logs).status, 0);
  ASSERT_TRUE(fs::exists(logs + "/whole.0.log"));
  const CommandRun r = vehsim::test::run_command(std::string(tool) + " -d " + odb + " " + logs + "/whole.0.log");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  // One experiment (the world), four planners (two racers by two option sets), two runs each.
  EXPECT_EQ(query(odb, "SELECT name FROM experiments"), std::vector<std::string>{vehsim::test::world_path("C")});
  EXPECT_EQ(query(odb, "SELECT count(*) FROM plannerConfigs"), std::vector<std::string>{"4"});
  const std::vector<std::string> theirs = query(
      odb,
      "SELECT p.name, r.seed, r.solved, r.race_time, r.collisions, r.refused FROM runs r JOIN plannerConfigs p ON "
      "p.id = r.plannerid ORDER BY p.name, r.seed");
  const std::vector<std::string> ours = query(
      db,
      "SELECT racer || ' planner_iterations_after_solution=' || json_extract(options, "
      "'$.planner_iterations_after_solution'), seed, finished, race_time_s, collisions, refused IS NOT NULL FROM runs "
      "ORDER BY 1, seed");
  ASSERT_EQ(theirs.size(), 8u);
  EXPECT_EQ(theirs, ours);
  EXPECT_EQ(query(odb, "SELECT count(*) FROM runs WHERE time > 0 AND solution_length > 0"),
            std::vector<std::string>{"8"});
}

TEST(LapDb, ReportDrawsLapTimesFinishRatePlanningAndTheRegressionView) {
  const Sweep& s = raced();
  const fs::path dir = vehsim::test::scratch_dir("lap_db_report");
  const std::string db = (dir / "db.sqlite").string();
  ASSERT_EQ(vehsim_cmd("db merge " + s.whole + " --db " + db).status, 0);
  // A second commit: the same races, one second slower.
  std::string older;
  std::istringstream in(vehsim::test::read_file(s.whole));
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    j["git_commit"] = "older";
    j["race_time_s"] = j["race_time_s"].get<double>() + 1.0;
    older += j.dump() + "\n";
  }
  ASSERT_EQ(vehsim_cmd("db merge " + vehsim::test::write_file(dir, "older.jsonl", older) + " --db " + db).status, 0);
  const std::string commit = query(db, "SELECT git_commit FROM runs WHERE git_commit != 'older' LIMIT 1").at(0);
  const fs::path out = dir / "report";
  const CommandRun r =
      vehsim_cmd("db report " + db + " --png-dir " + out.string() + " --commit " + commit + " --baseline older");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* png : {"laptimes.png", "finish_rate.png", "planning_time.png", "gap.png", "regression.png"})
    EXPECT_GT(fs::file_size(out / png), 1000u) << png;
  const std::string md = vehsim::test::read_file(out / "report.md");
  EXPECT_EQ(md, r.out);
  // Four rows (two racers by two option sets), each 2 runs, all finished, and each a second faster.
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), 4 + 6) << md;
  for (const char* racer :
       {"| drone planner_iterations_after_solution=500 |", "| car planner_iterations_after_solution=1000 |"})
    EXPECT_NE(md.find(racer), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | 2 | 2 | 0 | 0 |"), std::string::npos) << md;
  std::size_t faster = 0;
  for (std::size_t at = md.find("| -"); at != std::string::npos; at = md.find("| -", at + 1)) ++faster;
  EXPECT_EQ(faster, 4u) << md;
  const CommandRun bad = vehsim_cmd("db report " + db + " --png-dir " + (dir / "x").string() + " --baseline nope");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--baseline"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "x"));
}

}  // namespace

TEST(LapDb, TheLargestSeedIsStoredAsTheNumberItIsAndALargerOneIsRefused) {
  const Sweep& s = raced();
  const fs::path dir = vehsim::test::scratch_dir("lap_db_seed");
  std::string line;
  std::getline(std::istringstream(vehsim::test::read_file(s.shard1)), line);
  nlohmann::json j = nlohmann::json::parse(line);
  j["seed"] = 9223372036854775807ull;  // 2^63 - 1, the largest
  const std::string largest = vehsim::test::write_file(dir, "largest.jsonl", j.dump() + "\n");
  const std::string db = (dir / "db.sqlite").string();
  ASSERT_EQ(vehsim_cmd("db merge " + largest + " --db " + db).status, 0);
  EXPECT_EQ(query(db, "SELECT seed FROM runs"), std::vector<std::string>{"9223372036854775807"});
  EXPECT_EQ(query(db, "SELECT count(*) FROM runs WHERE seed > 0"), std::vector<std::string>{"1"});
  j["seed"] = 9223372036854775808ull;
  const std::string larger = vehsim::test::write_file(dir, "larger.jsonl", j.dump() + "\n");
  const CommandRun r = vehsim_cmd("db merge " + larger + " --db " + db);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(larger + ": field 'line 1': \"seed\" is above 9223372036854775807"), std::string::npos) << r.err;
}

/// A sweep of both racers over a circuit world of two laps (Norisring), merged into `db`.
std::string circuit_sweep_db(const fs::path& dir) {
  const std::string circuit = (fs::path(VEHSIM_TEST_WORLDS).parent_path() / "circuits" / "Norisring.json").string();
  const std::string spec = vehsim::test::write_file(
      dir, "spec.json", "{\"worlds\": [\"" + circuit + "\"], \"racers\": [\"drone\", \"car\"], \"seeds\": [1]}");
  const std::string out = (dir / "laps.jsonl").string(), db = (dir / "laps.sqlite").string();
  fs::remove(out), fs::remove(db);
  EXPECT_EQ(vehsim_cmd("sweep " + spec + " --out " + out + " --jobs 2").status, 0);
  EXPECT_EQ(vehsim_cmd("db merge " + out + " --db " + db).status, 0);
  return db;
}

TEST(LapDb, ACircuitSweepStoresEachRunsLapsAndBestLap) {
  const std::string db = circuit_sweep_db(vehsim::test::scratch_dir("lap_db_laps"));
  EXPECT_EQ(query(db, "SELECT racer, laps FROM runs ORDER BY racer"), (std::vector<std::string>{"car|2", "drone|2"}));
  // Two laps each, adding up to the race; the best lap is the least.
  EXPECT_EQ(query(db,
                  "SELECT count(*) FROM runs WHERE abs(race_time_s - (SELECT sum(time_s) FROM lap_times WHERE run_id = "
                  "runs.id)) < 1e-9 AND best_lap_s = (SELECT min(time_s) FROM lap_times WHERE run_id = runs.id)"),
            std::vector<std::string>{"2"});
  EXPECT_EQ(query(db, "SELECT count(*) FROM lap_times"), std::vector<std::string>{"4"});
}

TEST(LapDb, ADatabaseOfSchemaTwoGainsTheLapsFromItsResultsLines) {
  const fs::path dir = vehsim::test::scratch_dir("lap_db_v2");
  const std::string db = circuit_sweep_db(dir);
  {  // as schema 2 had it: no laps
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
    for (const char* sql :
         {"DROP TABLE lap_times", "ALTER TABLE runs DROP COLUMN laps", "ALTER TABLE runs DROP COLUMN best_lap_s",
          "UPDATE meta SET value = '2' WHERE key = 'schema_version'"})
      EXPECT_EQ(sqlite3_exec(h, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
    sqlite3_close(h);
  }
  const CommandRun r = vehsim_cmd("db merge " + (dir / "laps.jsonl").string() + " --db " + db);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(query(db, "SELECT value FROM meta WHERE key = 'schema_version'"), std::vector<std::string>{"3"});
  EXPECT_EQ(query(db, "SELECT count(*) FROM lap_times"), std::vector<std::string>{"4"});
  EXPECT_EQ(query(db, "SELECT count(*) FROM runs WHERE laps = 2 AND best_lap_s > 0"), std::vector<std::string>{"2"});
}

TEST(LapDb, ADatabaseOfSchemaOneGainsTheBoundColumnsFromItsResultsLines) {
  const Sweep& s = raced();
  const fs::path dir = vehsim::test::scratch_dir("lap_db_v1");
  const std::string db = (dir / "old.sqlite").string();
  ASSERT_EQ(vehsim_cmd("db merge " + s.shard1 + " --db " + db).status, 0);
  {  // as schema 1 had it: no bound columns (and none of schema 3's laps)
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
    for (const char* sql :
         {"ALTER TABLE runs DROP COLUMN lower_bound_s", "ALTER TABLE runs DROP COLUMN gap", "DROP TABLE lap_times",
          "ALTER TABLE runs DROP COLUMN laps", "ALTER TABLE runs DROP COLUMN best_lap_s",
          "UPDATE meta SET value = '1' WHERE key = 'schema_version'"})
      EXPECT_EQ(sqlite3_exec(h, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
    sqlite3_close(h);
  }
  const CommandRun r = vehsim_cmd("db merge " + s.shard2 + " --db " + db);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(query(db, "SELECT value FROM meta WHERE key = 'schema_version'"), std::vector<std::string>{"3"});
  EXPECT_EQ(query(db, "SELECT count(*) FROM runs WHERE gap IS NULL"), std::vector<std::string>{"0"});
  EXPECT_EQ(query(db, "SELECT count(*) FROM runs"), std::vector<std::string>{"8"});
}
