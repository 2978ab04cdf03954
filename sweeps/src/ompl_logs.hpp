// OMPL benchmark logs of sweep results (the format ompl_benchmark_statistics and Planner Arena
// read), made while a merge reads the results and written before it commits.
#pragma once

#include "vehsim/sweeps/lap_db.hpp"

#include <string>
#include <utility>
#include <vector>

namespace vehsim {

/// Log files not yet written: (path, text).
using OmplLogs = std::vector<std::pair<std::string, std::string>>;

/// Refuses results files whose names would give their logs the same names.
/// @throws InputError(file, "ompl_logs", ...).
void check_ompl_log_names(const std::vector<std::string>& results_files);

/// Adds the logs of one results file's rows: one experiment per world, "<file stem>.<k>.log" in
/// `dir`, with k the world's place in the file. Experiment: the world; planners: the racer with
/// one option set each (the options as common properties); per run: time REAL (planning), solved
/// BOOLEAN (finished), race_time REAL, collisions INTEGER, solution_length REAL (path, m), seed
/// INTEGER, refused BOOLEAN.
void add_ompl_logs(OmplLogs& logs, const std::string& file, const std::vector<ResultRow>& rows, const std::string& dir);

/// Writes the logs into `dir` (made when missing), each whole; returns their paths. On an error
/// none is left. @throws InputError for `dir` or a log that cannot be written.
std::vector<std::string> write_ompl_logs(const OmplLogs& logs, const std::string& dir);

/// Removes the files (the logs of a merge that failed after them).
void remove_files(const std::vector<std::string>& paths);

}  // namespace vehsim
