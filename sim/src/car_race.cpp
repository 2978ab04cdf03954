#include "vehsim/sim/physics_world.hpp"
#include "vehsim/sim/race.hpp"
#include "vehsim/vehicles/car.hpp"

#include <btBulletDynamicsCommon.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <set>

namespace vehsim {

/// drive_car, optionally cut short at the first wall contact (for verifying plans).
RaceResult drive_car_until(const World& w, const CarPlan& plan, const RaceOptions& opt, bool stop_at_collision);

namespace {

constexpr double kDropM = 3.0;       // released at start_pos + 3 m up
constexpr double kGoalInsetM = 0.1;  // plan a little inside the finish circle
// Speed-profile limits. Bullet's raycast car with the course's steer helper holds lateral
// accelerations well beyond mu g (tests/test_car.cpp measures it), pulls about 6 m/s^2 from
// rest and brakes harder than it accelerates. The profile asks for that much; the planner then
// drives the plan in the simulator and scales the speeds down until no wall is touched.
constexpr MotionLimits kForwardLimits{40.0, 18.0, 6.5, 11.0};
constexpr MotionLimits kReverseLimits{4.0, 6.0, 2.0, 3.0};
constexpr double kSpeedScales[] = {1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

CarShape shape_of(const CarParams& p) {
  CarShape s;
  s.wheelbase_m = p.wheelbase_m();
  s.max_steer_rad = p.max_steer_rad;
  s.length_m = 2 * p.chassis_half_m.z();
  s.width_m = 2 * p.chassis_half_m.x();
  s.rear_axle_to_centre_m = -p.rear_wheel_z_m;
  return s;
}

/// Reference for one drive direction: positions with headings along the motion, and speeds.
void append_segment(const Path2& line, int dir, const MotionLimits& lim, bool stop_at_end, double scale,
                    std::vector<CarReference>& out) {
  if (line.size() < 2) return;
  const TimedTrajectory t = time_parameterize(line, lim, 0.0, stop_at_end ? std::optional<double>(0.0) : std::nullopt);
  const auto& k = t.knots();
  for (std::size_t i = 0; i < k.size(); ++i) {
    const GroundPoint d = k[std::min(i + 1, k.size() - 1)].p_m - k[i == 0 ? 0 : i - 1].p_m;
    double heading = std::atan2(d.y(), d.x());
    if (dir < 0) heading = wrap_angle(heading + M_PI);  // the car faces away from its motion
    const double v = k[i].v_mps.norm();
    const double v_next = k[std::min(i + 1, k.size() - 1)].v_mps.norm();
    const double ds = (k[std::min(i + 1, k.size() - 1)].p_m - k[i].p_m).norm();
    const double a = ds > 0 ? (v_next * v_next - v * v) / (2 * ds) : 0.0;
    out.push_back({{k[i].p_m.x(), k[i].p_m.y(), heading}, dir, scale * v, scale * scale * a});
  }
}

/// Every pose of the line, with its heading from the tangent, keeps the footprint clear. The
/// ends are the planner's own poses (smoothing pins them), checked there with their own heading.
bool footprint_clear(const Path2& line, int dir, const HybridAStar& planner) {
  for (std::size_t i = 1; i + 1 < line.size(); ++i) {
    const GroundPoint d = line[std::min(i + 1, line.size() - 1)] - line[i == 0 ? 0 : i - 1];
    double heading = std::atan2(d.y(), d.x());
    if (dir < 0) heading += M_PI;
    if (!planner.pose_free({line[i].x(), line[i].y(), heading})) return false;
  }
  return true;
}

/// Smooths a forward segment as the path of the rear axle with a disc of the car's half width;
/// the footprint check afterwards catches corners this cuts too tightly.
Path2 smooth_rear(const Path2& rear, const HybridAStar& planner, const World& w, double margin_m) {
  const double r = planner.car().width_m / 2 + margin_m;
  const WallClearance smooth_walls(w, r), verify_walls(w, r - margin_m / 2);
  RacingLineParams lp;
  lp.clearance_m = r;
  return smooth_racing_line(rear, smooth_walls, verify_walls, lp);
}

/// Smooths a forward segment as the path of the body centre, whose covering disc (radius: half
/// the body's diagonal) keeps the whole footprint clear, then maps it back to the rear axle.
Path2 smooth_forward(const Path2& rear, const HybridAStar& planner, const World& w, double margin_m) {
  const CarShape& car = planner.car();
  const double cover_m = std::hypot(car.length_m / 2, car.width_m / 2);
  const WallClearance smooth_walls(w, cover_m + margin_m), verify_walls(w, cover_m + margin_m / 2);
  Path2 centre;
  for (std::size_t i = 0; i < rear.size(); ++i) {
    const GroundPoint d = (rear[std::min(i + 1, rear.size() - 1)] - rear[i == 0 ? 0 : i - 1]).normalized();
    centre.push_back(rear[i] + car.rear_axle_to_centre_m * d);
  }
  RacingLineParams lp;
  lp.clearance_m = cover_m + margin_m;
  const Path2 smooth = smooth_racing_line(centre, smooth_walls, verify_walls, lp);
  if (smooth.size() < 2) return {};
  Path2 out;
  for (std::size_t i = 0; i < smooth.size(); ++i) {
    const GroundPoint d = (smooth[std::min(i + 1, smooth.size() - 1)] - smooth[i == 0 ? 0 : i - 1]).normalized();
    out.push_back(smooth[i] - car.rear_axle_to_centre_m * d);
  }
  return out;
}

enum class Smoothing { kNone, kRearAxle, kBodyCentre };

struct LineChoice {
  Smoothing how;
  double margin_m;
};

/// One drive-direction stretch of the route: its (maybe smoothed) line, direction, and whether a
/// cusp follows (the car must stop at its end).
struct Stretch {
  Path2 line;
  int direction;
  bool stop_at_end;
};

/// The route's stretches under one line choice; they do not depend on the speed scale.
std::vector<Stretch> build_stretches(const HybridAStarResult& search, const HybridAStar& planner, const World& w,
                                     LineChoice choice) {
  std::vector<Stretch> out;
  const auto& path = search.path;
  std::size_t a = 0;
  while (a < path.size()) {
    std::size_t b = a;
    while (b + 1 < path.size() && path[b + 1].direction == path[a].direction) ++b;
    const int dir = path[a].direction;
    Path2 raw;
    // A segment starts where the previous one ended (the cusp).
    for (std::size_t k = a == 0 ? 0 : a - 1; k <= b; ++k) raw.push_back({path[k].pose.x_m, path[k].pose.z_m});
    Path2 line = raw;
    if (dir > 0 && raw.size() > 20 && choice.how != Smoothing::kNone) {
      Path2 smooth = choice.how == Smoothing::kRearAxle ? smooth_rear(raw, planner, w, choice.margin_m)
                                                        : smooth_forward(raw, planner, w, choice.margin_m);
      if (smooth.size() >= 2 && footprint_clear(smooth, dir, planner)) line = std::move(smooth);
    }
    if (line.size() >= 2) out.push_back({std::move(line), dir, b + 1 < path.size()});
    a = b + 1;
  }
  return out;
}

/// Speed-profiled reference along the stretches, speeds scaled by `scale`.
std::vector<CarReference> build_reference(const std::vector<Stretch>& stretches, double scale) {
  std::vector<CarReference> ref;
  for (const Stretch& st : stretches) {
    Path2 full = st.line;
    if (!ref.empty()) full.front() = {ref.back().pose.x_m, ref.back().pose.z_m};  // join at the cusp
    std::vector<CarReference> seg;
    append_segment(full, st.direction, st.direction > 0 ? kForwardLimits : kReverseLimits, st.stop_at_end, scale, seg);
    ref.insert(ref.end(), seg.begin() + (ref.empty() ? 0 : 1), seg.end());
  }
  return ref;
}

}  // namespace

CarPlan plan_car(const World& w, const RaceOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const CarParams params;
  // Heading +z: the rear axle lies rear_wheel_z_m (negative) along z from the body origin.
  const Pose2 start{w.start_m.x(), w.start_m.z() + params.rear_wheel_z_m, M_PI / 2};
  const GoalDisc goal{w.goal_ground(), goal_radius_in_plane_m(w, w.start_m.y()) - kGoalInsetM};
  constexpr LineChoice kChoices[] = {{Smoothing::kBodyCentre, 0.3},
                                     {Smoothing::kBodyCentre, 1.0},
                                     {Smoothing::kRearAxle, 0.3},
                                     {Smoothing::kRearAxle, 1.0},
                                     {Smoothing::kNone, 0.0}};
  // Two search resolutions find different routes (a coarse one may avoid a short reversal a
  // fine one takes, and the other way round): each route's lines are driven in the simulator at
  // falling speed scales, and the fastest run that finishes without touching a wall wins.
  HybridAStarParams fine, coarse;
  coarse.xy_resolution_m = 1.0;
  coarse.primitive_length_m = 2.2;
  CarPlan plan;
  double best_s = std::numeric_limits<double>::infinity();
  bool solved = false;
  for (const HybridAStarParams& hp : {fine, coarse}) {
    HybridAStar planner(w, shape_of(params), hp);
    CarPlan trial;
    trial.search = planner.solve(start, goal);
    if (trial.search.status != PlannerStatus::kExactSolution) {
      if (!solved) plan.search = trial.search;
      continue;
    }
    std::vector<std::vector<Stretch>> lines;  // one set per line choice, reused at every scale
    for (const LineChoice& choice : kChoices) lines.push_back(build_stretches(trial.search, planner, w, choice));
    bool route_clean = false;
    for (double scale : kSpeedScales) {
      for (const auto& stretches : lines) {
        trial.reference = build_reference(stretches, scale);
        trial.speed_scale = scale;
        const RaceResult r = drive_car_until(w, trial, opt, true);
        const bool clean = r.finished && r.collisions == 0;
        route_clean = route_clean || clean;
        if ((clean && r.race_time_s < best_s) || !solved) {
          if (clean) best_s = r.race_time_s;
          plan = trial;
          plan.verified = clean;
          solved = true;
        }
      }
      if (route_clean) break;
    }
  }
  plan.planning_time_s = seconds_since(t0);
  return plan;
}

RaceResult drive_car(const World& w, const CarPlan& plan, const RaceOptions& opt) {
  return drive_car_until(w, plan, opt, false);
}

RaceResult drive_car_until(const World& w, const CarPlan& plan, const RaceOptions& opt, bool stop_at_collision) {
  const CarParams params;
  RaceResult res;
  res.world = w.name;
  res.vehicle = "car";
  res.seed = opt.seed;
  res.planning_time_s = plan.planning_time_s;
  res.path_length_m = plan.search.length_m;
  for (const CarPathPoint& p : plan.search.path) res.planned_path.push_back({p.pose.x_m, p.pose.z_m});
  for (const CarReference& r : plan.reference) res.racing_line.push_back({r.pose.x_m, r.pose.z_m});

  PhysicsWorld physics(w);
  BulletCar car(physics.dynamics(), params, {w.start_m.x(), w.start_m.y() + kDropM, w.start_m.z()}, M_PI / 2);
  CarTrackingParams tp;
  tp.wheelbase_m = params.wheelbase_m();
  tp.max_steer_rad = params.max_steer_rad;
  CarTrackingController ctrl(&plan.reference, tp);
  const double dt = PhysicsWorld::kStepS;
  const long max_steps = static_cast<long>(std::floor(opt.give_up_s / dt + 1e-9));
  res.steps.push_back({0.0, car.origin_m(), car.velocity_mps(), {0, 0, 0}, 0});
  std::set<const btCollisionObject*> touching;
  double min_radius_m = std::numeric_limits<double>::infinity();
  for (long k = 1; k <= max_steps; ++k) {
    const Eigen::Vector3d v_before = car.velocity_mps();
    const double v = car.forward_speed_mps();
    const CarCommand c = ctrl.command(car.rear_axle_pose(), v, dt);
    car.move({c.steering, c.accel, c.footbrake, 0.0}, dt);
    physics.step();
    const auto now = physics.walls_touching(car.body());
    for (const auto* wall : now)
      if (!touching.count(wall)) {
        ++res.collisions;
        res.collision_points_m.push_back(car.origin_m());
      }
    touching = now;
    if (stop_at_collision && res.collisions > 0) break;
    if (car.forward_speed_mps() < -0.1) res.reversing_s += dt;
    // Tightest turn actually driven: course change over the last 10 steps at speed.
    constexpr int kTurnWindow = 10;
    if (res.steps.size() > kTurnWindow) {
      const StepRecord& old = res.steps[res.steps.size() - kTurnWindow];
      const Eigen::Vector3d v_now = car.velocity_mps();
      if (std::hypot(old.v_mps.x(), old.v_mps.z()) > 2.0 && std::hypot(v_now.x(), v_now.z()) > 2.0) {
        const double turn =
            std::abs(wrap_angle(std::atan2(v_now.z(), v_now.x()) - std::atan2(old.v_mps.z(), old.v_mps.x())));
        const double arc = std::hypot(car.origin_m().x() - old.p_m.x(), car.origin_m().z() - old.p_m.z());
        if (turn > 1e-3) min_radius_m = std::min(min_radius_m, arc / turn);
      }
    }
    if (record_step(res, w, k, car.origin_m(), car.velocity_mps(), v_before)) break;
  }
  if (!res.finished) res.race_time_s = opt.give_up_s;
  res.min_turn_radius_m = std::isfinite(min_radius_m) ? min_radius_m : 0.0;
  res.trajectory_hash = hash_steps(res.steps);
  return res;
}

RaceResult run_car_race(const World& w, const RaceOptions& opt) {
  const CarParams params;
  check_race_input(w, params.chassis_half_m.x(), w.start_m.y(), "car");
  CarPlan plan = plan_car(w, opt);
  if (plan.search.status != PlannerStatus::kExactSolution)
    throw InputError(w.source_path, plan.search.status == PlannerStatus::kInvalidStart ? w.start_field : w.goal_field,
                     std::string("car planner failed: ") + to_string(plan.search.status));
  return drive_car(w, plan, opt);
}

}  // namespace vehsim
