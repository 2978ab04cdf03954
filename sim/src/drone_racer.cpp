// The built-in drone racer: RRT* path, racing line, speed profile, exact-model rollouts.
#include "vehsim/controllers/drone.hpp"
#include "vehsim/planners/planner.hpp"
#include "vehsim/planners/trajectory.hpp"
#include "vehsim/sim/builtin_racers.hpp"
#include "vehsim/worlds/clearance.hpp"

namespace vehsim {

namespace {

constexpr double kPlanMarginM = 0.3;         // RRT* clearance beyond the radius
constexpr double kThinPlanMarginM = 0.06;    // for passages too narrow for the full margin
constexpr double kSmoothShare = 2.0 / 3;     // racing line is smoothed at this share of it
constexpr double kVerifyShare = 1.0 / 3;     // and must keep this share
constexpr double kRolloutMarginM = 0.02;     // simulated flight must keep this
constexpr double kGoalInsetM = 0.05;         // plan a hair inside the finish circle
constexpr double kRunThroughGoalM = 6.0;     // the line goes on past the goal entry, so the finish is crossed at speed
constexpr double kUnsmoothedSpacingM = 0.5;  // resampling of an unsmoothed path

/// Racing-line settings: the smoothing stiffness (0: the path itself) and the share of the
/// acceleration limit the speed profile may use.
struct LineAttempt {
  double stiffness;
  double accel_fraction;
};
constexpr LineAttempt kLines[] = {{0.02, 0.99}, {0.05, 0.99}};
// If no racing line is clear, the planner's own path, slower but with its full clearance margin.
constexpr LineAttempt kFallbacks[] = {{0.02, 0.8}, {0.0, 0.8}, {0.0, 0.5}};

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
  const double dt = rules::kStepS;
  const double dy = altitude_m - world.goal_m.y();
  const double tol_sq = world.goal_tolerance_m * world.goal_tolerance_m;
  for (long k = 1; k * dt <= give_up_s + 1e-9; ++k) {
    const GroundPoint a = ctrl.accel(rules::time_after(k - 1), s, dt);
    const DroneState n = step_course_drone(s, a, drone.max_accel_mps2, drone.max_speed_mps, dt);
    if (!verify.segment_free(s.p_m, n.p_m)) r.clear = false;
    s = n;
    if ((s.p_m - world.goal_ground()).squaredNorm() + dy * dy < tol_sq) {
      r.finished = true;
      r.time_s = rules::time_after(k);
      return r;
    }
  }
  r.time_s = give_up_s;
  return r;
}

class DroneRacer final : public Racer {
 public:
  explicit DroneRacer(const DroneParams& p) : p_(p), vehicle_(make_drone_vehicle(p)) {}
  std::string name() const override { return "drone"; }
  std::string description() const override {
    return "course drone: informed RRT*, racing line and speed profile at the limits, PD tracking";
  }
  const Vehicle& vehicle() const override { return *vehicle_; }

  std::unique_ptr<RacePlan> plan(const World& w, const RaceOptions& opt) const override {
    auto plan = std::make_unique<DroneRacePlan>();
    // A passage narrower than the drone plus the planning margin is retried with a thin margin.
    for (const double margin_m : {kPlanMarginM, kThinPlanMarginM}) {
      const PlannedPath path = search(w, opt, margin_m);
      plan->status = path.status;
      if (path.status != PlannerStatus::kExactSolution) continue;
      plan->path = path.points();
      plan->path_length_m = path.length_m;
      choose_racing_line(w, opt, margin_m, *plan);
      break;
    }
    return plan;
  }

  std::unique_ptr<Controller> controller(const World&, const RacePlan& plan) const override {
    return std::make_unique<DroneTrackingController>(&plan.trajectory, p_.max_accel_mps2);
  }

 private:
  double altitude_m(const World& w) const { return w.start_m.y() + vehicle_->ride_height_m(); }

  PlannedPath search(const World& w, const RaceOptions& opt, double margin_m) const {
    PathRequest req;
    req.world = &w;
    req.start = {w.start_m.x(), w.start_m.z(), M_PI / 2};
    req.goal = {w.goal_ground(), goal_radius_in_plane_m(w, altitude_m(w)) - kGoalInsetM};
    req.budget = opt.planner_budget();
    req.seed = opt.seed;
    return make_rrt_star_planner(p_.radius_m, margin_m)->solve(req);
  }

  /// Racing lines from a few smoothing stiffnesses; the fastest whose rollout stays clear wins.
  void choose_racing_line(const World& w, const RaceOptions& opt, double margin_m, DroneRacePlan& plan) const {
    const WallClearance rollout_walls(w, p_.radius_m + kRolloutMarginM);
    const WallClearance smooth_walls(w, p_.radius_m + margin_m * kSmoothShare);
    const WallClearance verify_walls(w, p_.radius_m + margin_m * kVerifyShare);
    auto attempt = [&](const LineAttempt& at) {
      RacingLineParams lp;
      lp.stiffness = at.stiffness;
      lp.clearance_m = smooth_walls.radius_m();
      Path2 line = at.stiffness > 0 ? smooth_racing_line(plan.path, smooth_walls, verify_walls, lp)
                                    : resample(plan.path, kUnsmoothedSpacingM);
      if (line.size() < 2) return;
      line = extend_through_goal(line, verify_walls, kRunThroughGoalM);
      TimedTrajectory traj = time_parameterize(line, {p_.max_speed_mps, at.accel_fraction * p_.max_accel_mps2});
      const Rollout r = rollout(w, p_, traj, rollout_walls, altitude_m(w), opt.give_up_s);
      const bool clear = r.clear && r.finished;
      const bool better = plan.trajectory.empty() || (clear && !plan.rollout_clear) ||
                          (clear == plan.rollout_clear && r.time_s < plan.predicted_time_s);
      if (!better) return;
      plan.racing_line = std::move(line);
      plan.trajectory = std::move(traj);
      plan.predicted_time_s = r.time_s;
      plan.rollout_clear = clear;
    };
    for (const LineAttempt& at : kLines) attempt(at);
    for (const LineAttempt& at : kFallbacks)
      if (!plan.rollout_clear) attempt(at);
  }

  DroneParams p_;
  std::shared_ptr<const Vehicle> vehicle_;
};

}  // namespace

std::shared_ptr<const Racer> make_drone_racer(const DroneParams& params) {
  return std::make_shared<DroneRacer>(params);
}

}  // namespace vehsim
