#include "vehsim/sweeps/lap_db.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/output_file.hpp"
#include "vehsim/worlds/world.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <stdio.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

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

ResultRow parse_row(const std::string& text, std::size_t line, const std::string& path) {
  const std::string field = "line " + std::to_string(line);
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(path, field, "not a JSON object (a cut-off line?)");
  ResultRow r;
  r.line = line;
  r.text = text;
  r.run = whole_field(j, "run", path, field);
  r.seed = whole_field(j, "seed", path, field);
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
  if (j.contains("collisions") && !j["collisions"].is_null()) {
    if (!j["collisions"].is_number_unsigned() || j["collisions"].get<std::uint64_t>() > kMaxCollisions)
      throw InputError(path, field, "\"collisions\" is not a whole number of at most 10^12");
    r.collisions = j["collisions"].get<long long>();
  }
  if (r.refused.empty() && (!r.race_time_s || !r.collisions))
    throw InputError(path, field, "a raced run without race_time_s or collisions");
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
  result TEXT NOT NULL,
  UNIQUE (git_commit, world, racer, seed, options));
CREATE TABLE IF NOT EXISTS run_options (
  run_id INTEGER NOT NULL REFERENCES runs(id), name TEXT NOT NULL, value REAL NOT NULL,
  PRIMARY KEY (run_id, name));
)";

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

/// Adds one row (and its options), or checks the stored one has the same outcome.
bool merge_row(Db& db, Statement& insert, Statement& add_option, Statement& stored, const ResultRow& r,
               const std::string& file) {
  insert.reset();
  insert.bind(1, r.git_commit).bind(2, r.world).bind(3, r.vehicle).bind(4, r.racer);
  insert.bind(5, static_cast<long long>(r.seed)).bind(6, r.options).bind(7, static_cast<long long>(r.finished));
  insert.bind_text_or_null(8, r.refused).bind(9, r.race_time_s).bind(10, r.collisions);
  insert.bind(11, r.planning_time_s).bind(12, r.path_length_m).bind_text_or_null(13, r.trajectory_hash);
  insert.bind(14, r.vehsim_version).bind(15, r.host).bind(16, r.started_utc);
  insert.bind(17, static_cast<long long>(r.run)).bind(18, r.text);
  insert.step();
  if (sqlite3_changes(db.handle()) == 1) {
    const long long id = sqlite3_last_insert_rowid(db.handle());
    for (const auto& [name, value] : r.option_values) {
      add_option.reset();
      add_option.bind(1, id).bind(2, name).bind(3, value).step();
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
  if (!same_outcome(old, r))
    throw InputError(file, "line " + std::to_string(r.line),
                     "the same race at commit " + r.git_commit + " is in " + db.path() + " with another outcome (" +
                         outcome(old) + " there, " + outcome(r) +
                         " here): a nondeterministic or uncommitted build, or another world under the same name");
  return false;
}

}  // namespace

ResultRow parse_result_line(const std::string& text, std::size_t line, const std::string& path) {
  return parse_row(text, line, path);
}

ResultsFile read_results_file(const std::string& path) {
  std::istringstream in(read_input_file(path));
  ResultsFile file{path, {}};
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    file.rows.push_back(parse_row(line, n, path));
  }
  return file;
}

std::string racer_label(const std::string& racer, const std::string& options) {
  std::string label = racer;
  const json values = json::parse(options, nullptr, false);
  if (values.is_object())
    for (auto it = values.begin(); it != values.end(); ++it) label += " " + it.key() + "=" + it->dump();
  return label;
}

namespace {

/// The merge's one transaction on the database at `open_path` (errors name `db_path`).
MergeStats merge_into(const std::vector<ResultsFile>& results, const std::string& open_path,
                      const std::string& db_path) {
  MergeStats stats;
  {
    Db db(open_path, true, "database", db_path);
    db.begin();
    prepare_schema(db, true);
    Statement insert(db,
                     "INSERT INTO runs (git_commit, world, vehicle, racer, seed, options, finished, refused, "
                     "race_time_s, collisions, planning_time_s, path_length_m, trajectory_hash, vehsim_version, host, "
                     "started_utc, sweep_run, result) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?) "
                     "ON CONFLICT (git_commit, world, racer, seed, options) DO NOTHING");
    Statement add_option(db, "INSERT INTO run_options VALUES (?,?,?)");
    Statement stored(db,
                     "SELECT finished, race_time_s, collisions, trajectory_hash FROM runs WHERE git_commit = ? AND "
                     "world = ? AND racer = ? AND seed = ? AND options = ?");
    for (const ResultsFile& f : results)
      for (const ResultRow& r : f.rows) {
        ++stats.lines;
        (merge_row(db, insert, add_option, stored, r, f.path) ? stats.added : stats.known) += 1;
      }
    db.commit();
  }
  return stats;
}

void remove_database_files(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-journal", "-wal", "-shm"}) fs::remove(path + suffix, ec);
}

}  // namespace

MergeStats merge_results(const std::vector<ResultsFile>& results, const std::string& db_path) {
  std::error_code ec;
  if (fs::exists(db_path, ec)) return merge_into(results, db_path, db_path);
  // A new database is made whole beside its place and renamed into it, so that a failed merge, a
  // full disk or a kill leaves no database without its tables behind.
  const std::string fresh = db_path + ".new-" + std::to_string(::getpid());
  remove_database_files(fresh);
  MergeStats stats;
  try {
    stats = merge_into(results, fresh, db_path);
  } catch (...) {
    remove_database_files(fresh);
    throw;
  }
  if (::renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, db_path.c_str(), RENAME_NOREPLACE) != 0) {
    const int err = errno;
    remove_database_files(fresh);
    // Another merge made the database meanwhile: merge into it as into any other.
    if (err == EEXIST) return merge_results(results, db_path);
    throw InputError(db_path, "database",
                     std::string("cannot move the new database into place: ") + std::strerror(err));
  }
  return stats;
}

// ---- OMPL benchmark logs ----

namespace {

/// A token without spaces, as the log's one-token fields (experiment name, host) need.
std::string one_token(std::string s) {
  for (char& c : s)
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  return s.empty() ? "unnamed" : s;
}

std::string log_number(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "";
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, *v).ptr);
}

using Runs = std::vector<const ResultRow*>;

/// The runs grouped by `key_of(run)`, the groups in the order their first runs come.
template <class KeyOf>
std::vector<Runs> group_in_order(const Runs& runs, KeyOf&& key_of) {
  std::vector<Runs> groups;
  std::map<std::invoke_result_t<KeyOf, const ResultRow&>, std::size_t> index;
  for (const ResultRow* r : runs) {
    const auto [it, added] = index.emplace(key_of(*r), groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(r);
  }
  return groups;
}

/// One planner of a log: the runs of one racer with one option set.
void write_planner(std::ostream& out, const Runs& runs) {
  const ResultRow& first = *runs.front();
  out << racer_label(first.racer, first.options) << "\n" << first.option_values.size() << " common properties\n";
  for (const auto& [k, v] : first.option_values) out << k << " = " << log_number(v) << "\n";
  static const char* const kProperties[] = {"time REAL",          "solved BOOLEAN",       "race_time REAL",
                                            "collisions INTEGER", "solution_length REAL", "seed INTEGER",
                                            "refused BOOLEAN"};
  out << std::size(kProperties) << " properties for each run\n";
  for (const char* prop : kProperties) out << prop << "\n";
  out << runs.size() << " runs\n";
  for (const ResultRow* r : runs) {
    out << log_number(r->planning_time_s) << "; " << (r->finished ? 1 : 0) << "; " << log_number(r->race_time_s) << "; "
        << (r->collisions ? std::to_string(*r->collisions) : "") << "; " << log_number(r->path_length_m) << "; "
        << r->seed << "; " << (r->refused.empty() ? 0 : 1) << "; \n";
  }
  out << ".\n";
}

/// One experiment: the runs of one world in one results file.
std::string experiment_log(const std::string& file, const std::string& world, const Runs& runs) {
  const std::vector<Runs> planners = group_in_order(runs, [](const ResultRow& r) {
    return std::pair{r.racer, r.options};
  });
  double total_s = 0;
  for (const ResultRow* r : runs) total_s += r->planning_time_s.value_or(0);  // the measured work: planning
  std::ostringstream out;
  out << "vehsim version " << one_token(runs.front()->vehsim_version) << "\n";
  out << "Experiment " << one_token(world) << "\n";
  out << "Running on " << one_token(runs.front()->host) << "\n";
  out << "Starting at " << runs.front()->started_utc << "\n";
  out << "<<<|\nvehsim sweep results " << file << ", world " << world << ", commit " << runs.front()->git_commit
      << "\n|>>>\n";
  out << "0 is the random seed\n0 seconds per run\n0 MB per run\n";
  out << log_number(total_s) << " seconds spent to collect the data\n";
  out << planners.size() << " planners\n";
  for (const Runs& p : planners) write_planner(out, p);
  return out.str();
}

}  // namespace

std::vector<std::string> write_ompl_logs(const std::vector<ResultsFile>& results, const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> logs;  // file, text: all made before any is written
  std::set<std::string> stems;
  for (const ResultsFile& f : results) {
    const std::string stem = fs::path(f.path).stem().string();
    if (!stems.insert(stem).second)
      throw InputError(f.path, "ompl_logs",
                       "another results file has the name " + stem + ": their logs would overwrite each other");
    Runs rows;
    for (const ResultRow& r : f.rows) rows.push_back(&r);
    const std::vector<Runs> worlds = group_in_order(rows, [](const ResultRow& r) { return r.world; });
    for (std::size_t k = 0; k < worlds.size(); ++k)
      logs.emplace_back((fs::path(dir) / (stem + "." + std::to_string(k) + ".log")).string(),
                        experiment_log(f.path, worlds[k].front()->world, worlds[k]));
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "ompl_logs", "cannot create the directory");
  std::vector<std::string> written;
  try {
    for (const auto& [path, text] : logs) {
      AtomicFile out(path);
      out.write(text);
      out.commit();
      written.push_back(path);
    }
  } catch (...) {
    remove_files(written);
    throw;
  }
  return written;
}

void remove_files(const std::vector<std::string>& paths) {
  std::error_code ec;
  for (const std::string& p : paths) fs::remove(p, ec);
}

// ---- Reading the database ----

std::vector<StoredRun> read_lap_db(const std::string& db_path) {
  std::error_code ec;
  if (!fs::is_regular_file(db_path, ec)) throw InputError(db_path, "database", "no such file");
  Db db(db_path, false, "database");
  prepare_schema(db, false);
  Statement q(db,
              "SELECT id, git_commit, world, racer, options, seed, finished, refused IS NOT NULL, race_time_s, "
              "planning_time_s, collisions FROM runs ORDER BY git_commit, world, racer, options, seed");
  std::vector<StoredRun> out;
  while (q.step())
    out.push_back({q.whole(0), q.text(1), q.text(2), q.text(3), q.text(4), static_cast<std::uint64_t>(q.whole(5)),
                   q.whole(6) != 0, q.whole(7) != 0, q.number(8), q.number(9), q.whole(10)});
  return out;
}

}  // namespace vehsim
