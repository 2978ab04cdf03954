// Reports of the lap-time database: per world group and racer, lap-time and planning-time
// distributions, finish rates and, against a baseline commit, the change of the median lap time;
// as PNG charts and a Markdown table.
#pragma once

#include "vehsim/render/chart.hpp"

#include <string>
#include <utility>
#include <vector>

namespace vehsim {

struct LapDbReport {
  std::string commit;  ///< the commit reported
  std::string markdown;
  /// File name and picture: laptimes.png, finish_rate.png, planning_time.png, gap.png (race time
  /// over the lower bound, for runs that have one), and regression.png against a baseline.
  std::vector<std::pair<std::string, Image>> charts;
};

/// The report of `commit` (empty: the last one merged), compared with `baseline` (empty: none).
/// Everything is drawn in memory; nothing is written.
/// @throws InputError naming the database: field "runs" for an empty one, "commit" or "baseline"
///   for a commit with no runs, or what read_lap_db() throws.
LapDbReport make_lap_db_report(const std::string& db_path, const std::string& commit = {},
                               const std::string& baseline = {});

/// Writes the charts and report.md into `dir` (created). @throws InputError(dir, "report directory")
/// when it cannot be created.
void write_lap_db_report(const LapDbReport& report, const std::string& dir);

}  // namespace vehsim
