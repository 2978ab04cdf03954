#include "vehsim/sweeps/lap_db.hpp"

#include "ompl_logs.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/input_file.hpp"
#include "vehsim/sim/racer.hpp"
#include "vehsim/worlds/track.hpp"
#include "vehsim/worlds/world.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <stdio.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

namespace vehsim {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// ---- Reading results lines ----

constexpr std::uint64_t kMaxCollisions = 1'000'000'000'000;  // far more than any race can count

std::string text_field(const json& j, const char* key, const std::string& path, const std::string& field,
                       bool required = true) {
  if (!j.contains(key)) {
    if (required) throw InputError(path, field, std::string("no \"") + key + "\"");
    return "";
  }
  if (!j[key].is_string()) throw InputError(path, field, std::string("\"") + key + "\" is not a string");
  return j[key].get<std::string>();
}

std::uint64_t whole_field(const json& j, const char* key, const std::string& path, const std::string& field) {
  if (!j.contains(key) || !j[key].is_number_unsigned())
    throw InputError(path, field, std::string("\"") + key + "\" is missing or not a whole number");
  return j[key].get<std::uint64_t>();
}

std::optional<double> number_field(const json& j, const char* key, const std::string& path, const std::string& field) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  if (!j[key].is_number()) throw InputError(path, field, std::string("\"") + key + "\" is not a number");
  return j[key].get<double>();
}

/// The laps of a circuit race's line: "laps" (1 to kMaxLaps), "lap_times_s" (at most that many
/// positive numbers) and "best_lap_s" (their least, or null), all three or none.
void read_laps(const json& j, const std::string& path, const std::string& field, ResultRow& r) {
  const bool any = j.contains("laps") || j.contains("lap_times_s") || j.contains("best_lap_s");
  if (!any) return;
  if (!j.contains("laps") || !j["laps"].is_number_unsigned() || j["laps"].get<std::uint64_t>() < 1 ||
      j["laps"].get<std::uint64_t>() > static_cast<std::uint64_t>(kMaxLaps))
    throw InputError(path, field, "\"laps\" is missing or not a whole number from 1 to " + std::to_string(kMaxLaps));
  r.laps = j["laps"].get<long long>();
  if (!j.contains("lap_times_s") || !j["lap_times_s"].is_array() ||
      j["lap_times_s"].size() > static_cast<std::size_t>(*r.laps))
    throw InputError(path, field, "\"lap_times_s\" is missing or not an array of at most \"laps\" numbers");
  for (const json& t : j["lap_times_s"]) {
    if (!t.is_number() || !(t.get<double>() > 0))
      throw InputError(path, field, "\"lap_times_s\" holds something not a positive number");
    r.lap_times_s.push_back(t.get<double>());
  }
  if (!r.lap_times_s.empty()) r.best_lap_s = *std::min_element(r.lap_times_s.begin(), r.lap_times_s.end());
  const json best = j.value("best_lap_s", json());
  if (r.best_lap_s ? !(best.is_number() && best.get<double>() == *r.best_lap_s) : !best.is_null())
    throw InputError(path, field, "\"best_lap_s\" is not the least of \"lap_times_s\" (null: no lap)");
}

ResultRow parse_row(const std::string& text, std::size_t line, const std::string& path) {
  const std::string field = "line " + std::to_string(line);
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(path, field, "not a JSON object (a cut-off line?)");
  ResultRow r;
  r.line = line;
  r.text = text;
  r.run = whole_field(j, "run", path, field);
  r.seed = whole_field(j, "seed", path, field);
  if (r.seed > kMaxSeed) throw InputError(path, field, "\"seed\" is above " + std::to_string(kMaxSeed));
  r.git_commit = text_field(j, "git_commit", path, field);
  r.world = text_field(j, "world_file", path, field);
  r.racer = text_field(j, "racer", path, field);
  r.vehicle = text_field(j, "vehicle", path, field);
  r.refused = text_field(j, "refused", path, field, false);
  r.trajectory_hash = text_field(j, "trajectory_hash", path, field, r.refused.empty());
  r.vehsim_version = text_field(j, "vehsim_version", path, field);
  r.host = text_field(j, "host", path, field);
  r.started_utc = text_field(j, "started_utc", path, field);
  if (!j.contains("finished") || !j["finished"].is_boolean())
    throw InputError(path, field, "\"finished\" is missing or not true/false");
  r.finished = j["finished"].get<bool>();
  if (!j.contains("options") || !j["options"].is_object())
    throw InputError(path, field, "\"options\" is missing or not an object");
  r.options = j["options"].dump();  // keys sorted: one text per option set
  for (auto it = j["options"].begin(); it != j["options"].end(); ++it) {
    if (!it->is_number() && !it->is_boolean())
      throw InputError(path, field, "option \"" + it.key() + "\" is not a number or true/false");
    r.option_values.emplace_back(it.key(), it->is_boolean() ? (it->get<bool>() ? 1.0 : 0.0) : it->get<double>());
  }
  r.race_time_s = number_field(j, "race_time_s", path, field);
  r.planning_time_s = number_field(j, "planning_time_s", path, field);
  r.path_length_m = number_field(j, "path_length_m", path, field);
  r.lower_bound_s = number_field(j, "lower_bound_s", path, field);
  r.gap = number_field(j, "gap", path, field);
  if (j.contains("collisions") && !j["collisions"].is_null()) {
    if (!j["collisions"].is_number_unsigned() || j["collisions"].get<std::uint64_t>() > kMaxCollisions)
      throw InputError(path, field, "\"collisions\" is not a whole number of at most 10^12");
    r.collisions = j["collisions"].get<long long>();
  }
  if (r.refused.empty() && (!r.race_time_s || !r.collisions))
    throw InputError(path, field, "a raced run without race_time_s or collisions");
  read_laps(j, path, field, r);
  return r;
}

// ---- SQLite ----

/// A database connection and the one transaction a merge makes.
class Db {
 public:
  /// `field` names the database in errors; `shown` is the path errors give (default: `path`; a new
  /// database is made beside its place and errors name the place).
  Db(const std::string& path, bool create, std::string field, const std::string& shown = {})
      : path_(shown.empty() ? path : shown), field_(std::move(field)) {
    const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw InputError(path_, field_, "cannot open: " + why);
    }
    sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  }
  ~Db() {
    if (in_transaction_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_close(db_);
  }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  void exec(const char* sql) {
    if (sqlite3_exec(db_, sql, nullptr, nullptr, nullptr) != SQLITE_OK)
      fail("cannot run " + std::string(sql).substr(0, 40));
  }
  void begin() {
    exec("BEGIN IMMEDIATE");
    in_transaction_ = true;
  }
  void commit() {
    exec("COMMIT");
    in_transaction_ = false;
  }
  /// A call into SQLite failed: `what`, then SQLite's own word for it.
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_, field_, what + ": " + (db_ ? sqlite3_errmsg(db_) : "out of memory"));
  }
  /// The database is not what it should be (SQLite itself did nothing wrong).
  [[noreturn]] void refuse(const std::string& what) const { throw InputError(path_, field_, what); }
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }

 private:
  static constexpr int kBusyTimeoutMs = 60'000;  // another merge into the same file may hold it
  std::string path_, field_;
  sqlite3* db_ = nullptr;
  bool in_transaction_ = false;
};

/// A prepared statement, reset for each use.
class Statement {
 public:
  Statement(Db& db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db.handle(), sql, -1, &st_, nullptr) != SQLITE_OK) db.fail("cannot prepare");
  }
  ~Statement() { sqlite3_finalize(st_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int k, const std::string& v) {
    sqlite3_bind_text(st_, k, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int k, long long v) {
    sqlite3_bind_int64(st_, k, v);
    return *this;
  }
  Statement& bind(int k, double v) {
    sqlite3_bind_double(st_, k, v);
    return *this;
  }
  template <class T>
  Statement& bind(int k, const std::optional<T>& v) {
    if (v) return bind(k, *v);
    sqlite3_bind_null(st_, k);
    return *this;
  }
  Statement& bind_text_or_null(int k, const std::string& v) {
    if (v.empty()) {
      sqlite3_bind_null(st_, k);
      return *this;
    }
    return bind(k, v);
  }
  /// Steps once: true while there is a row.
  bool step() {
    const int rc = sqlite3_step(st_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) db_.fail("cannot step");
    return false;
  }
  void reset() {
    sqlite3_reset(st_);
    sqlite3_clear_bindings(st_);
  }
  std::string text(int col) const {
    const auto* p = sqlite3_column_text(st_, col);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
  long long whole(int col) const { return sqlite3_column_int64(st_, col); }
  double number(int col) const { return sqlite3_column_double(st_, col); }
  bool is_null(int col) const { return sqlite3_column_type(st_, col) == SQLITE_NULL; }

 private:
  Db& db_;
  sqlite3_stmt* st_ = nullptr;
};

constexpr const char* kSchema = R"(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runs (
  id INTEGER PRIMARY KEY,
  git_commit TEXT NOT NULL, world TEXT NOT NULL, vehicle TEXT NOT NULL, racer TEXT NOT NULL,
  seed INTEGER NOT NULL, options TEXT NOT NULL,
  finished INTEGER NOT NULL, refused TEXT, race_time_s REAL, collisions INTEGER,
  planning_time_s REAL, path_length_m REAL, trajectory_hash TEXT,
  vehsim_version TEXT NOT NULL, host TEXT NOT NULL, started_utc TEXT NOT NULL, sweep_run INTEGER NOT NULL,
  result TEXT NOT NULL, lower_bound_s REAL, gap REAL, laps INTEGER, best_lap_s REAL,
  UNIQUE (git_commit, world, racer, seed, options));
CREATE TABLE IF NOT EXISTS run_options (
  run_id INTEGER NOT NULL REFERENCES runs(id), name TEXT NOT NULL, value REAL NOT NULL,
  PRIMARY KEY (run_id, name));
CREATE TABLE IF NOT EXISTS lap_times (
  run_id INTEGER NOT NULL REFERENCES runs(id), lap INTEGER NOT NULL, time_s REAL NOT NULL,
  PRIMARY KEY (run_id, lap));
)";

void set_schema_version(Db& db) {
  Statement(db, "UPDATE meta SET value = ? WHERE key = 'schema_version'")
      .bind(1, std::to_string(kLapDbSchemaVersion))
      .step();
}

/// Schema 2 had no laps: its runs gain laps and best_lap_s, and lap_times its laps, from the
/// results lines they keep (none for lines of races that were not on circuits).
void migrate_from_2(Db& db) {
  db.exec("ALTER TABLE runs ADD COLUMN laps INTEGER");
  db.exec("ALTER TABLE runs ADD COLUMN best_lap_s REAL");
  db.exec(
      "CREATE TABLE lap_times (run_id INTEGER NOT NULL REFERENCES runs(id), lap INTEGER NOT NULL, time_s REAL NOT "
      "NULL, PRIMARY KEY (run_id, lap))");
  db.exec("UPDATE runs SET laps = json_extract(result, '$.laps'), best_lap_s = json_extract(result, '$.best_lap_s')");
  db.exec(
      "INSERT INTO lap_times SELECT runs.id, lap.key + 1, lap.value FROM runs, json_each(runs.result, "
      "'$.lap_times_s') AS lap");
  set_schema_version(db);
}

/// Schema 1 had no bound: its runs gain lower_bound_s and gap, from the results lines they keep
/// (null for lines written before results carried them).
void migrate_from_1(Db& db) {
  db.exec("ALTER TABLE runs ADD COLUMN lower_bound_s REAL");
  db.exec("ALTER TABLE runs ADD COLUMN gap REAL");
  db.exec(
      "UPDATE runs SET lower_bound_s = json_extract(result, '$.lower_bound_s'), gap = json_extract(result, '$.gap')");
  migrate_from_2(db);
}

/// Creates the schema in an empty database (`create`; in the open transaction, so a merge that
/// started beside another into a new file sees the other's schema), or checks an existing one is
/// a lap-time database of this schema version.
void prepare_schema(Db& db, bool create) {
  Statement tables(db, "SELECT count(*) FROM sqlite_master");
  tables.step();
  if (create && tables.whole(0) == 0) {
    db.exec(kSchema);
    Statement(db, "INSERT INTO meta VALUES ('schema_version', ?)").bind(1, std::to_string(kLapDbSchemaVersion)).step();
    return;
  }
  Statement has_meta(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'");
  has_meta.step();
  if (has_meta.whole(0) == 0) db.refuse("not a vehsim lap-time database (no meta table)");
  Statement version(db, "SELECT value FROM meta WHERE key = 'schema_version'");
  if (!version.step()) db.refuse("not a vehsim lap-time database (no schema_version)");
  if (version.text(0) == "1") return migrate_from_1(db);
  if (version.text(0) == "2") return migrate_from_2(db);
  if (version.text(0) != std::to_string(kLapDbSchemaVersion))
    db.refuse("schema version '" + version.text(0) + "', this vehsim writes " + std::to_string(kLapDbSchemaVersion));
}

/// The outcome a stored race must share with a merged one: what the race did, not when or where.
bool same_outcome(const ResultRow& a, const ResultRow& b) {
  return a.finished == b.finished && a.race_time_s == b.race_time_s && a.collisions == b.collisions &&
         a.trajectory_hash == b.trajectory_hash;
}

std::string outcome(const ResultRow& r) {
  std::ostringstream s;
  s.precision(17);
  s << "finished " << r.finished << ", race_time_s ";
  if (r.race_time_s)
    s << *r.race_time_s;
  else
    s << "none";
  s << ", collisions " << (r.collisions ? std::to_string(*r.collisions) : "none") << ", trajectory_hash '"
    << r.trajectory_hash << "'";
  return s.str();
}

/// Where this merge took each row it added from: database id -> (file, line).
using MergedHere = std::unordered_map<long long, std::pair<const std::string*, std::size_t>>;

/// Adds one row (and its options), or checks the stored one has the same outcome; a conflict names
/// where the stored row came from (an earlier line of this merge, or the database).
bool merge_row(Db& db, Statement& insert, Statement& add_option, Statement& add_lap, Statement& stored,
               const ResultRow& r, const std::string& file, MergedHere& merged_here) {
  insert.reset();
  insert.bind(1, r.git_commit).bind(2, r.world).bind(3, r.vehicle).bind(4, r.racer);
  insert.bind(5, static_cast<long long>(r.seed)).bind(6, r.options).bind(7, static_cast<long long>(r.finished));
  insert.bind_text_or_null(8, r.refused).bind(9, r.race_time_s).bind(10, r.collisions);
  insert.bind(11, r.planning_time_s).bind(12, r.path_length_m).bind_text_or_null(13, r.trajectory_hash);
  insert.bind(14, r.vehsim_version).bind(15, r.host).bind(16, r.started_utc);
  insert.bind(17, static_cast<long long>(r.run)).bind(18, r.text).bind(19, r.lower_bound_s).bind(20, r.gap);
  insert.bind(21, r.laps).bind(22, r.best_lap_s);
  insert.step();
  if (sqlite3_changes(db.handle()) == 1) {
    const long long id = sqlite3_last_insert_rowid(db.handle());
    merged_here.emplace(id, std::pair{&file, r.line});
    for (const auto& [name, value] : r.option_values) {
      add_option.reset();
      add_option.bind(1, id).bind(2, name).bind(3, value).step();
    }
    for (std::size_t k = 0; k < r.lap_times_s.size(); ++k) {
      add_lap.reset();
      add_lap.bind(1, id).bind(2, static_cast<long long>(k + 1)).bind(3, r.lap_times_s[k]).step();
    }
    return true;
  }
  stored.reset();
  stored.bind(1, r.git_commit).bind(2, r.world).bind(3, r.racer).bind(4, static_cast<long long>(r.seed));
  stored.bind(5, r.options);
  if (!stored.step()) db.fail("a conflicting row vanished");
  ResultRow old;
  old.finished = stored.whole(0) != 0;
  if (!stored.is_null(1)) old.race_time_s = stored.number(1);
  if (!stored.is_null(2)) old.collisions = stored.whole(2);
  old.trajectory_hash = stored.text(3);
  if (same_outcome(old, r)) return false;
  const auto here = merged_here.find(stored.whole(4));
  const std::string where = here == merged_here.end()
                                ? "is in " + db.path()
                                : "is at " + *here->second.first + " line " + std::to_string(here->second.second);
  throw InputError(file, "line " + std::to_string(r.line),
                   "the same race at commit " + r.git_commit + " " + where + " with another outcome (" + outcome(old) +
                       " there, " + outcome(r) +
                       " here): a nondeterministic or uncommitted build, or another world under the same name");
}

}  // namespace

ResultRow parse_result_line(const std::string& text, std::size_t line, const std::string& path) {
  return parse_row(text, line, path);
}

namespace {

/// Calls `take(row)` for each line of the results file at `path` in order (blank lines skipped),
/// holding one line at a time.
template <class Take>
void for_each_result(const std::string& path, Take&& take) {
  LineReader in(path, kMaxResultLineBytes);
  for (std::string line; in.next(line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos) take(parse_row(line, in.line_number(), path));
}

}  // namespace

std::string racer_label(const std::string& racer, const std::string& options) {
  std::string label = racer;
  const json values = json::parse(options, nullptr, false);
  if (values.is_object())
    for (auto it = values.begin(); it != values.end(); ++it) label += " " + it.key() + "=" + it->dump();
  return label;
}

namespace {

/// The merge's one transaction on the database at `open_path` (errors name `db_path`). The OMPL
/// logs (when `logs_dir` is given) are written before the commit and removed if it fails.
MergeStats merge_into(const std::vector<std::string>& files, const std::string& open_path, const std::string& db_path,
                      const std::string& logs_dir) {
  MergeStats stats;
  Db db(open_path, true, "database", db_path);
  db.begin();
  prepare_schema(db, true);
  Statement insert(db,
                   "INSERT INTO runs (git_commit, world, vehicle, racer, seed, options, finished, refused, "
                   "race_time_s, collisions, planning_time_s, path_length_m, trajectory_hash, vehsim_version, host, "
                   "started_utc, sweep_run, result, lower_bound_s, gap, laps, best_lap_s) VALUES "
                   "(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?) "
                   "ON CONFLICT (git_commit, world, racer, seed, options) DO NOTHING");
  Statement add_option(db, "INSERT INTO run_options VALUES (?,?,?)");
  Statement add_lap(db, "INSERT INTO lap_times VALUES (?,?,?)");
  Statement stored(db,
                   "SELECT finished, race_time_s, collisions, trajectory_hash, id FROM runs WHERE git_commit = ? AND "
                   "world = ? AND racer = ? AND seed = ? AND options = ?");
  MergedHere merged_here;
  OmplLogs logs;
  for (const std::string& file : files) {
    std::vector<ResultRow> rows;  // for the logs, without their text
    for_each_result(file, [&](ResultRow r) {
      ++stats.lines;
      (merge_row(db, insert, add_option, add_lap, stored, r, file, merged_here) ? stats.added : stats.known) += 1;
      if (logs_dir.empty()) return;
      r.text = std::string();
      rows.push_back(std::move(r));
    });
    if (!logs_dir.empty()) add_ompl_logs(logs, file, rows, logs_dir);
  }
  stats.ompl_logs = write_ompl_logs(logs, logs_dir);
  try {
    db.commit();
  } catch (...) {
    remove_files(stats.ompl_logs);
    throw;
  }
  return stats;
}

void remove_database_files(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-journal", "-wal", "-shm"}) fs::remove(path + suffix, ec);
}

}  // namespace

MergeStats merge_results(const std::vector<std::string>& results_files, const std::string& db_path,
                         const std::string& ompl_logs_dir) {
  if (!ompl_logs_dir.empty()) check_ompl_log_names(results_files);
  std::error_code ec;
  if (fs::exists(db_path, ec)) return merge_into(results_files, db_path, db_path, ompl_logs_dir);
  // A new database is made whole beside its place and renamed into it, so that a failed merge, a
  // full disk or a kill leaves no database without its tables behind.
  const std::string fresh = db_path + ".new-" + std::to_string(::getpid());
  remove_database_files(fresh);
  MergeStats stats;
  try {
    stats = merge_into(results_files, fresh, db_path, ompl_logs_dir);
  } catch (...) {
    remove_database_files(fresh);
    throw;
  }
  if (::renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, db_path.c_str(), RENAME_NOREPLACE) != 0) {
    const int err = errno;
    remove_database_files(fresh);
    remove_files(stats.ompl_logs);
    // Another merge made the database meanwhile: merge into it as into any other.
    if (err == EEXIST) return merge_results(results_files, db_path, ompl_logs_dir);
    throw InputError(db_path, "database",
                     std::string("cannot move the new database into place: ") + std::strerror(err));
  }
  return stats;
}

// ---- Reading the database ----

std::string stored_result_line(const std::string& db_path, long long id) {
  std::error_code ec;
  if (!fs::is_regular_file(db_path, ec)) throw InputError(db_path, "database", "no such file");
  Db db(db_path, false, "database");
  prepare_schema(db, false);
  Statement q(db, "SELECT result FROM runs WHERE id = ?");
  q.bind(1, id);
  if (!q.step()) db.refuse("no race with id " + std::to_string(id));
  return q.text(0);
}

std::vector<StoredRun> read_lap_db(const std::string& db_path) {
  std::error_code ec;
  if (!fs::is_regular_file(db_path, ec)) throw InputError(db_path, "database", "no such file");
  Db db(db_path, false, "database");
  prepare_schema(db, false);
  Statement q(db,
              "SELECT id, git_commit, world, racer, options, seed, finished, refused IS NOT NULL, race_time_s, "
              "planning_time_s, collisions, gap FROM runs ORDER BY git_commit, world, racer, options, seed");
  std::vector<StoredRun> out;
  while (q.step())
    out.push_back({q.whole(0), q.text(1), q.text(2), q.text(3), q.text(4), static_cast<std::uint64_t>(q.whole(5)),
                   q.whole(6) != 0, q.whole(7) != 0, q.number(8), q.number(9), q.whole(10),
                   q.is_null(11) ? std::nullopt : std::optional<double>(q.number(11))});
  return out;
}

}  // namespace vehsim
