// The lap-time database: sweep results (JSON Lines, one race per line) merged into SQLite, read
// back for reports, and written as OMPL benchmark logs for ompl_benchmark_statistics and Planner
// Arena.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vehsim {

/// The schema merge_results() creates (SQLite):
///   runs(id INTEGER PRIMARY KEY, git_commit TEXT, world TEXT, vehicle TEXT, racer TEXT,
///        seed INTEGER, options TEXT, finished INTEGER, refused TEXT, race_time_s REAL,
///        collisions INTEGER, planning_time_s REAL, path_length_m REAL, trajectory_hash TEXT,
///        vehsim_version TEXT, host TEXT, started_utc TEXT, sweep_run INTEGER, result TEXT,
///        lower_bound_s REAL, gap REAL)
///     one row per race, unique on (git_commit, world, racer, seed, options); `world` is the
///     results' world_file (a MovingAI query adds "#<scenario file>:<line>"), `options` the option values as a JSON
///     object with sorted keys ("{}" for none), `finished` 0 or 1, `refused` the racer's reason
///     (NULL when it raced), `result` the whole results line, `lower_bound_s` and `gap` the
///     race's bound and race time over it (NULL where it has none);
///   run_options(run_id INTEGER, name TEXT, value REAL): the same option values, one per row
///     (true/false as 1/0), for SQL over them;
///   meta(key TEXT PRIMARY KEY, value TEXT): "schema_version" = kLapDbSchemaVersion.
/// A database of schema 1 (no bound) is brought to 2 when it is opened: its runs gain the two
/// columns, filled from the results lines they keep.
constexpr int kLapDbSchemaVersion = 3;

/// One line of a results file, checked.
struct ResultRow {
  std::size_t line = 0;  ///< 1-based, in its file
  std::string text;      ///< the line as written
  std::uint64_t run = 0, seed = 0;
  std::string git_commit, world, vehicle, racer, options, refused, trajectory_hash, vehsim_version, host, started_utc;
  std::vector<std::pair<std::string, double>> option_values;  ///< sorted by name; flags as 1/0
  bool finished = false;
  std::optional<double> race_time_s, planning_time_s, path_length_m, lower_bound_s, gap;
  std::optional<long long> collisions;
  /// A circuit race's laps asked, each lap's time, and the best lap (none off a circuit).
  std::optional<long long> laps;
  std::vector<double> lap_times_s;
  std::optional<double> best_lap_s;
};

/// Longest line a results file may have: a race's line is a few hundred bytes (a racer's message
/// in it is cut to kMaxRacerMessageBytes), so a longer line is not a sweep result.
constexpr std::size_t kMaxResultLineBytes = 1 << 20;

/// One results line read and checked by the rules a merge applies.
/// @throws InputError(path, "line N", ...) for a line that is not a sweep result.
ResultRow parse_result_line(const std::string& text, std::size_t line, const std::string& path);

/// A racer with its option values, as reports and OMPL logs name it:
/// "drone planner_iterations=3000 collision_penalty=false" (`options`: the JSON object text).
std::string racer_label(const std::string& racer, const std::string& options);

struct MergeStats {
  std::size_t lines = 0;               ///< read from the files
  std::size_t added = 0;               ///< new rows
  std::size_t known = 0;               ///< already in the database with the same outcome
  std::vector<std::string> ompl_logs;  ///< the OMPL benchmark logs written
};

/// Merges results files (`vehsim sweep --out`) into the database at `db_path` (created with the
/// schema when missing), in one transaction: a race already there (same commit, world, racer,
/// seed and options) with the same outcome is left as it is, so merging a file again changes
/// nothing. The files are read a line at a time (each at most kMaxResultLineBytes), so a merge
/// holds one line of them, not the files.
///
/// With `ompl_logs_dir`, also writes OMPL benchmark logs there (the format
/// ompl_benchmark_statistics and Planner Arena read): one per results file and world,
/// "<file stem>.<k>.log" with k the world's place in the file.
/// @throws InputError for a bad line, a database that is not a lap-time database, a race whose
/// outcome (finished, time, collisions, trajectory hash) differs from the stored one or from
/// another line's, two results files of one name with logs, or a log directory that cannot be
/// made; the database is then as it was (a new one is removed) and no log is left.
MergeStats merge_results(const std::vector<std::string>& results_files, const std::string& db_path,
                         const std::string& ompl_logs_dir = {});

/// One race as the database holds it, for reports.
struct StoredRun {
  long long id = 0;  ///< in merge order
  std::string git_commit, world, racer, options;
  std::uint64_t seed = 0;
  bool finished = false, refused = false;
  double race_time_s = 0, planning_time_s = 0;
  long long collisions = 0;
  std::optional<double> gap;  ///< race time over the lower bound, where it has one
};

/// The results line the database keeps for the race of that id (its `result` column).
/// @throws InputError when `db_path` is not a lap-time database or holds no such race.
std::string stored_result_line(const std::string& db_path, long long id);

/// Every race in the database, ordered by commit, world, racer, options, seed.
/// @throws InputError when `db_path` is not a lap-time database.
std::vector<StoredRun> read_lap_db(const std::string& db_path);

}  // namespace vehsim
