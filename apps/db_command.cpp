#include "db_command.hpp"

#include "lap_db.hpp"

#include <iostream>

namespace vehsim {

int cmd_db_merge(const DbMergeArgs& a) {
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
  if (!a.ompl_logs.empty()) std::cerr << "vehsim: " << logs.size() << " OMPL benchmark logs in " << a.ompl_logs << "\n";
  return 0;
}

}  // namespace vehsim
