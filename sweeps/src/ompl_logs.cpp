#include "ompl_logs.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/output_file.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

namespace vehsim {

namespace fs = std::filesystem;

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

void check_ompl_log_names(const std::vector<std::string>& results_files) {
  std::set<std::string> stems;
  for (const std::string& f : results_files) {
    const std::string stem = fs::path(f).stem().string();
    if (!stems.insert(stem).second)
      throw InputError(f, "ompl_logs",
                       "another results file has the name " + stem + ": their logs would overwrite each other");
  }
}

void add_ompl_logs(OmplLogs& logs, const std::string& file, const std::vector<ResultRow>& rows,
                   const std::string& dir) {
  const std::string stem = fs::path(file).stem().string();
  Runs all;
  for (const ResultRow& r : rows) all.push_back(&r);
  const std::vector<Runs> worlds = group_in_order(all, [](const ResultRow& r) { return r.world; });
  for (std::size_t k = 0; k < worlds.size(); ++k)
    logs.emplace_back((fs::path(dir) / (stem + "." + std::to_string(k) + ".log")).string(),
                      experiment_log(file, worlds[k].front()->world, worlds[k]));
}

std::vector<std::string> write_ompl_logs(const OmplLogs& logs, const std::string& dir) {
  if (dir.empty()) return {};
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

}  // namespace vehsim
