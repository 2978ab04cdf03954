// The car's own references on each course terrain, from the course car's limits measured in
// Bullet:
// - QSS on its line: the time a quasi-steady-state (QSS) lap of those limits needs along the
//   racing line our car racer chose (the classic method of racing-line studies: at each point the
//   speed the grip allows in the curve, full drive out of it, full braking into it, the two
//   sharing the grip as an ellipse);
// - achievable: the QSS lap along the minimum-time path of the same route, the path of a point
//   mass within those limits (the g-g-v envelope and the turning circle) kept from the walls by
//   the disc that covers the body at any heading (minimum_time_drive, from the QSS lap on the
//   route's search path faired clear of that disc), its head replaced by a Dubins curve from the
//   start pose at full lock (the point mass may leave in any direction, the car may not). The
//   QSS lap is exact for a point mass on a fixed path, so the column is a time of the envelope
//   along a path the car can follow from its start; the path is also driven in Bullet with
//   the car racer's speed profile and tracker, at falling speed scales, slowed where a drive
//   touched a wall, as the racer drives its own lines (car_racer_line_plan).
//
// Measured on a flat world without walls, from the release:
// - drive acceleration by speed: a full-throttle run, the drop included;
// - braking deceleration by speed: the footbrake from kBrakeFromMps, at the firmest level that
//   keeps the car upright and straight (a full footbrake at speed pitches the course car over);
// - lateral acceleration by speed: skidpads, circles of fixed radii driven by the racer's own
//   tracking controller at a slowly rising speed until the car leaves the circle; the centripetal
//   acceleration v^2 / r of the circle it held, downforce and the turning circle included.
// Both QSS times assume the car holds the path exactly and moves between the limits at once:
// estimates of the least time of this car, not bounds (the skidpads' steady state understates
// the grip it holds in short bends, and another route may be faster).
//   vehsim_car_reference [PNG_DIR]   (prints Markdown tables; with PNG_DIR, also a top view of each
//                                     terrain's achievable path, coloured by its QSS speed, over the
//                                     racer's line, as PNG_DIR/terrainX_car_reference.png)
#include "car_limits.hpp"

#include "vehsim/controllers/car.hpp"
#include "vehsim/planners/min_time_drive.hpp"
#include "vehsim/planners/qss.hpp"
#include "vehsim/planners/trajectory.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/render/snapshot.hpp"
#include "vehsim/sim/racer.hpp"
#include "vehsim/sim/simulation.hpp"
#include "vehsim/worlds/clearance.hpp"
#include "vehsim/worlds/race_checks.hpp"
#include "vehsim/worlds/world.hpp"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using namespace vehsim;
using bench::BySpeed;
using bench::kBinMps;
using bench::Limits;
using bench::measure_limits;
using bench::print_limits;

constexpr double kLineSpacingM = 0.5;       // the racing line is resampled at this spacing
constexpr double kCurvatureBaseM = 2.0;     // curvature from points this far either side
constexpr double kReferenceStepS = 0.0125;  // the minimum-time drive's steps: 0.8 m at top speed
constexpr double kGuessStepS = 0.02;        // the QSS lap as the first guess, at this step
constexpr int kGuessCoarseFairings = 300;   // the guess's line is faired this often, coarse
// Rounds of the minimum-time drive: D's path keeps gaining well past 30 rounds; the others settle sooner.
constexpr int kReferenceRounds = 60;
// The car's head onto the minimum-time path joins it this far along, at most and at least: far
// enough for the loop at full lock that turns round a car released facing away from the goal (D).
constexpr double kHeadToM = 80.0;
constexpr double kHeadFromM = 0.5;
constexpr double kPosePeriodS = 2.0;      // the pictures draw the car's outline this often
constexpr double kLeastTabledMps2 = 0.1;  // an envelope's limit where a table has nothing (no bin)

/// The measured limits as the QSS profile takes them.
QssLimits qss_limits(const Limits& l) {
  return {[&l](double v) { return l.drive_mps2.at(v); }, [&l](double v) { return l.brake_mps2.at(v); },
          [&l](double v) { return l.lateral_mps2.at(v); }, l.top_mps};
}

/// Curvature at each point of `p` from the circle through it and the points kCurvatureBaseM
/// either side.
std::vector<double> circle_curvature(const std::vector<GroundPoint>& p) {
  return vehsim::circle_curvature(p, static_cast<std::size_t>(kCurvatureBaseM / kLineSpacingM), false);
}

/// QSS speeds along the body centre's line, from rest (after the release) to its end; the car
/// stops where the reference changes direction.
std::vector<double> qss_speeds(const Limits& l, const std::vector<GroundPoint>& p, const std::vector<bool>& cusp) {
  return vehsim::qss_speeds(p, circle_curvature(p), qss_limits(l), cusp, false);
}

/// The time of each point along the line at the speeds v, from 0.
std::vector<double> times_along(const std::vector<GroundPoint>& p, const std::vector<double>& v) {
  return qss_times(p, v, false);
}

/// QSS time along the body centre's line, the release included.
double qss_time_s(const Limits& l, const std::vector<GroundPoint>& p, const std::vector<bool>& cusp) {
  return l.release_s + times_along(p, qss_speeds(l, p, cusp)).back();
}

/// The QSS lap of the line as a motion at kGuessStepS: positions at equal times along it.
PointMassMotion qss_motion(const Limits& l, const std::vector<GroundPoint>& p, const std::vector<bool>& cusp) {
  const std::vector<double> t = times_along(p, qss_speeds(l, p, cusp));
  PointMassMotion m;
  m.step_s = kGuessStepS;
  m.p_m = {p.front()};
  m.v_mps = {GroundPoint(0, 0)};
  std::size_t i = 1;
  for (double tj = kGuessStepS; i < p.size(); tj += kGuessStepS) {
    while (i + 1 < p.size() && t[i] < tj) ++i;
    const double u = std::clamp((tj - t[i - 1]) / std::max(t[i] - t[i - 1], 1e-12), 0.0, 1.0);
    // The last step, past the line's end, goes on at the last velocity.
    const GroundPoint q = tj > t.back() && m.v_mps.size() > 1 ? GroundPoint(m.p_m.back() + kGuessStepS * m.v_mps.back())
                                                              : GroundPoint(p[i - 1] + u * (p[i] - p[i - 1]));
    m.v_mps.push_back((q - m.p_m.back()) / kGuessStepS);
    m.a_mps2.push_back((m.v_mps.back() - m.v_mps[m.v_mps.size() - 2]) / kGuessStepS);
    m.p_m.push_back(q);
    if (tj >= t.back()) break;
  }
  return m;
}

/// The plan's reference as body-centre points every kLineSpacingM, with its cusps, up to where
/// the centre enters the goal disc.
void centre_line(const CarRacePlan& plan, const CarParams& car, const World& w, std::vector<GroundPoint>& pts,
                 std::vector<bool>& cusp) {
  const double goal_r = goal_radius_in_plane_m(w, w.goal_m.y());
  for (std::size_t k = 0; k < plan.reference.size(); ++k) {
    const CarReference& r = plan.reference[k];
    const GroundPoint c(r.pose.x_m + car.shape().rear_axle_to_centre_m * std::cos(r.pose.heading_rad),
                        r.pose.z_m + car.shape().rear_axle_to_centre_m * std::sin(r.pose.heading_rad));
    const bool turn = k > 0 && plan.reference[k - 1].direction != r.direction;
    if (pts.empty()) {
      pts.push_back(c);
      cusp.push_back(false);
    } else {
      const GroundPoint a = pts.back();
      const int steps = std::max(1, static_cast<int>(std::ceil((c - a).norm() / kLineSpacingM)));
      for (int s = 1; s <= steps; ++s) {
        pts.push_back(a + (c - a) * (static_cast<double>(s) / steps));
        cusp.push_back(turn && s == steps);
      }
    }
    if ((c - w.goal_ground()).norm() <= goal_r) return;
  }
}

/// The first guess's line. Where the route has no cusps: the route's search path as the body
/// centre's, every kLineSpacingM, faired clear of the disc that covers the body where the fairing
/// succeeds (coarse to fine, as the car racer fairs its body-centre lines; not on A). Else the
/// racer's line `pts`, with its `cusp`s, as it is.
/// - The search path is the route itself, whichever of its smoothed lines the racer chose (a
///   first round from the racer's own line can cut a wall).
/// - The car's lines keep its footprint clear, whose centre comes nearer a wall than the disc's
///   radius where the car runs along it; a drive from a guess inside the disc can cut a wall in
///   its first round.
void guess_line(const CarRacePlan& plan, const World& w, const CarParams& car, std::vector<GroundPoint>& pts,
                std::vector<bool>& cusp) {
  if (std::find(cusp.begin(), cusp.end(), true) != cusp.end() || plan.path.size() < 2) return;
  pts = shifted_along_tangent(resample(plan.path, kLineSpacingM), car.shape().rear_axle_to_centre_m);
  cusp.assign(pts.size(), false);
  const WallClearance walls(w, car.shape().cover_radius_m());
  RacingLineParams lp;
  lp.spacing_m = kLineSpacingM;
  lp.clearance_m = walls.radius_m();
  lp.coarse_iterations = kGuessCoarseFairings;
  Path2 faired = smooth_racing_line(pts, walls, walls, lp);
  if (faired.size() < 2) return;
  pts = std::move(faired);
  cusp.assign(pts.size(), false);
}

/// The measured limits as a grip envelope for the body centre: the tables at their bins'
/// centres, the top speed reached, and the turning circle of the body centre at full lock.
GripEnvelope envelope_of(const Limits& l, const CarParams& car) {
  GripEnvelope g;
  for (double v = 0.5 * kBinMps; v <= l.top_mps; v += kBinMps) {
    g.speed_mps.push_back(v);
    g.drive_mps2.push_back(std::max(l.drive_mps2.at(v), kLeastTabledMps2));
    g.brake_mps2.push_back(std::max(l.brake_mps2.at(v), kLeastTabledMps2));
    g.lateral_mps2.push_back(std::max(l.lateral_mps2.at(v), kLeastTabledMps2));
  }
  g.max_speed_mps = l.top_mps;
  g.min_turn_radius_m = std::hypot(car.min_turn_radius_m(), car.shape().rear_axle_to_centre_m);
  return g;
}

/// The minimum-time drive of the car's envelope along the route of its racing line (the QSS lap
/// of guess_line is the first guess): a point mass kept from the walls by
/// the disc that covers the body at any heading (half its diagonal), from rest after the release.
MinTimeDrive minimum_time_reference(const World& w, const Limits& l, const std::vector<GroundPoint>& p,
                                    const std::vector<bool>& cusp, const GripEnvelope& grip, const CarParams& car) {
  const WallClearance walls(w, car.shape().cover_radius_m());
  const GoalDisc goal{w.goal_ground(), goal_radius_in_plane_m(w, w.goal_m.y())};
  MinTimeDriveParams prm;
  prm.max_step_s = kReferenceStepS;
  prm.rounds = kReferenceRounds;
  return minimum_time_drive(qss_motion(l, p, cusp), walls, goal, grip, prm);
}

/// Forward curves of the body centre's turning circle at full lock (Dubins, OMPL's state space)
/// from the start pose: made once, tried onto many points of a path.
struct DubinsFromStart {
  DubinsFromStart(const GroundPoint& start, double heading_rad, double radius_m)
      : radius_m(radius_m), space(std::make_shared<ompl::base::DubinsStateSpace>(radius_m)), from(space) {
    from->setXY(start.x(), start.y());
    from->setYaw(heading_rad);
  }
  double radius_m;
  std::shared_ptr<ompl::base::DubinsStateSpace> space;
  ompl::base::ScopedState<ompl::base::DubinsStateSpace> from;
};

/// The Dubins curve from the start onto the path's point j (with its tangent there), then the
/// path from j, every kLineSpacingM; empty unless `walls` (the covering disc) clears the curve.
std::vector<GroundPoint> dubins_onto(const DubinsFromStart& start, const std::vector<GroundPoint>& path, std::size_t j,
                                     const WallClearance& walls) {
  namespace ob = ompl::base;
  ob::ScopedState<ob::DubinsStateSpace> to(start.space), at(start.space);
  const GroundPoint tangent = path[j + 1] - path[j - 1];
  to->setXY(path[j].x(), path[j].y());
  to->setYaw(std::atan2(tangent.y(), tangent.x()));
  // The curve is solved once and sampled along (interpolate() alone would solve it per sample).
  ob::DubinsStateSpace::DubinsPath curve = start.space->dubins(start.from.get(), to.get());
  bool solve = false;
  const double length_m = curve.length() * start.radius_m;
  const int steps = std::max(1, static_cast<int>(std::ceil(length_m / kLineSpacingM)));
  std::vector<GroundPoint> headed;
  for (int k = 0; k < steps; ++k) {
    start.space->interpolate(start.from.get(), to.get(), static_cast<double>(k) / steps, solve, curve, at.get());
    headed.emplace_back(at->getX(), at->getY());
    if (k > 0 && !walls.segment_free(headed[headed.size() - 2], headed.back())) return {};
  }
  if (!walls.segment_free(headed.back(), path[j])) return {};
  headed.insert(headed.end(), path.begin() + static_cast<std::ptrdiff_t>(j), path.end());
  return resample(headed, kLineSpacingM);
}

/// The minimum-time path from the start pose the car can drive: the point mass may leave its
/// start in any direction (its first steps' accelerations lie along their velocities, so the
/// turning circle does not hold them), and the car cannot turn on the spot. The path's head is
/// replaced by the shortest forward curve of the body centre's turning circle at full lock
/// (Dubins) from the start, facing `heading_rad`, onto the path at one of its points kHeadFromM
/// to kHeadToM along, the covering disc clear of the walls all the way: of those, the one with
/// the least QSS time. The path as it is if none is clear.
std::vector<GroundPoint> with_drivable_head(const std::vector<GroundPoint>& path, double heading_rad, const Limits& l,
                                            const GripEnvelope& grip, const WallClearance& walls) {
  const DubinsFromStart start(path.front(), heading_rad, grip.min_turn_radius_m);
  std::vector<GroundPoint> best = path;
  double best_s = INFINITY, along_m = 0;
  for (std::size_t j = 1; j + 1 < path.size() && along_m <= kHeadToM; ++j) {
    along_m += (path[j] - path[j - 1]).norm();
    if (along_m < kHeadFromM) continue;
    std::vector<GroundPoint> headed = dubins_onto(start, path, j, walls);
    if (headed.size() < 2) continue;
    const double t = qss_time_s(l, headed, std::vector<bool>(headed.size(), false));
    if (t < best_s) {
      best_s = t;
      best = std::move(headed);
    }
  }
  return best;
}

/// The tightest turn along `p` against the body centre's turning circle: the largest curvature
/// times its radius (above 1, no car of this lock follows it).
double tightest_turn(const std::vector<GroundPoint>& p, const GripEnvelope& grip) {
  double worst = 0;
  for (double k : circle_curvature(p)) worst = std::max(worst, k * grip.min_turn_radius_m);
  return worst;
}

/// The car racer's default tuning for the car `params`.
CarRacerParams racer_params(const CarParams& params) {
  CarRacerParams p;
  p.vehicle = params;
  return p;
}

/// The body-centre path driven in Bullet as the car racer drives its own lines
/// (car_racer_line_plan: its speed profile and tracker, falling speed scales, each drive that
/// touched a wall slowed where it touched); NAN (and scale 0) if no drive was clean.
double drive_path(const World& w, const std::vector<GroundPoint>& centre, const Racer& car, const CarParams& params,
                  double& scale) {
  const Path2 rear = shifted_along_tangent(centre, -params.shape().rear_axle_to_centre_m);
  const CarRacePlan plan = car_racer_line_plan(w, rear, RaceOptions{}, racer_params(params));
  scale = 0;
  if (!plan.verified) return NAN;
  const RaceResult r = race_plan(w, car, plan, RaceOptions{});
  if (!r.finished || r.collisions > 0) return NAN;
  scale = plan.speed_scale;
  return r.race_time_s;
}

/// A top view of the achievable path, coloured by its QSS speeds, with the car's outline every
/// 2 s of its QSS lap, over the racer's body-centre line (the planned path of the picture).
void write_reference_png(const World& w, const char* letter, const std::vector<GroundPoint>& racer_line,
                         const Limits& l, const std::vector<GroundPoint>& path, const std::string& dir) {
  SnapshotScene scene;
  scene.world = &w;
  scene.vehicle = VehicleKind::kCar;
  scene.title = std::string("terrain ") + letter + ": achievable path by QSS speed, racing line in blue";
  scene.planned_path = racer_line;
  scene.pose_every_s = kPosePeriodS;
  const std::vector<double> v = qss_speeds(l, path, std::vector<bool>(path.size(), false));
  const std::vector<double> t = times_along(path, v);
  for (std::size_t k = 0; k < path.size(); ++k) {
    const GroundPoint d = path[std::min(k + 1, path.size() - 1)] - path[k > 0 && k + 1 == path.size() ? k - 1 : k];
    scene.driven.push_back({l.release_s + t[k], path[k], v[k], std::atan2(d.y(), d.x())});
  }
  write_png(render_snapshot(scene, SnapshotOptions{}), dir + "/terrain" + letter + "_car_reference.png");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string png_dir = argc > 1 ? argv[1] : "";
  if (argc > 2 || (!png_dir.empty() && !std::filesystem::is_directory(png_dir))) {
    std::fprintf(stderr, "vehsim_car_reference: %s\nusage: vehsim_car_reference [PNG_DIR]\n",
                 argc > 2 ? "one argument at most" : (png_dir + ": not a directory").c_str());
    return 2;
  }
  const CarParams params;
  const auto car = make_car_racer(racer_params(params));
  const Limits l = measure_limits(car->vehicle(), params);
  print_limits(l);
  std::printf(
      "\n## The car's references: QSS laps along its racing line and along the minimum-time path\n\n| terrain | race "
      "s | QSS on its line s | race / QSS | achievable s (QSS on the minimum-time path, headed from the start) | race "
      "/ achievable | "
      "tightest turn / lock | the path driven s (at speed scale) | minimum-time drive s | rounds | "
      "worst envelope use | drive ms |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  const GripEnvelope grip = envelope_of(l, params);
  for (const char* letter : {"A", "B", "C", "D", "E"}) {
    const World w = load_world(std::string(VEHSIM_WORLDS_DIR) + "/terrain" + letter + ".json");
    const std::unique_ptr<RacePlan> plan = make_race_plan(w, *car, RaceOptions{});
    const auto& cp = static_cast<const CarRacePlan&>(*plan);
    const RaceResult race = race_plan(w, *car, *plan, RaceOptions{});
    std::vector<GroundPoint> pts;
    std::vector<bool> cusp;
    centre_line(cp, params, w, pts, cusp);
    const double qss = qss_time_s(l, pts, cusp);
    std::vector<GroundPoint> guess = pts;
    std::vector<bool> guess_cusp = cusp;
    guess_line(cp, w, params, guess, guess_cusp);
    const auto t0 = std::chrono::steady_clock::now();
    const MinTimeDrive best = minimum_time_reference(w, l, guess, guess_cusp, grip, params);
    const double drive_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    // The minimum-time drive's path, timed exactly at the envelope's limits.
    const std::vector<GroundPoint> path =
        with_drivable_head(resample(best.motion.p_m, kLineSpacingM), cp.reference.front().pose.heading_rad, l, grip,
                           WallClearance(w, params.shape().cover_radius_m()));
    const double path_qss = qss_time_s(l, path, std::vector<bool>(path.size(), false));
    double scale = 0;
    const double driven = drive_path(w, path, *car, params, scale);
    if (!png_dir.empty()) write_reference_png(w, letter, pts, l, path, png_dir);
    std::printf("| %s | %.2f | %.2f | %.3f | %.2f | %.3f | %.2f | %.2f (%.2f) | %.2f | %d%s | %.3f%s | %.0f |\n",
                letter, race.race_time_s, qss, race.race_time_s / qss, path_qss, race.race_time_s / path_qss,
                tightest_turn(path, grip), driven, scale, l.release_s + best.time_s, best.rounds,
                best.converged ? "" : " (not settled)", best.worst_use, best.clear ? "" : " (cuts a wall)", drive_ms);
  }
  return 0;
}
