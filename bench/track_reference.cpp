// Reference laps on circuits: each line given (the TUM database's race line, say) and the track's
// centre line, timed by the quasi-steady-state (QSS) flying lap of the course car's limits as
// measured in Bullet (vehsim/planners/qss.hpp; the limits as vehsim_car_reference measures them).
// A line is x_m,y_m rows ('#' comments), closed like the track.
//   vehsim_track_reference TRACK.csv [LINE.csv ...]   (prints a Markdown table)
#include "car_limits.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/planners/qss.hpp"
#include "vehsim/planners/trajectory.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/worlds/track.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using namespace vehsim;

constexpr double kLineSpacingM = 0.5;      // lines are resampled at this spacing
constexpr std::size_t kCurvatureBase = 4;  // curvature from the points 2 m either side

/// A closed line of x_m,y_m rows. @throws InputError naming the row.
Path2 read_line(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "file", "cannot open for reading");
  Path2 line;
  std::string text;
  for (int row = 1; std::getline(in, text); ++row) {
    if (text.empty() || text[0] == '#') continue;
    double x = 0, y = 0;
    char comma = 0;
    std::istringstream cells(text);
    if (!(cells >> x >> comma >> y) || comma != ',' || !std::isfinite(x) || !std::isfinite(y))
      throw InputError(path, "row " + std::to_string(row), "expected x_m,y_m");
    line.emplace_back(x, y);
  }
  if (line.size() < 4) throw InputError(path, "rows", "a closed line needs at least 4 points");
  return line;
}

/// The line closed and resampled every kLineSpacingM, its last point short of the first.
Path2 closed_resampled(Path2 line) {
  line.push_back(line.front());
  Path2 out = resample(line, kLineSpacingM);
  if (out.size() > 1 && (out.back() - out.front()).norm() < 1e-6) out.pop_back();
  return out;
}

void print_row(const std::string& track, const std::string& what, const Path2& raw, const QssLimits& limits) {
  const Path2 p = closed_resampled(raw);
  const std::vector<double> v =
      qss_speeds(p, circle_curvature(p, kCurvatureBase, true), limits, std::vector<bool>(p.size(), false), true);
  const std::vector<double> t = qss_times(p, v, true);
  double length = 0;
  for (std::size_t k = 0; k < p.size(); ++k) length += (p[(k + 1) % p.size()] - p[k]).norm();
  std::printf("| %s | %s | %.1f | %.2f | %.1f |\n", track.c_str(), what.c_str(), length, t.back(),
              3.6 * length / t.back());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: vehsim_track_reference TRACK.csv [LINE.csv ...]\n");
    return 2;
  }
  try {
    const Track track = load_tum_track(argv[1]);
    const auto car = make_car_racer();
    const bench::Limits l = bench::measure_limits(car->vehicle(), CarParams{});
    const QssLimits limits{[&l](double v) { return l.drive_mps2.at(v); }, [&l](double v) { return l.brake_mps2.at(v); },
                           [&l](double v) { return l.lateral_mps2.at(v); }, l.top_mps};
    std::printf("| track | line | length m | QSS flying lap s | mean km/h |\n|---|---|---:|---:|---:|\n");
    Path2 centre;
    for (const TrackPoint& p : track.points) centre.push_back(p.centre_m);
    print_row(track.name, "centre line", centre, limits);
    for (int k = 2; k < argc; ++k)
      print_row(track.name, std::filesystem::path(argv[k]).filename().string(), read_line(argv[k]), limits);
  } catch (const InputError& e) {
    std::fprintf(stderr, "vehsim_track_reference: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
