// `vehsim db merge` and `vehsim db report`: sweep results into a lap-time database, and the
// database into plots and a summary table.
#pragma once

#include <string>
#include <vector>

namespace vehsim {

struct DbMergeArgs {
  std::vector<std::string> results;  ///< results files of `vehsim sweep`
  std::string db;                    ///< the SQLite database, created when missing
  std::string ompl_logs;             ///< a directory for OMPL benchmark logs; empty: none
};

/// @throws InputError for a bad results line, database or directory (nothing is changed then).
int cmd_db_merge(const DbMergeArgs& args);

struct DbReportArgs {
  std::string db;
  std::string png_dir;   ///< the plots and report.md go here
  std::string commit;    ///< the commit reported; empty: the database's only or latest-merged one
  std::string baseline;  ///< a commit to compare with; empty: no comparison
};

/// @throws InputError for a database that is not a lap-time database or an unknown commit.
int cmd_db_report(const DbReportArgs& args);

}  // namespace vehsim
