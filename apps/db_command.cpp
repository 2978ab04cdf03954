#include "db_command.hpp"

#include "lap_db.hpp"

#include <iostream>

namespace vehsim {

int cmd_db_merge(const DbMergeArgs& a) {
  const MergeStats s = merge_results(a.results, a.db);
  std::cerr << "vehsim: " << a.db << ": " << s.added << " runs added, " << s.known << " already there (" << s.lines
            << " lines from " << a.results.size() << " files)\n";
  if (!a.ompl_logs.empty()) {
    const std::vector<std::string> logs = write_ompl_logs(a.results, a.ompl_logs);
    std::cerr << "vehsim: " << logs.size() << " OMPL benchmark logs in " << a.ompl_logs << "\n";
  }
  return 0;
}

}  // namespace vehsim
