#include "vehsim/sweeps/report.hpp"

#include "vehsim/sweeps/lap_db.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/output_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace vehsim {

namespace fs = std::filesystem;

namespace {

/// The races of one world group (a file, or a MovingAI query set: its map) and one racer with
/// one option set, at one commit.
struct Group {
  std::string world;  ///< the file; a query set's map
  std::string racer;  ///< the racer, with its options when it has any
  std::size_t worlds = 0, runs = 0, finished = 0, refused = 0;
  long long collisions = 0;
  std::vector<double> lap_s, planning_ms, gap;
};

using GroupKey = std::pair<std::string, std::string>;

std::string world_group(const std::string& world) { return world.substr(0, world.find('#')); }

std::map<GroupKey, Group> groups_at(const std::vector<StoredRun>& runs, const std::string& commit) {
  std::map<GroupKey, Group> out;
  std::map<GroupKey, std::set<std::string>> worlds;
  for (const StoredRun& r : runs) {
    if (r.git_commit != commit) continue;
    const GroupKey key{world_group(r.world), racer_label(r.racer, r.options)};
    Group& g = out[key];
    g.world = key.first;
    g.racer = key.second;
    worlds[key].insert(r.world);
    ++g.runs;
    g.refused += r.refused;
    g.collisions += r.collisions;
    if (r.finished) {
      ++g.finished;
      g.lap_s.push_back(r.race_time_s);
      if (r.gap) g.gap.push_back(*r.gap);
    }
    if (!r.refused) g.planning_ms.push_back(r.planning_time_s * 1e3);
  }
  for (auto& [key, g] : out) g.worlds = worlds[key].size();
  return out;
}

/// The commit asked for, or the last one merged; @throws InputError for one with no runs.
std::string pick_commit(const std::vector<StoredRun>& runs, const std::string& wanted, const std::string& db,
                        const char* field) {
  std::set<std::string> commits;
  for (const StoredRun& r : runs) commits.insert(r.git_commit);
  if (wanted.empty())
    return std::max_element(runs.begin(), runs.end(), [](auto& a, auto& b) { return a.id < b.id; })->git_commit;
  if (commits.count(wanted)) return wanted;
  std::string known;
  for (const std::string& c : commits) known += (known.empty() ? "" : ", ") + c;
  throw InputError(db, field, "no runs at commit '" + wanted + "'; the database has " + known);
}

std::string label(const Group& g) { return fs::path(g.world).stem().string(); }

/// The group's median lap time at the baseline (NaN without one), and the change against it in %.
double baseline_median_s(const std::map<GroupKey, Group>& base, const GroupKey& key) {
  const auto it = base.find(key);
  return it == base.end() ? NAN : quartiles(it->second.lap_s).median;
}
double change_pct(const Group& g, double baseline_s) { return 100 * (quartiles(g.lap_s).median / baseline_s - 1); }

/// One chart row per group, its values `values(key, group)`, the series by racer label.
template <class Values>
Chart chart_of(const std::map<GroupKey, Group>& groups, const std::string& title, const std::string& axis,
               Values&& values) {
  Chart c;
  c.title = title;
  c.axis = axis;
  std::map<std::string, int> series;
  for (const auto& [key, g] : groups)
    if (!series.count(g.racer)) series.emplace(g.racer, static_cast<int>(series.size()));
  c.series.resize(series.size());
  for (const auto& [name, k] : series) c.series[static_cast<std::size_t>(k)] = name;
  for (const auto& [key, g] : groups) {
    if (c.rows.size() == kMaxChartRows) break;
    c.rows.push_back({label(g), series[g.racer], values(key, g)});
  }
  if (groups.size() > kMaxChartRows)  // the table in report.md has them all
    c.title += " (FIRST " + std::to_string(kMaxChartRows) + " OF " + std::to_string(groups.size()) + " ROWS)";
  return c;
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string markdown(const std::map<GroupKey, Group>& groups, const std::map<GroupKey, Group>* base,
                     const std::string& commit, const std::string& baseline, const std::string& db) {
  std::ostringstream md;
  md << "# Lap times at commit " << commit << "\n\nFrom `" << db << "`";
  if (base) md << ", compared with commit " << baseline;
  md << ". Lap times over the finished races; a MovingAI query set is one row (its map).\n\n"
     << "| world | racer | worlds | runs | finished | refused | collisions | lap time median s | lap time quartiles s "
        "| planning median ms |"
     << (base ? " baseline median s | change |\n" : "\n") << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
     << (base ? "---:|---:|\n" : "\n");
  for (const auto& [key, g] : groups) {
    const Quartiles q = quartiles(g.lap_s), p = quartiles(g.planning_ms);
    md << "| " << g.world << " | " << g.racer << " | " << g.worlds << " | " << g.runs << " | " << g.finished << " | "
       << g.refused << " | " << g.collisions << " | " << fixed(q.median, 2) << " | " << fixed(q.q1, 2) << "–"
       << fixed(q.q3, 2) << " | " << fixed(p.median, 1) << " |";
    if (base) {
      const double b = baseline_median_s(*base, key);
      md << " " << fixed(b, 2) << " | " << (std::isfinite(b) ? fixed(change_pct(g, b), 1) + "%" : "–") << " |";
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace

LapDbReport make_lap_db_report(const std::string& db_path, const std::string& commit_wanted,
                               const std::string& baseline_wanted) {
  const std::vector<StoredRun> runs = read_lap_db(db_path);
  if (runs.empty()) throw InputError(db_path, "runs", "the database holds no runs");
  const std::string commit = pick_commit(runs, commit_wanted, db_path, "commit");
  const std::map<GroupKey, Group> groups = groups_at(runs, commit);
  std::map<GroupKey, Group> base;
  if (!baseline_wanted.empty()) base = groups_at(runs, pick_commit(runs, baseline_wanted, db_path, "baseline"));
  LapDbReport report;
  report.commit = commit;
  auto& charts = report.charts;
  charts.emplace_back("laptimes.png",
                      render_box_chart(chart_of(groups, "LAP TIMES AT " + commit, "LAP TIME S",
                                                [](const GroupKey&, const Group& g) { return g.lap_s; })));
  charts.emplace_back(
      "finish_rate.png",
      render_bar_chart(chart_of(groups, "FINISHED AT " + commit, "FINISHED %", [](const GroupKey&, const Group& g) {
        return std::vector<double>{100.0 * g.finished / g.runs};
      })));
  charts.emplace_back("planning_time.png",
                      render_box_chart(chart_of(groups, "PLANNING AT " + commit, "PLANNING MS",
                                                [](const GroupKey&, const Group& g) { return g.planning_ms; })));
  if (std::any_of(groups.begin(), groups.end(), [](const auto& kv) { return !kv.second.gap.empty(); }))
    charts.emplace_back("gap.png",
                        render_box_chart(chart_of(groups, "GAP TO THE LOWER BOUND AT " + commit, "RACE / BOUND",
                                                  [](const GroupKey&, const Group& g) { return g.gap; })));
  if (!baseline_wanted.empty()) {
    charts.emplace_back("regression.png", render_bar_chart(chart_of(
                                              groups, "MEDIAN LAP TIME, " + commit + " AGAINST " + baseline_wanted,
                                              "CHANGE %", [&](const GroupKey& key, const Group& g) {
                                                return std::vector<double>{change_pct(g, baseline_median_s(base, key))};
                                              })));
  }
  report.markdown = markdown(groups, baseline_wanted.empty() ? nullptr : &base, commit, baseline_wanted, db_path);
  return report;
}

void write_lap_db_report(const LapDbReport& report, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "report directory", "cannot create the directory");
  for (const auto& [name, img] : report.charts) write_png(img, (fs::path(dir) / name).string());
  AtomicFile out((fs::path(dir) / "report.md").string());
  out.write(report.markdown);
  out.commit();
}

}  // namespace vehsim
