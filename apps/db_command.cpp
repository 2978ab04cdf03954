#include "db_command.hpp"

#include "flag_errors.hpp"
#include "vehsim/sweeps/lap_db.hpp"
#include "vehsim/sweeps/report.hpp"

#include <iostream>

namespace vehsim {

int cmd_db_merge(const DbMergeArgs& a) {
  return with_flag_names({{"database", "--db"}, {"ompl_logs", "--ompl-logs"}}, [&] {
    const MergeStats s = merge_results(a.results, a.db, a.ompl_logs);
    std::cerr << "vehsim: " << a.db << ": " << s.added << " runs added, " << s.known << " already there (" << s.lines
              << " lines from " << a.results.size() << " files)\n";
    if (!a.ompl_logs.empty())
      std::cerr << "vehsim: " << s.ompl_logs.size() << " OMPL benchmark logs in " << a.ompl_logs << "\n";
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
