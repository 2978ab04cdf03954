#include "db_command.hpp"

#include "flag_errors.hpp"
#include "vehsim/sweeps/lap_db.hpp"
#include "vehsim/sweeps/report.hpp"

#include <iostream>

namespace vehsim {

int cmd_db_merge(const DbMergeArgs& a) {
  return with_flag_names({{"database", "--db"}, {"ompl_logs", "--ompl-logs"}}, [&] {
    std::vector<ResultsFile> results;
    for (const std::string& path : a.results) results.push_back(read_results_file(path));  // all checked first
    // The logs first: a merge that fails after them takes them back, so nothing is left changed.
    const std::vector<std::string> logs =
        a.ompl_logs.empty() ? std::vector<std::string>{} : write_ompl_logs(results, a.ompl_logs);
    MergeStats s;
    try {
      s = merge_results(results, a.db);
    } catch (...) {
      remove_files(logs);
      throw;
    }
    std::cerr << "vehsim: " << a.db << ": " << s.added << " runs added, " << s.known << " already there (" << s.lines
              << " lines from " << a.results.size() << " files)\n";
    if (!a.ompl_logs.empty())
      std::cerr << "vehsim: " << logs.size() << " OMPL benchmark logs in " << a.ompl_logs << "\n";
    return 0;
  });
}

int cmd_db_report(const DbReportArgs& a) {
  const LapDbReport report = with_flag_names({{"commit", "--commit"}, {"baseline", "--baseline"}},
                                             [&] { return make_lap_db_report(a.db, a.commit, a.baseline); });
  with_flag_names({{"report directory", "--png-dir"}}, [&] { write_lap_db_report(report, a.png_dir); });
  std::cout << report.markdown;
  return 0;
}

}  // namespace vehsim
