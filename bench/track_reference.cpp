// Reference laps on circuits: each line given (the TUM database's race line, say) and the track's
// centre line, timed by the quasi-steady-state (QSS) flying lap of the course car's limits as
// measured in Bullet (vehsim/planners/qss.hpp; the limits as vehsim_car_reference measures them).
// A line is x_m,y_m rows ('#' comments), closed like the track.
// Beside them, the car racer's own line timed the same way, and its flying lap (the second of
// two) raced in Bullet, with its ratio to the reference line's QSS lap.
//   vehsim_track_reference TRACK.csv [LINE.csv]   (prints a Markdown table of one row)
#include "car_limits.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/planners/closed_line.hpp"
#include "vehsim/planners/qss.hpp"
#include "vehsim/planners/trajectory.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/worlds/track.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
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

/// The QSS flying lap of a closed line under `limits`, and the line's length.
struct QssLap {
  double length_m = 0, lap_s = 0;
};
QssLap qss_lap(const Path2& raw, const QssLimits& limits) {
  const Path2 p = closed_resampled(raw);
  const std::vector<double> v =
      qss_speeds(p, circle_curvature(p, kCurvatureBase, true), limits, std::vector<bool>(p.size(), false), true);
  QssLap out;
  out.lap_s = qss_times(p, v, true).back();
  for (std::size_t k = 0; k < p.size(); ++k) out.length_m += (p[(k + 1) % p.size()] - p[k]).norm();
  return out;
}

/// The car racer's own line on the track (its body's line, as it plans it) and its flying lap
/// raced in Bullet: the second of two laps.
struct RacedLap {
  Path2 line;
  double flying_lap_s = 0;
  bool clean = false;
};
RacedLap raced_lap(const std::shared_ptr<const Track>& track) {
  const CarRacerParams p;
  RacedLap out;
  out.line = circuit_loop(*track, {}, p.vehicle.half_width_m() + p.circuit.margin_m, p.circuit.spacing_m);
  const RaceResult r = run_race(circuit_world(track, 2), *make_car_racer(p), {});
  out.clean = r.finished && r.collisions == 0 && r.lap_times_s.size() == 2;
  if (out.clean) out.flying_lap_s = r.lap_times_s[1];
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: vehsim_track_reference TRACK.csv [LINE.csv]\n");
    return 2;
  }
  try {
    const auto track = std::make_shared<const Track>(load_tum_track(argv[1]));
    const auto car = make_car_racer();
    const bench::Limits l = bench::measure_limits(car->vehicle(), CarParams{});
    const QssLimits limits{[&l](double v) { return l.drive_mps2.at(v); }, [&l](double v) { return l.brake_mps2.at(v); },
                           [&l](double v) { return l.lateral_mps2.at(v); }, l.top_mps};
    Path2 centre;
    for (const TrackPoint& p : track->points) centre.push_back(p.centre_m);
    const QssLap on_centre = qss_lap(centre, limits);
    const bool has_reference = argc > 2;
    const QssLap reference = has_reference ? qss_lap(read_line(argv[2]), limits) : QssLap{};
    const RacedLap own = raced_lap(track);
    const QssLap own_qss = qss_lap(own.line, limits);
    std::printf(
        "| track | length m | centre line QSS s | reference line QSS s | vehsim car line QSS s | vehsim car flying lap "
        "s | flying lap / reference QSS |\n|---|---:|---:|---:|---:|---:|---:|\n");
    char ref[32] = "-", ratio[32] = "-", flying[32] = "no clean lap";
    if (own.clean) std::snprintf(flying, sizeof flying, "%.2f", own.flying_lap_s);
    if (has_reference) std::snprintf(ref, sizeof ref, "%.2f", reference.lap_s);
    if (has_reference && own.clean) std::snprintf(ratio, sizeof ratio, "%.3f", own.flying_lap_s / reference.lap_s);
    std::printf("| %s | %.1f | %.2f | %s | %.2f | %s | %s |\n", track->name.c_str(), on_centre.length_m,
                on_centre.lap_s, ref, own_qss.lap_s, flying, ratio);
  } catch (const InputError& e) {
    std::fprintf(stderr, "vehsim_track_reference: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
