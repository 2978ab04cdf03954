// The built-in drone racer: RRT* path, racing line, speed profile, exact-model rollouts, then the
// minimum-time flight under the exact model.
#include "vehsim/controllers/drone.hpp"
#include "vehsim/planners/closed_line.hpp"
#include "vehsim/planners/exact_flight.hpp"
#include "vehsim/planners/planner.hpp"
#include "vehsim/planners/trajectory.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/worlds/clearance.hpp"
#include "vehsim/worlds/ground.hpp"

#include <limits>

namespace vehsim {

namespace {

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

/// Where the drone flies: walls in the plane, and on a heightfield the ground below.
struct FlightSpace {
  const World& world;
  const WallClearance& walls;  ///< sphere radius plus the rollout margin
  double radius_m;             ///< the sphere's
  double margin_m;             ///< the rollout's clearance (DroneRacerParams::rollout_margin_m)
  /// Clear of walls between two centres, and of the ground (its triangles, as Bullet's) at the
  /// second one.
  bool clear(const DroneState& from, const DroneState& to) const {
    if (!walls.segment_free(from.p_m, to.p_m)) return false;
    if (!world.has_heightfield) return true;
    // Above the highest ground within the radius: clear (the cheap test, true for most steps).
    if (to.y_m - radius_m - max_ground_in_disc_m(world, to.p_m, radius_m) > margin_m) return true;
    const double reach_m = radius_m + margin_m;
    return ground_distance_m(world, {to.p_m.x(), to.y_m, to.p_m.y()}, reach_m) > reach_m;
  }
};

/// Appends the step from s to n to `flight`: its acceleration is what the model's clips left of
/// the command.
void record_step(const DroneState& s, const DroneState& n, double dt, bool vertical, PointMassMotion& flight) {
  flight.a_mps2.push_back((n.v_mps - s.v_mps) / dt);
  flight.v_mps.push_back(n.v_mps);
  flight.p_m.push_back(n.p_m);
  if (!vertical) return;
  flight.ay_mps2.push_back((n.vy_mps - s.vy_mps) / dt);
  flight.vy_mps.push_back(n.vy_mps);
  flight.y_m.push_back(n.y_m);
}

/// Flies `traj` with the course's exact drone model, as the race will in Bullet: on the ground
/// plane at `altitude_m` on flat worlds, in 3D from the release height over a heightfield. With
/// `flight`, records the steps flown.
Rollout rollout(const World& world, const DroneParams& drone, const TimedTrajectory& traj, const FlightSpace& space,
                double altitude_m, double give_up_s, PointMassMotion* flight = nullptr) {
  Rollout r;
  if (flight) {
    *flight = PointMassMotion{};
    flight->step_s = rules::kStepS;
    flight->p_m = {world.start_ground()};
    flight->v_mps = {{0, 0}};
    if (world.has_heightfield) flight->y_m = {altitude_m}, flight->vy_mps = {0.0};
  }
  DroneTrackingController ctrl(&traj, drone.max_accel_mps2);
  DroneState s{{world.start_m.x(), world.start_m.z()}, {0, 0}, altitude_m, 0};
  const double dt = rules::kStepS;
  const FlightGoal finish{world.goal_ground(), world.goal_m.y(), world.goal_tolerance_m};  // the 3D rule
  for (long k = 1; k * dt <= give_up_s + 1e-9; ++k) {
    const DroneCommand a = ctrl.accel(rules::time_after(k - 1), s, dt);
    const DroneState n = world.has_heightfield
                             ? step_course_drone_3d(s, a, drone.max_accel_mps2, drone.max_speed_mps, dt)
                             : step_course_drone(s, a.accel_mps2, drone.max_accel_mps2, drone.max_speed_mps, dt);
    if (!space.clear(s, n)) r.clear = false;
    if (flight) record_step(s, n, dt, world.has_heightfield, *flight);
    s = n;
    if (finish.contains(s.p_m, s.y_m)) {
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
  explicit DroneRacer(const DroneRacerParams& p) : p_(p), vehicle_(make_drone_vehicle(p.vehicle)) {}
  std::string name() const override { return "drone"; }
  std::string description() const override {
    return "course drone: informed RRT*, racing line, minimum-time flight under the exact model, PD tracking";
  }
  const Vehicle& vehicle() const override { return *vehicle_; }
  std::vector<OptionSpec> params() const override { return drone_racer_param_specs(); }

  std::unique_ptr<RacePlan> plan(const World& w, const RaceOptions& opt) const override {
    if (!opt.racer_params.empty()) {  // a racer of these parameters plans it
      RaceOptions own = opt;
      own.racer_params.clear();
      return DroneRacer(with_params(p_, opt.racer_params)).plan(w, own);
    }
    if (w.is_circuit()) return circuit_plan(w, opt);
    auto plan = std::make_unique<DroneRacePlan>();
    // A passage narrower than the drone plus the planning margin is retried with a thin margin.
    for (const double margin_m : {p_.plan_margin_m, p_.thin_plan_margin_m}) {
      const PlannedPath path = search(w, opt, margin_m);
      plan->search_time_s += path.solve_time_s;
      plan->status = path.status;
      if (path.status != PlannerStatus::kExactSolution) continue;
      plan->path = path.points();
      plan->path_length_m = path.length_m;
      choose_racing_line(w, opt, margin_m, *plan);
      return plan;
    }
    if (plan->status == PlannerStatus::kBudgetSpent) throw budget_spent(w, opt);
    return plan;
  }

  std::unique_ptr<Controller> controller(const World&, const RacePlan& plan) const override {
    return std::make_unique<DroneTrackingController>(&plan.trajectory, p_.vehicle.max_accel_mps2);
  }

 private:
  /// A circuit's race: the laps of its minimum-curvature line, flown in Bullet at falling shares
  /// of the acceleration limit; the first flight that finishes the laps clean is the plan.
  std::unique_ptr<RacePlan> circuit_plan(const World& w, const RaceOptions& opt) const {
    auto plan = std::make_unique<DroneRacePlan>();
    const CircuitLineParams& c = p_.circuit;
    const Path2 line =
        laps_line(circuit_loop(*w.track, w.walls, p_.vehicle.radius_m + c.margin_m, c.spacing_m, c.length_weight),
                  w.laps, c.run_through_m);
    plan->path = plan->racing_line = line;
    plan->path_length_m = path_length_m(line);
    SimulationOptions so = opt.simulation(w);
    so.stop_at_first_collision = true;
    for (const double share : p_.circuit_accel_shares) {
      TimedTrajectory traj = time_line(w, line, share);
      so.expected_duration_s = traj.duration_s();
      DroneTrackingController ctrl(&traj, p_.vehicle.max_accel_mps2);
      const RaceResult r = drive(w, *vehicle_, ctrl, so);
      if (!r.finished || r.collisions > 0) continue;
      plan->trajectory = std::move(traj);
      plan->predicted_time_s = r.race_time_s;
      plan->rollout_clear = true;
      plan->status = PlannerStatus::kExactSolution;
      return plan;
    }
    plan->status = PlannerStatus::kNotDrivable;
    plan->failure = "no flight of the circuit's line finished its laps without touching a barrier, down to " +
                    std::to_string(p_.circuit_accel_shares.back()) + " of the acceleration limit";
    return plan;
  }

  /// The release altitude.
  double altitude_m(const World& w) const { return w.start_m.y() + vehicle_->ride_height_m(); }
  /// Lowest altitude the plan flies at over ground point p (heightfield worlds).
  double floor_m(const World& w, const GroundPoint& p) const {
    return max_ground_in_disc_m(w, p, p_.vehicle.radius_m + p_.ground_disc_margin_m) + p_.vehicle.radius_m +
           p_.ground_margin_m;
  }
  /// Altitude at which the goal region's size is judged: the release altitude on flat worlds,
  /// the floor above the goal over a heightfield.
  double goal_altitude_m(const World& w) const {
    return w.has_heightfield ? floor_m(w, w.goal_ground()) : altitude_m(w);
  }

  /// The timed reference along `line`: on the ground plane, or over a heightfield with a smooth
  /// altitude profile above the floor, down into the goal's reach near the goal.
  TimedTrajectory time_line(const World& w, const Path2& line, double accel_fraction) const {
    const MotionLimits lim{p_.vehicle.max_speed_mps, accel_fraction * p_.vehicle.max_accel_mps2};
    if (!w.has_heightfield) return time_parameterize(line, lim);
    std::vector<double> low(line.size()), high(line.size());
    for (std::size_t i = 0; i < line.size(); ++i) {
      low[i] = floor_m(w, line[i]);
      const double d = (line[i] - w.goal_ground()).norm();
      const double reach_sq = w.goal_tolerance_m * w.goal_tolerance_m - d * d;
      high[i] =
          reach_sq > 0 ? w.goal_m.y() + std::sqrt(reach_sq) - p_.goal_inset_m : std::numeric_limits<double>::infinity();
    }
    return time_parameterize_3d(line, fair_altitude(line, low, high, altitude_m(w)), lim);
  }

  /// The reachability proof passed (racer check), so a search that spent its budget was cut short.
  static InputError budget_spent(const World& w, const RaceOptions& opt) {
    std::string what =
        "the drone's RRT* found no path within its budget of " + std::to_string(opt.planner_iterations) + " iterations";
    if (opt.planner_time_s > 0) what += " or " + std::to_string(opt.planner_time_s) + " s";
    return InputError(w.source_path, "planner_iterations", what + "; a larger budget may find one");
  }

  PlannedPath search(const World& w, const RaceOptions& opt, double margin_m) const {
    PathRequest req;
    req.world = &w;
    req.start = {w.start_m.x(), w.start_m.z(), M_PI / 2};
    req.goal = {w.goal_ground(), goal_radius_in_plane_m(w, goal_altitude_m(w)) - p_.goal_inset_m};
    req.budget = opt.planner_budget();
    req.seed = opt.seed;
    return make_rrt_star_planner(p_.vehicle.radius_m, margin_m)->solve(req);
  }

  /// Racing lines from a few smoothing stiffnesses and clearances, then (over a heightfield) each
  /// clear one reshaped for time; the fastest whose rollout stays clear wins, and is flown again
  /// as the minimum-time flight.
  void choose_racing_line(const World& w, const RaceOptions& opt, double margin_m, DroneRacePlan& plan) const {
    const WallClearance rollout_walls(w, p_.vehicle.radius_m + p_.rollout_margin_m);
    const FlightSpace space{w, rollout_walls, p_.vehicle.radius_m, p_.rollout_margin_m};
    struct Flight {
      bool better, clear;  // it became the plan's line; its rollout stayed clear and finished
    };
    PointMassMotion best_flight;  // the plan's trajectory as flown: the minimum-time flight's guess
    // Flies `line` in a rollout; keeps it when it is the fastest clear one yet.
    auto fly = [&](const Path2& line, double accel_fraction) {
      TimedTrajectory traj = time_line(w, line, accel_fraction);
      PointMassMotion flown;
      const Rollout r = rollout(w, p_.vehicle, traj, space, altitude_m(w), opt.give_up_s, &flown);
      const bool clear = r.clear && r.finished;
      const bool better = plan.trajectory.empty() || (clear && !plan.rollout_clear) ||
                          (clear == plan.rollout_clear && r.time_s < plan.predicted_time_s);
      if (better) {
        plan.racing_line = line;
        plan.trajectory = std::move(traj);
        plan.predicted_time_s = r.time_s;
        plan.rollout_clear = clear;
        best_flight = std::move(flown);
      }
      return Flight{better, clear};
    };
    std::vector<Path2> clear_lines;  // over a heightfield, the smoothed lines that flew clear: bases of the reshaping
    auto attempt = [&](const DroneLineAttempt& at) {
      const bool tight = at.smooth_margin_m >= 0;
      const WallClearance smooth_walls(w,
                                       p_.vehicle.radius_m + (tight ? at.smooth_margin_m : margin_m * p_.smooth_share));
      const WallClearance verify_walls(
          w, p_.vehicle.radius_m + (tight ? at.smooth_margin_m / 2 : margin_m * p_.verify_share));
      RacingLineParams lp;
      lp.stiffness = at.stiffness;
      lp.clearance_m = smooth_walls.radius_m();
      if (!w.has_heightfield) lp.iterations = p_.flat_fairing_iterations;
      Path2 line = at.stiffness > 0 ? smooth_racing_line(plan.path, smooth_walls, verify_walls, lp)
                                    : resample(plan.path, p_.unsmoothed_spacing_m);
      if (line.size() < 2) return Flight{false, false};
      line = extend_through_goal(line, verify_walls, p_.run_through_goal_m);
      const Flight f = fly(line, at.accel_fraction);
      if (f.clear && w.has_heightfield) clear_lines.push_back(std::move(line));
      return f;
    };
    double best_stiffness = 0;
    for (const DroneLineAttempt& at : p_.lines)
      if (attempt(at).better && plan.rollout_clear) best_stiffness = at.stiffness;
    if (best_stiffness > 0) attempt({best_stiffness, p_.lines[0].accel_fraction, p_.tight_line_margin_m});
    // Over a heightfield each clear line is reshaped for time under the profile's own limits, at a
    // few clearances (the reshaped line runs at the friction limit, so the tracking needs room);
    // the rollout decides. Not only the fastest: a slower line may reshape into a faster one. The
    // reshaping times the line on the ground plane; the rollout flies it in 3D. (On flat worlds the
    // minimum-time flight moves the line freely and the reshaping gains nothing; the 3D flight's
    // rounds move it at most their ground trust region.)
    const GoalDisc goal{w.goal_ground(), goal_radius_in_plane_m(w, goal_altitude_m(w)) - p_.goal_inset_m};
    const MotionLimits lim{p_.vehicle.max_speed_mps, p_.lines[0].accel_fraction * p_.vehicle.max_accel_mps2};
    for (const Path2& base : clear_lines)
      for (const double margin : p_.reshape_margins_m) {
        const WallClearance reshape_walls(w, p_.vehicle.radius_m + margin);
        Path2 line = base;
        for (const MinimumTimeParams& pass : p_.reshape_passes)
          line = minimum_time_line(line, reshape_walls, goal, lim, pass);
        if (fly(line, p_.lines[0].accel_fraction).clear) break;  // the tightest clearance whose line flies clear
      }
    for (const DroneLineAttempt& at : p_.fallbacks)
      if (!plan.rollout_clear) attempt(at);
    if (plan.rollout_clear) fly_minimum_time(w, opt, best_flight, space, plan);
  }

  /// `flown`, the plan's fastest clear flight, optimised step by step under the exact model (in
  /// 3D over a heightfield); kept when its rollout is clear and faster.
  void fly_minimum_time(const World& w, const RaceOptions& opt, const PointMassMotion& flown, const FlightSpace& space,
                        DroneRacePlan& plan) const {
    ExactFlightParams prm;
    prm.max_speed_mps = p_.vehicle.max_speed_mps;
    prm.max_accel_mps2 = p_.vehicle.max_accel_mps2;
    PointMassMotion fast;
    if (w.has_heightfield) {
      // The sphere's bottom keeps p_.exact_ground_margin_m above the highest ground within its radius
      // plus a step's travel.
      const FlightFloor floor = [&](const GroundPoint& p, double reach_m) {
        return max_ground_in_disc_m(w, p, p_.vehicle.radius_m + p_.exact_ground_disc_margin_m + reach_m) +
               p_.vehicle.radius_m + p_.exact_ground_margin_m;
      };
      const FlightGoal finish{w.goal_ground(), w.goal_m.y(), w.goal_tolerance_m - p_.finish_inset_m};
      fast = minimum_time_flight_3d(flown, space.walls, floor, finish, prm);
    } else {
      // The finish by the 3D rule, from the release altitude.
      const GoalDisc finish{w.goal_ground(), goal_radius_in_plane_m(w, altitude_m(w)) - p_.finish_inset_m};
      fast = minimum_time_flight(flown, space.walls, finish, prm);
    }
    if (fast.steps() >= flown.steps()) return;
    TimedTrajectory traj = fast.trajectory();
    const Rollout r = rollout(w, p_.vehicle, traj, space, altitude_m(w), opt.give_up_s);
    if (!r.clear || !r.finished || r.time_s >= plan.predicted_time_s) return;
    plan.racing_line = fast.p_m;
    plan.trajectory = std::move(traj);
    plan.predicted_time_s = r.time_s;
  }

  DroneRacerParams p_;
  std::shared_ptr<const Vehicle> vehicle_;
};

}  // namespace

std::shared_ptr<const Racer> make_drone_racer(const DroneRacerParams& params) {
  return std::make_shared<DroneRacer>(params);
}

}  // namespace vehsim
