// Path quality at scale: the drone's planned path against a reference shortest path
// (reference_path.hpp), and its planning time, over the MovingAI maps and scenarios of a corpus.
//   vehsim_corpus_paths [--corpus DIR] [--per-map N] [--car-per-map N] [--seed S] [--out FILE.md]
// Scenario lines with an optimal octile length of 10-110 cells are sampled, N per map with a
// fixed seed; maps are scaled to 8 m cells and raced with a 4 m goal tolerance. Writes a Markdown
// table (and prints it): per map, path / reference (median, 95th percentile, worst) and the whole
// drone plan's time (median, 95th percentile, worst); then the car's whole races on the first
// --car-per-map of the same queries (finished, refused, collisions, race and plan times).
#include "reference_path.hpp"

#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/racer.hpp"
#include "vehsim/worlds/race_checks.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace vehsim;

namespace {

constexpr double kCellM = 8.0;
constexpr double kGoalToleranceM = 4.0;
constexpr double kMinOptimalCells = 10, kMaxOptimalCells = 110;
constexpr double kReferenceCellM = 1.0;  // the reference's raster
// Each drone plan is made this many times and timed by the fastest: the plans are the same bit
// for bit, and what a busy machine adds to a run is never negative.
constexpr int kPlanTimings = 3;

struct Query {
  GroundPoint start_m, goal_m;
  double optimal_cells;
};

/// Scenario lines of `scen` within the length range, N of them drawn with `seed`.
std::vector<Query> sample_queries(const fs::path& scen, std::size_t n, std::uint64_t seed) {
  std::vector<Query> all;
  for (const MovingAiScenario& q : load_movingai_scenarios(scen.string()))
    if (q.optimal_length_cells >= kMinOptimalCells && q.optimal_length_cells <= kMaxOptimalCells)
      all.push_back({q.start_m(kCellM), q.goal_m(kCellM), q.optimal_length_cells});
  std::mt19937_64 rng(seed);
  std::shuffle(all.begin(), all.end(), rng);
  if (all.size() > n) all.resize(n);
  return all;
}

/// The q-quantile of v (1 is the largest), NAN when empty.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::ceil(q * v.size())) - 1];
}

struct MapRow {
  std::string map;
  int queries = 0, refused = 0;
  std::vector<double> ratio, search_ms, plan_ms, reference_ms;
};

World query_world(const fs::path& map, const Query& q) {
  WorldOverrides o;
  o.movingai_cell_size_m = kCellM;
  o.start_m = q.start_m;
  o.goal_m = q.goal_m;
  o.goal_tolerance_m = kGoalToleranceM;
  return load_world(map.string(), o);
}

MapRow race_map(const fs::path& map, const std::vector<Query>& queries) {
  MapRow row;
  row.map = map.filename().string();
  const auto drone_racer = make_drone_racer();
  const Racer& drone = *drone_racer;
  for (const Query& q : queries) {
    ++row.queries;
    const World w = query_world(map, q);
    const double goal_r = goal_radius_in_plane_m(w, w.start_m.y() + drone.vehicle().ride_height_m());
    const auto t0 = std::chrono::steady_clock::now();
    const bench::ReferencePath ref =
        bench::reference_shortest_path(w, DroneParams{}.radius_m, q.start_m, q.goal_m, goal_r, kReferenceCellM);
    row.reference_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    RaceOptions opt;
    opt.seed = 1;
    try {
      std::unique_ptr<RacePlan> plan;
      for (int k = 0; k < kPlanTimings; ++k) {
        std::unique_ptr<RacePlan> again = make_race_plan(w, drone, opt);
        if (!plan || again->planning_time_s < plan->planning_time_s) plan = std::move(again);
      }
      row.plan_ms.push_back(plan->planning_time_s * 1e3);
      row.search_ms.push_back(static_cast<const DroneRacePlan&>(*plan).search_time_s * 1e3);
      if (!ref.found || ref.length_m <= 0) {  // left out of the ratios, and said
        std::cerr << row.map << ": no reference path for a query the drone planned\n";
        continue;
      }
      row.ratio.push_back(plan->path_length_m / ref.length_m);
    } catch (const InputError& e) {
      ++row.refused;
      std::cerr << row.map << ": refused: " << e.what() << "\n";
    }
  }
  return row;
}

struct CarRow {
  std::string map;
  int queries = 0, finished = 0, refused = 0, collisions = 0;
  std::vector<double> race_s, plan_ms;
};

/// The car's whole race (plan, verifying drives, Bullet) on each query: finished with its
/// collisions counted, or refused with its reason.
CarRow race_car(const fs::path& map, const std::vector<Query>& queries) {
  CarRow row;
  row.map = map.filename().string();
  const auto car_racer = make_car_racer();
  const Racer& car = *car_racer;
  for (const Query& q : queries) {
    ++row.queries;
    RaceOptions opt;
    opt.seed = 1;
    try {
      const RaceResult r = run_race(query_world(map, q), car, opt);
      row.finished += r.finished;
      row.collisions += r.collisions;
      row.plan_ms.push_back(r.planning_time_s * 1e3);
      if (r.finished) row.race_s.push_back(r.race_time_s);
    } catch (const InputError& e) {
      ++row.refused;
      std::cerr << row.map << ": car refused from (" << q.start_m.x() << ", " << q.start_m.y() << ") to ("
                << q.goal_m.x() << ", " << q.goal_m.y() << "): " << e.what() << "\n";
    }
  }
  return row;
}

std::string car_table(const std::vector<CarRow>& rows) {
  std::string out =
      "| map | queries | finished | refused | collisions | race s: median | plan ms: median | p95 | worst |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[300];
  for (const CarRow& r : rows) {
    std::snprintf(line, sizeof line, "| %s | %d | %d | %d | %d | %.2f | %.0f | %.0f | %.0f |\n", r.map.c_str(),
                  r.queries, r.finished, r.refused, r.collisions, quantile(r.race_s, 0.5), quantile(r.plan_ms, 0.5),
                  quantile(r.plan_ms, 0.95), quantile(r.plan_ms, 1.0));
    out += line;
  }
  return out;
}

std::string drone_table(const std::vector<MapRow>& rows) {
  std::string out =
      "| map | queries | refused | path / reference: median | p95 | worst | path search ms: median | p95 | worst | "
      "whole plan ms: median | p95 | worst | reference ms (median) |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[400];
  for (const MapRow& r : rows) {
    std::snprintf(
        line, sizeof line, "| %s | %d | %d | %.3f | %.3f | %.3f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f |\n",
        r.map.c_str(), r.queries, r.refused, quantile(r.ratio, 0.5), quantile(r.ratio, 0.95), quantile(r.ratio, 1.0),
        quantile(r.search_ms, 0.5), quantile(r.search_ms, 0.95), quantile(r.search_ms, 1.0), quantile(r.plan_ms, 0.5),
        quantile(r.plan_ms, 0.95), quantile(r.plan_ms, 1.0), quantile(r.reference_ms, 0.5));
    out += line;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path corpus = VEHSIM_CORPUS_DIR "/movingai";
  std::size_t per_map = 30, car_per_map = 0;
  std::uint64_t seed = 1;
  std::string out;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string a = argv[k], v = argv[k + 1];
    if (a == "--corpus")
      corpus = v;
    else if (a == "--per-map")
      per_map = std::stoul(v);
    else if (a == "--car-per-map")
      car_per_map = std::stoul(v);
    else if (a == "--seed")
      seed = std::stoull(v);
    else if (a == "--out")
      out = v;
    else {
      std::cerr << "usage: vehsim_corpus_paths [--corpus DIR] [--per-map N] [--car-per-map N] [--seed S] "
                   "[--out FILE.md]\n";
      return 2;
    }
  }
  std::vector<fs::path> maps;
  for (const auto& e : fs::directory_iterator(corpus))
    if (e.path().extension() == ".map") maps.push_back(e.path());
  std::sort(maps.begin(), maps.end());
  std::vector<MapRow> rows;
  std::vector<CarRow> car_rows;
  for (const fs::path& map : maps) {
    fs::path scen = map;
    scen += ".scen";
    if (!fs::exists(scen)) scen = map.parent_path() / (map.stem().string() + "-random-1.scen");
    if (!fs::exists(scen)) continue;
    std::cerr << "planning on " << map.filename().string() << "\n";
    std::vector<Query> queries = sample_queries(scen, per_map, seed);
    rows.push_back(race_map(map, queries));
    queries.resize(std::min(queries.size(), car_per_map));
    if (!queries.empty()) car_rows.push_back(race_car(map, queries));
  }
  std::string md = drone_table(rows);
  if (!car_rows.empty()) md += "\nCar, whole races:\n\n" + car_table(car_rows);
  std::cout << md;
  if (!out.empty()) std::ofstream(out) << md;
  return 0;
}
