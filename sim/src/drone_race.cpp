#include "vehsim/sim/physics_world.hpp"
#include "vehsim/sim/race.hpp"
#include "vehsim/vehicles/drone.hpp"
#include "vehsim/worlds/free_space_grid.hpp"

#include <btBulletDynamicsCommon.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace vehsim {

namespace {

constexpr double kDroneHoverAboveStartM = 3.0;  // released at start_pos + 3 m up
constexpr double kPlanMarginM = 0.3;            // RRT* clearance beyond the radius
constexpr double kThinPlanMarginM = 0.06;       // for passages too narrow for the full margin
constexpr double kSmoothShare = 2.0 / 3;        // racing line is smoothed at this share of it
constexpr double kVerifyShare = 1.0 / 3;        // and must keep this share
constexpr double kRolloutMarginM = 0.02;        // simulated flight must keep this
constexpr double kGoalInsetM = 0.05;            // plan a hair inside the finish circle

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string fmt_point(const GroundPoint& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}

/// Appends a straight run past the goal entry so the vehicle crosses the finish at speed.
Path2 extend_through_goal(Path2 line, const WallClearance& walls, double extra_m) {
  if (line.size() < 2) return line;
  const GroundPoint end = line.back();
  const GroundPoint dir = (end - line[line.size() - 2]).normalized();
  for (double s = 1.0; s <= extra_m + 1e-9; s += 1.0) {
    const GroundPoint q = end + s * dir;
    if (!walls.segment_free(line.back(), q)) break;
    line.push_back(q);
  }
  return line;
}

struct Rollout {
  bool clear = true;
  bool finished = false;
  double time_s = 0;
};

/// Flies `traj` with the course's exact drone model, as the race will in Bullet.
Rollout rollout(const World& world, const DroneParams& drone, const TimedTrajectory& traj, const WallClearance& verify,
                double altitude_m, double give_up_s) {
  Rollout r;
  DroneTrackingController ctrl(&traj, drone.max_accel_mps2);
  DroneState s{{world.start_m.x(), world.start_m.z()}, {0, 0}};
  const double dt = 0.02;
  const double dy = altitude_m - world.goal_m.y();
  const double tol_sq = world.goal_tolerance_m * world.goal_tolerance_m;
  for (long k = 1; k * dt <= give_up_s + 1e-9; ++k) {
    const GroundPoint a = ctrl.command(PhysicsWorld::time_after(k - 1), s, dt);
    const DroneState n = step_course_drone(s, a, drone.max_accel_mps2, drone.max_speed_mps, dt);
    if (!verify.segment_free(s.p_m, n.p_m)) r.clear = false;
    s = n;
    if ((s.p_m - world.goal_ground()).squaredNorm() + dy * dy < tol_sq) {
      r.finished = true;
      r.time_s = PhysicsWorld::time_after(k);
      return r;
    }
  }
  r.time_s = give_up_s;
  return r;
}

}  // namespace

double goal_radius_in_plane_m(const World& w, double altitude_m) {
  const double dy = altitude_m - w.goal_m.y();
  const double r_sq = w.goal_tolerance_m * w.goal_tolerance_m - dy * dy;
  return r_sq > 0 ? std::sqrt(r_sq) : 0.0;
}

void check_race_input(const World& w, double radius_m, double altitude_m, const char* vehicle) {
  const GroundPoint s = w.start_ground();
  const TerrainGrid& g = w.grid;
  char what[200];
  if (g.is_wall(g.index_x(s.x()), g.index_z(s.y()))) {
    std::snprintf(what, sizeof what, "%s lies inside wall cell (%d, %d)", fmt_point(s).c_str(), g.index_x(s.x()),
                  g.index_z(s.y()));
    throw InputError(w.source_path, w.start_field, what);
  }
  const WallClearance exact(w, radius_m);
  if (!exact.point_free(s)) {
    std::snprintf(what, sizeof what, "a %s of radius %.2f m at %s overlaps a wall or the map edge", vehicle, radius_m,
                  fmt_point(s).c_str());
    throw InputError(w.source_path, w.start_field, what);
  }
  const double goal_r = goal_radius_in_plane_m(w, altitude_m);
  if (goal_r <= kGoalInsetM) {
    std::snprintf(what, sizeof what, "%.2f m cannot be reached from the %s's height %.2f m above goal_pos",
                  w.goal_tolerance_m, vehicle, altitude_m - w.goal_m.y());
    throw InputError(w.source_path, "goal_tolerance", what);
  }
  // 0.5 m cells, coarser only on maps over 2 km across so the raster stays within 4096^2 cells.
  const double extent_m = std::max(g.x_high_m - g.x_low_m, g.z_high_m - g.z_low_m);
  const FreeSpaceGrid grid(w, exact, std::max(0.5, extent_m / 4096));
  if (!grid.reachable(s, w.goal_ground(), goal_r - kGoalInsetM)) {
    std::snprintf(what, sizeof what, "no collision-free way for a %s of radius %.2f m from the start into %.2f m of %s",
                  vehicle, radius_m, goal_r, fmt_point(w.goal_ground()).c_str());
    throw InputError(w.source_path, w.goal_field, what);
  }
}

DronePlan plan_drone(const World& w, const DroneParams& drone, const RaceOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const double altitude_m = w.start_m.y() + kDroneHoverAboveStartM;
  DronePlan plan;
  const WallClearance rollout_walls(w, drone.radius_m + kRolloutMarginM);
  // A passage narrower than the drone plus the planning margin is retried with a thin margin.
  for (const double margin_m : {kPlanMarginM, kThinPlanMarginM}) {
    const WallClearance plan_walls(w, drone.radius_m + margin_m);
    const WallClearance smooth_walls(w, drone.radius_m + margin_m * kSmoothShare);
    const WallClearance verify_walls(w, drone.radius_m + margin_m * kVerifyShare);

    DiscPlanningProblem pb;
    pb.clearance = &plan_walls;
    pb.start_m = w.start_ground();
    pb.goal = {w.goal_ground(), goal_radius_in_plane_m(w, altitude_m) - kGoalInsetM};
    pb.sample_bounds = plan_walls.bounds();
    // The start may sit closer to a wall than the margin: plan from the nearest state that has
    // it, reached in a straight line away from that wall.
    if (!plan_walls.point_free(pb.start_m)) {
      GroundPoint away;
      const double d = rollout_walls.distance(pb.start_m, drone.radius_m + margin_m + 1.0, &away);
      pb.start_m += (drone.radius_m + margin_m - d + 1e-3) * away;
    }
    RrtStarParams rp;
    rp.seed = opt.seed;
    plan.search = InformedRrtStar(rp).solve(
        pb, {opt.planner_iterations, opt.planner_time_s, opt.planner_iterations_after_solution});
    if (plan.search.status != PlannerStatus::kExactSolution) continue;
    Path2 path = plan.search.path;
    if (pb.start_m != w.start_ground()) path.insert(path.begin(), w.start_ground());

    // Racing lines from a few smoothing stiffnesses, the fastest clear one wins; if none is
    // clear, fall back to the planner's own path, slower but with its full clearance margin.
    struct Attempt {
      double stiffness;  // 0: no smoothing
      double accel_fraction;
    };
    constexpr Attempt kLines[] = {{0.02, 0.99}, {0.05, 0.99}};
    constexpr Attempt kFallbacks[] = {{0.02, 0.8}, {0.0, 0.8}, {0.0, 0.5}};
    auto attempt = [&](const Attempt& at) {
      RacingLineParams lp;
      lp.stiffness = at.stiffness;
      lp.clearance_m = smooth_walls.radius_m();
      Path2 line = at.stiffness > 0 ? smooth_racing_line(path, smooth_walls, verify_walls, lp) : resample(path, 0.5);
      if (line.size() < 2) return;
      line = extend_through_goal(line, verify_walls, 6.0);
      TimedTrajectory traj = time_parameterize(line, {drone.max_speed_mps, at.accel_fraction * drone.max_accel_mps2});
      const Rollout r = rollout(w, drone, traj, rollout_walls, altitude_m, opt.give_up_s);
      const bool clear = r.clear && r.finished;
      const bool better = plan.trajectory.empty() || (clear && !plan.rollout_clear) ||
                          (clear == plan.rollout_clear && r.time_s < plan.predicted_time_s);
      if (!better) return;
      plan.racing_line = std::move(line);
      plan.trajectory = std::move(traj);
      plan.predicted_time_s = r.time_s;
      plan.rollout_clear = clear;
    };
    for (const Attempt& at : kLines) attempt(at);
    for (const Attempt& at : kFallbacks)
      if (!plan.rollout_clear) attempt(at);
    break;
  }
  plan.planning_time_s = seconds_since(t0);
  return plan;
}

bool record_step(RaceResult& res, const World& w, long k, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                 const Eigen::Vector3d& v_before) {
  StepRecord rec;
  rec.t_s = PhysicsWorld::time_after(k);
  rec.p_m = p;
  rec.v_mps = v;
  rec.a_mps2 = (v - v_before) / PhysicsWorld::kStepS;
  rec.collisions = res.collisions;
  res.steps.push_back(rec);
  res.max_speed_mps = std::max(res.max_speed_mps, v.norm());
  res.max_accel_mps2 = std::max(res.max_accel_mps2, rec.a_mps2.norm());
  if ((p - w.goal_m).norm() < w.goal_tolerance_m) {
    res.finished = true;
    res.race_time_s = rec.t_s;
  }
  return res.finished;
}

std::string hash_steps(const std::vector<StepRecord>& steps) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](double v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;
  };
  for (const StepRecord& s : steps) {
    mix(s.t_s);
    for (int k = 0; k < 3; ++k) mix(s.p_m[k]), mix(s.v_mps[k]), mix(s.a_mps2[k]);
    mix(s.collisions);
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

RaceResult run_drone_race(const World& w, const RaceOptions& opt, const DroneParams& drone) {
  check_race_input(w, drone.radius_m, w.start_m.y() + kDroneHoverAboveStartM, "drone");
  const DronePlan plan = plan_drone(w, drone, opt);
  if (plan.search.status != PlannerStatus::kExactSolution)
    throw InputError(w.source_path, w.goal_field, std::string("planner failed: ") + to_string(plan.search.status));
  return fly_drone(w, plan, opt, drone);
}

RaceResult fly_drone(const World& w, const DronePlan& plan, const RaceOptions& opt, const DroneParams& drone) {
  const double altitude_m = w.start_m.y() + kDroneHoverAboveStartM;
  RaceResult res;
  res.world = w.name;
  res.vehicle = "drone";
  res.seed = opt.seed;
  res.planning_time_s = plan.planning_time_s;
  res.planned_path = plan.search.path;
  res.path_length_m = plan.search.path_length_m;
  res.racing_line = plan.racing_line;
  res.trajectory = plan.trajectory;

  PhysicsWorld physics(w);
  BulletDrone body(physics.dynamics(), drone, {w.start_m.x(), altitude_m, w.start_m.z()});
  DroneTrackingController ctrl(&res.trajectory, drone.max_accel_mps2);
  const double dt = PhysicsWorld::kStepS;
  const long max_steps = static_cast<long>(std::floor(opt.give_up_s / dt + 1e-9));
  res.steps.reserve(static_cast<std::size_t>(plan.predicted_time_s / dt) + 2);
  res.steps.push_back({0.0, body.position_m(), body.velocity_mps(), {0, 0, 0}, 0});
  std::set<const btCollisionObject*> touching;
  for (long k = 1; k <= max_steps; ++k) {
    const Eigen::Vector3d v_before = body.velocity_mps();
    body.command(ctrl.command(PhysicsWorld::time_after(k - 1), body.state(), dt), dt);
    physics.step();
    const auto now = physics.walls_touching(body.body());
    for (const auto* wall : now) {
      if (touching.count(wall)) continue;
      ++res.collisions;
      res.collision_points_m.push_back(body.position_m());
      if (opt.collision_penalty) body.apply_collision_penalty();
    }
    touching = now;
    if (record_step(res, w, k, body.position_m(), body.velocity_mps(), v_before)) break;
  }
  if (!res.finished) res.race_time_s = opt.give_up_s;
  res.trajectory_hash = hash_steps(res.steps);
  return res;
}

}  // namespace vehsim
