// The built-in car racer: Hybrid A*, smoothed stretches, speed profile, verified by driving.
#include "vehsim/core/geometry.hpp"
#include "vehsim/core/parallel.hpp"
#include "vehsim/planners/closed_line.hpp"
#include "vehsim/planners/hybrid_a_star.hpp"
#include "vehsim/planners/trajectory.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/worlds/chassis.hpp"
#include "vehsim/worlds/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <span>
#include <utility>

namespace vehsim {

namespace {

/// The speed the suspension allows at each point of a line driven in direction `dir` over a
/// heightfield (CarRacerParams::rough_speed_mps), within `cap_mps` where given.
std::vector<double> rough_caps(const World& w, const Path2& line, int dir, std::span<const double> cap_mps,
                               const CarRacerParams& p) {
  std::vector<double> caps(cap_mps.begin(), cap_mps.end());
  caps.resize(line.size(), std::numeric_limits<double>::infinity());
  const CarUnderbody body = p.vehicle.underbody();
  for (std::size_t i = 0; i < line.size(); ++i) {
    const GroundPoint d = path_tangent(line, i);
    const double heading = std::atan2(d.y(), d.x()) + (dir < 0 ? M_PI : 0.0);
    const double reserve_m = chassis_fit(w, body, {line[i].x(), line[i].y(), heading}).clearance_m - p.rough_keep_m;
    if (reserve_m < body.suspension_travel_m)
      caps[i] = std::min(caps[i], p.rough_speed_mps * std::max(reserve_m, 0.0) / body.suspension_travel_m);
  }
  return caps;
}

/// Reference for one drive direction: positions with headings along the motion, and speeds
/// (with the grade and crests of the ground under the line, and what the suspension absorbs,
/// over a heightfield). `cap_mps` caps the profile's speeds point by point (before the scale),
/// where given.
void append_segment(const World& w, const Path2& line, int dir, const MotionLimits& lim, bool stop_at_end, double scale,
                    std::span<const double> cap_mps, const CarRacerParams& p, std::vector<CarReference>& out) {
  if (line.size() < 2) return;
  std::optional<GroundProfile> ground;
  std::vector<double> caps;
  if (w.has_heightfield) {
    ground = ground_profile(w, line, p.profile_baseline_m);
    caps = rough_caps(w, line, dir, cap_mps, p);
    cap_mps = caps;
  }
  const TimedTrajectory t = time_parameterize(line, lim, 0.0, stop_at_end ? std::optional<double>(0.0) : std::nullopt,
                                              ground ? &*ground : nullptr, cap_mps);
  const auto& k = t.knots();
  for (std::size_t i = 0; i < k.size(); ++i) {
    const GroundPoint d = k[std::min(i + 1, k.size() - 1)].p_m - k[i == 0 ? 0 : i - 1].p_m;
    double heading = std::atan2(d.y(), d.x());
    if (dir < 0) heading = wrap_angle(heading + M_PI);  // the car faces away from its motion
    const double v = k[i].v_mps.norm();
    const double v_next = k[std::min(i + 1, k.size() - 1)].v_mps.norm();
    const double ds = (k[std::min(i + 1, k.size() - 1)].p_m - k[i].p_m).norm();
    const double a = ds > 0 ? (v_next * v_next - v * v) / (2 * ds) : 0.0;
    const double grade = ground ? ground->grade[i] : 0.0;
    out.push_back({{k[i].p_m.x(), k[i].p_m.y(), heading}, dir, scale * v, scale * scale * a, grade});
  }
}

/// Time the reference takes at its planned speeds: each step at the mean of its ends' speeds.
double reference_duration_s(const std::vector<CarReference>& ref, double creep_mps) {
  double t = 0;
  for (std::size_t k = 1; k < ref.size(); ++k) {
    const double ds = std::hypot(ref[k].pose.x_m - ref[k - 1].pose.x_m, ref[k].pose.z_m - ref[k - 1].pose.z_m);
    t += ds / std::max(creep_mps, 0.5 * (ref[k].speed_mps + ref[k - 1].speed_mps));
  }
  return t;
}

/// Every pose of the line, with its heading from the tangent, keeps the footprint clear. The
/// ends are the planner's own poses (smoothing pins them), checked there with their own heading.
bool footprint_clear(const Path2& line, int dir, const HybridAStar& planner) {
  for (std::size_t i = 1; i + 1 < line.size(); ++i) {
    const GroundPoint d = path_tangent(line, i);
    double heading = std::atan2(d.y(), d.x());
    if (dir < 0) heading += M_PI;
    if (!planner.pose_free({line[i].x(), line[i].y(), heading})) return false;
  }
  return true;
}

/// Smooths a forward segment as the path of the rear axle with a disc of the car's half width;
/// the footprint check afterwards catches corners this cuts too tightly.
Path2 smooth_rear(const Path2& rear, const HybridAStar& planner, const World& w, double margin_m, double pin_m,
                  const CarRacerParams& p) {
  const double r = planner.car().width_m / 2 + margin_m;
  const WallClearance smooth_walls(w, r), verify_walls(w, r - margin_m / 2);
  RacingLineParams lp = p.line_fairing;
  lp.clearance_m = r;
  lp.last_clearance_m = r - p.last_step_give_share * margin_m;
  lp.pin_start_m = pin_m;
  return smooth_racing_line(rear, smooth_walls, verify_walls, lp);
}

/// Smooths a forward segment as the path of the body centre, whose covering disc (radius: half
/// the body's diagonal) keeps the whole footprint clear, then maps it back to the rear axle.
Path2 smooth_forward(const Path2& rear, const HybridAStar& planner, const World& w, double margin_m, double pin_m,
                     const CarRacerParams& p) {
  const CarShape& car = planner.car();
  const double cover_m = car.cover_radius_m();
  const WallClearance smooth_walls(w, cover_m + margin_m), verify_walls(w, cover_m + margin_m / 2);
  RacingLineParams lp = p.line_fairing;
  lp.clearance_m = cover_m + margin_m;
  lp.last_clearance_m = cover_m + (1 - p.last_step_give_share) * margin_m;
  lp.pin_start_m = pin_m;
  const Path2 smooth =
      smooth_racing_line(shifted_along_tangent(rear, car.rear_axle_to_centre_m), smooth_walls, verify_walls, lp);
  if (smooth.size() < 2) return {};
  return shifted_along_tangent(smooth, -car.rear_axle_to_centre_m);
}

/// One drive-direction stretch of the route: its (maybe smoothed) line, direction, whether a
/// cusp follows (the car must stop at its end), and the speed caps a verifying drive has put on
/// its points (of the unscaled profile; empty: none).
struct Stretch {
  Path2 line;
  int direction;
  bool stop_at_end;
  std::vector<double> cap_mps{};
  bool operator==(const Stretch&) const = default;
};

/// Smoothing pins only a line's ends, so a smoothed line may leave the start in a direction the
/// car does not face, and it cannot turn on the spot. Where the line's chord to its point
/// `look_m` along points more than `slack_rad` off the start heading, the search's own start
/// turn (until its heading has turned that far, less the slack) is pinned and the rest smoothed again.
/// The length of the search's start turn that the first stretch keeps (0: none); `path` is the
/// search's, `last` the index of the stretch's last point, `smooth` the stretch smoothed alone.
double start_turn_m(const std::vector<CarPathPoint>& path, std::size_t last, const Path2& smooth, double look_m,
                    double slack_rad) {
  double along = 0;
  std::size_t j = 1;
  for (; j + 1 < smooth.size(); ++j) {
    along += (smooth[j] - smooth[j - 1]).norm();
    if (along >= look_m) break;
  }
  const GroundPoint d = smooth[j] - smooth[0];
  const double h0 = path[0].pose.heading_rad;
  const double away = std::abs(wrap_angle(std::atan2(d.y(), d.x()) - h0));
  if (away <= slack_rad) return 0.0;
  double turned = 0, arc = 0;
  for (std::size_t k = 1; k <= last; ++k) {
    turned += wrap_angle(path[k].pose.heading_rad - path[k - 1].pose.heading_rad);
    arc += std::hypot(path[k].pose.x_m - path[k - 1].pose.x_m, path[k].pose.z_m - path[k - 1].pose.z_m);
    if (std::abs(turned) >= away - slack_rad) break;
  }
  return arc;
}

/// The route's stretches under one line choice; they do not depend on the speed scale.
std::vector<Stretch> build_stretches(const HybridAStarResult& search, const HybridAStar& planner, const World& w,
                                     CarLineChoice choice, const CarRacerParams& p) {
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
    if (dir > 0 && raw.size() > 20 && choice.how != CarSmoothing::kNone) {
      auto smoothed = [&](double pin_m) {
        return choice.how == CarSmoothing::kRearAxle ? smooth_rear(raw, planner, w, choice.margin_m, pin_m, p)
                                                     : smooth_forward(raw, planner, w, choice.margin_m, pin_m, p);
      };
      Path2 smooth = smoothed(0.0);
      if (a == 0 && smooth.size() >= 2)
        if (const double pin_m = start_turn_m(path, b, smooth, p.start_look_m, p.start_slack_rad); pin_m > 0)
          if (Path2 pinned = smoothed(pin_m); pinned.size() >= 2) smooth = std::move(pinned);
      if (smooth.size() >= 2 && footprint_clear(smooth, dir, planner)) line = std::move(smooth);
    }
    if (line.size() >= 2) out.push_back({std::move(line), dir, b + 1 < path.size()});
    a = b + 1;
  }
  return out;
}

/// Speed-profiled reference along the stretches, speeds scaled by `scale`.
std::vector<CarReference> build_reference(const World& w, const std::vector<Stretch>& stretches, double scale,
                                          const CarRacerParams& p) {
  std::vector<CarReference> ref;
  for (const Stretch& st : stretches) {
    Path2 full = st.line;
    if (!ref.empty()) full.front() = {ref.back().pose.x_m, ref.back().pose.z_m};  // join at the cusp
    std::vector<CarReference> seg;
    append_segment(w, full, st.direction, st.direction > 0 ? p.forward_limits : p.reverse_limits, st.stop_at_end, scale,
                   st.cap_mps, p, seg);
    ref.insert(ref.end(), seg.begin() + (ref.empty() ? 0 : 1), seg.end());
  }
  return ref;
}

/// Where a point of the stretches lies in their reference (build_reference): stretch s's point j.
struct StretchPoint {
  std::size_t stretch = 0, point = 0, reference_index = 0;
};

/// The point of the stretches nearest `p`. Stretch 0's point j is the reference's point j; a later
/// stretch's point 0 is its cusp, the previous stretch's last point, and is not repeated.
StretchPoint nearest_point(const std::vector<Stretch>& stretches, const GroundPoint& p) {
  StretchPoint best;
  double best_m = std::numeric_limits<double>::infinity();
  std::size_t first = 0;  // reference index of the stretch's point 0
  for (std::size_t s = 0; s < stretches.size(); ++s) {
    const Path2& line = stretches[s].line;
    for (std::size_t j = 0; j < line.size(); ++j)
      if (const double d = (line[j] - p).norm(); d < best_m) best_m = d, best = {s, j, first + j};
    first += line.size() - 1;
  }
  return best;
}

/// A verifying drive that touches a wall at the body position `hit_m` slows the line there
/// instead of the whole line: the points of a forward stretch from slow_back_m behind the nearest
/// point to slow_ahead_m ahead of it are capped at slow_share of the speed the reference asked
/// there (the profile then brakes into the cap). Returns whether a speed was lowered.
bool slow_down_at(std::vector<Stretch>& stretches, const std::vector<CarReference>& ref, double scale,
                  const GroundPoint& hit_m, const CarRacerParams& p) {
  const StretchPoint at = nearest_point(stretches, hit_m);
  Stretch& st = stretches[at.stretch];
  if (st.direction < 0) return false;
  const Path2& line = st.line;
  if (st.cap_mps.empty()) st.cap_mps.assign(line.size(), std::numeric_limits<double>::infinity());
  bool lowered = false;
  auto cap = [&](std::size_t j) {
    const std::size_t k = at.reference_index - at.point + j;
    const double v = p.slow_share * ref[std::min(k, ref.size() - 1)].speed_mps / scale;
    if (v < st.cap_mps[j]) st.cap_mps[j] = v, lowered = true;
  };
  double behind_m = 0;
  for (std::size_t j = at.point; j-- > 0 && behind_m <= p.slow_back_m;) {
    behind_m += (line[j + 1] - line[j]).norm();
    if (behind_m <= p.slow_back_m) cap(j);
  }
  double ahead_m = 0;
  for (std::size_t j = at.point; j < line.size() && ahead_m <= p.slow_ahead_m; ++j) {
    cap(j);
    if (j + 1 < line.size()) ahead_m += (line[j + 1] - line[j]).norm();
  }
  return lowered;
}

/// The coarse one of the two Hybrid A* resolutions each plan searches (the other is the default:
/// 0.5 m, 3.3 m primitives), as two resolutions find different routes: a coarse one may avoid a
/// short reversal a fine one takes, and the other way round. Its route is driven first, as it
/// most often wins, and the default route's drives are then held to beat it (Route::to_beat_s).
HybridAStarParams coarse_search() {
  HybridAStarParams p;
  p.xy_resolution_m = 1.0;
  p.primitive_length_m = 2.2;
  return p;
}

class CarRacer final : public TypedRacer<CarRacePlan> {
 public:
  explicit CarRacer(const CarRacerParams& p) : p_(p), vehicle_(make_car_vehicle(p.vehicle)) {}
  std::string name() const override { return "car"; }
  std::string description() const override {
    return "course car: Hybrid A*, smoothed line and speed profile verified in Bullet, pure pursuit";
  }
  const Vehicle& vehicle() const override { return *vehicle_; }
  std::vector<OptionSpec> params() const override { return car_racer_param_specs(); }

  /// Each route's lines are driven in the simulator at falling speed scales, and the fastest run
  /// that finishes without touching a wall wins. The routes' searches and lines, independent of
  /// each other, are made at once on up to opt.planner_threads threads; their drives then follow
  /// one after the other, each route against the fastest clean drive of those before it
  /// (Route::to_beat_s). The plan does not depend on the number of threads.
  std::unique_ptr<CarRacePlan> plan_for(const World& w, const RaceOptions& opt) const override {
    if (!opt.racer_params.empty()) {  // a racer of these parameters plans it
      RaceOptions own = opt;
      own.racer_params.clear();
      return CarRacer(with_params(p_, opt.racer_params)).plan_for(w, own);
    }
    if (w.is_circuit()) return std::make_unique<CarRacePlan>(circuit_plan(w, opt));
    const HybridAStarParams searches[] = {coarse_search(), HybridAStarParams{}};
    const int threads = opt.planner_threads > 0 ? opt.planner_threads : hardware_jobs();
    std::vector<RouteLines> lines = parallel_map<RouteLines>(
        std::size(searches), threads, [&](std::size_t k) { return route_lines(w, searches[k]); });
    std::vector<Route> routes(std::size(searches));
    for (std::size_t k = 0; k < routes.size(); ++k) {
      for (std::size_t j = 0; j < k; ++j)
        if (routes[j].best_s < routes[k].to_beat_s)
          routes[k].to_beat_s = routes[j].best_s, routes[k].to_beat_reference_s = routes[j].best_reference_s;
      drive_route(w, opt, lines[k], routes[k]);
    }
    // As if raced one after the other: a later route wins when the earlier drove nothing, or
    // when it drove clean strictly faster.
    std::size_t pick = 0;
    for (std::size_t k = 1; k < routes.size(); ++k)
      if (!routes[pick].solved || (routes[k].solved && routes[k].best_s < routes[pick].best_s)) pick = k;
    auto best = std::make_unique<CarRacePlan>(std::move(routes[pick].plan));
    if (!routes[pick].solved) {
      best->failure = failure_reason(best->status) + best->failure;
    } else if (!best->verified) {
      // Every line at every speed touched a wall (or the ground) when driven: the race would, too.
      best->status = PlannerStatus::kNotDrivable;
      int drives = 0;
      for (const Route& r : routes) drives += r.drives;
      best->failure = undrivable_reason(drives, "the routes found");
    }
    return best;
  }

  /// car_racer_line_plan(): the route's drives on one given forward line.
  CarRacePlan line_plan(const World& w, const RaceOptions& opt, const Path2& rear_line) const {
    RouteLines r;
    const bool finite =
        std::all_of(rear_line.begin(), rear_line.end(), [](const GroundPoint& p) { return p.allFinite(); });
    r.found = rear_line.size() >= 2 && finite;
    r.trial.status = r.found ? PlannerStatus::kExactSolution : PlannerStatus::kNoSolution;
    if (!r.found)
      r.trial.failure = finite ? "the line has fewer than two points" : "the line has a point that is not finite";
    r.trial.path = rear_line;
    r.trial.path_length_m = path_length_m(rear_line);
    if (r.found) r.lines.push_back({Stretch{rear_line, 1, false}});
    Route c;
    drive_route(w, opt, r, c);
    if (c.solved && !c.plan.verified) {
      c.plan.status = PlannerStatus::kNotDrivable;
      c.plan.failure = undrivable_reason(c.drives, "the line");
    }
    return std::move(c.plan);
  }

  /// A circuit's race: the laps of its minimum-curvature line, driven as line_plan() drives one
  /// with the circuit's profile.
  CarRacePlan circuit_plan(const World& w, const RaceOptions& opt) const {
    const CircuitLineParams& c = p_.circuit;
    const Path2 loop =
        circuit_loop(*w.track, w.walls, p_.vehicle.half_width_m() + c.margin_m, c.spacing_m, c.length_weight);
    const Path2 rear = shifted_along_tangent(laps_line(loop, w.laps, c.run_through_m), p_.vehicle.rear_wheel_z_m);
    CarRacerParams fast = p_;
    fast.forward_limits = p_.circuit_limits;
    return CarRacer(fast).line_plan(w, opt, rear);
  }

  std::unique_ptr<Controller> controller_for(const World&, const CarRacePlan& plan) const override {
    return std::make_unique<CarTrackingController>(&plan.reference, p_.vehicle, p_.tracking);
  }

 private:
  /// One route's outcome: its best plan, the time of its fastest clean drive, whether it drove.
  struct Route {
    CarRacePlan plan;
    double best_s = std::numeric_limits<double>::infinity();
    double best_reference_s = std::numeric_limits<double>::infinity();  ///< that drive's reference_duration_s
    /// The fastest clean drive of the routes before, and its reference_duration_s. A route wins
    /// only strictly faster, so a drive still on the course at that time is stopped there, and a
    /// reference as long as that drive's is not driven (as a line slowed that far is not).
    double to_beat_s = std::numeric_limits<double>::infinity();
    double to_beat_reference_s = std::numeric_limits<double>::infinity();
    bool solved = false;
    int drives = 0;         ///< verifying drives made
    int slowed_drives = 0;  ///< of them, drives of a line slowed where it touched
  };

  /// Rear-axle start pose (heading +z) and the goal disc for the body centre.
  Pose2 start_pose(const World& w) const {
    return {w.start_m.x(), w.start_m.z() + p_.vehicle.rear_wheel_z_m, M_PI / 2};
  }
  GoalDisc goal(const World& w) const {
    return {w.goal_ground(),
            goal_radius_in_plane_m(w, height_at_goal_m(w, vehicle_->ride_height_m())) - p_.goal_inset_m};
  }

  /// A route's search and the lines made from it: what its drives need, and nothing another
  /// route's drives change.
  struct RouteLines {
    CarRacePlan trial;  ///< the search described (describe_search)
    bool found = false;
    std::vector<std::vector<Stretch>> lines;
  };

  /// Searches a route with `hp` and makes its lines: one set of stretches per line choice. A
  /// choice whose smoothing failed falls back to the search's own path, which another choice may
  /// have given already: the same line drives the same way, so it is kept once.
  RouteLines route_lines(const World& w, const HybridAStarParams& hp) const {
    HybridAStar planner(w, p_.vehicle.shape(), hp);
    RouteLines out;
    const HybridAStarResult search = planner.solve(start_pose(w), goal(w));
    describe_search(search, out.trial);
    out.found = search.status == PlannerStatus::kExactSolution;
    if (!out.found) {
      out.trial.failure = where_stopped(search);
      return out;
    }
    for (const CarLineChoice& choice : p_.line_choices) {
      std::vector<Stretch> stretches = build_stretches(search, planner, w, choice, p_);
      if (std::find(out.lines.begin(), out.lines.end(), stretches) == out.lines.end())
        out.lines.push_back(std::move(stretches));
    }
    return out;
  }

  /// Drives the route's lines at falling speed scales until a scale drives one clean.
  void drive_route(const World& w, const RaceOptions& opt, RouteLines& r, Route& c) const {
    if (!r.found) {
      if (!c.solved) c.plan = r.trial;
      return;
    }
    for (double scale : p_.speed_scales)
      if (drive_lines(w, opt, r.lines, scale, r.trial, c)) break;
  }

  /// Drives every line at `scale`: first each as it is, then each that touched a wall slowed
  /// where it touched (so that the slowing knows the fastest clean drive at this scale). Returns
  /// whether a drive was clean.
  bool drive_lines(const World& w, const RaceOptions& opt, const std::vector<std::vector<Stretch>>& lines, double scale,
                   CarRacePlan& trial, Route& c) const {
    bool clean = false;
    struct Touched {
      std::size_t line;
      GroundPoint hit_m;
      std::vector<CarReference> reference;  ///< the one driven
    };
    std::vector<Touched> touched;
    trial.speed_scale = scale;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      trial.reference = build_reference(w, lines[k], scale, p_);
      if (reference_duration_s(trial.reference, p_.creep_mps) >= c.to_beat_reference_s) continue;
      std::optional<GroundPoint> hit;
      if (keep_if_faster(w, opt, trial, c, hit))
        clean = true;
      else if (hit)
        touched.push_back({k, *hit, std::move(trial.reference)});
    }
    for (Touched& t : touched) {
      trial.reference = std::move(t.reference);
      clean = drive_slowed(w, opt, lines[t.line], t.hit_m, scale, trial, c) || clean;
    }
    return clean;
  }

  /// Drives a line that touched a wall at `hit` again (trial.reference: the reference it touched
  /// on), slowed where it touched each time (slow_down_drives times at most, and within the
  /// route's slowed_drives_per_route). Returns whether a drive was clean.
  bool drive_slowed(const World& w, const RaceOptions& opt, std::vector<Stretch> stretches, GroundPoint hit,
                    double scale, CarRacePlan& trial, Route& c) const {
    trial.speed_scale = scale;
    for (int k = 0; k < p_.slow_down_drives && c.slowed_drives < p_.slowed_drives_per_route; ++k) {
      // Slowing only lengthens the reference: one already as long as the fastest clean drive's
      // is not slowed further (it is not expected to drive faster than that drive).
      if (reference_duration_s(trial.reference, p_.creep_mps) >= std::min(c.best_reference_s, c.to_beat_reference_s))
        return false;
      if (!slow_down_at(stretches, trial.reference, scale, hit, p_)) return false;
      ++c.slowed_drives;
      trial.reference = build_reference(w, stretches, scale, p_);
      std::optional<GroundPoint> next;
      if (keep_if_faster(w, opt, trial, c, next)) return true;
      if (!next) return false;
      hit = *next;
    }
    return false;
  }

  /// Why no route was found, when Racer::check has proved a way as wide as the car's body: the
  /// way needs turns the car cannot make (every pose the search reaches explored), or more
  /// manoeuvring than the search's budget. Other failures keep their status's wording.
  std::string failure_reason(PlannerStatus status) const {
    const CarShape car = p_.vehicle.shape();
    const char* what = nullptr;
    if (status == PlannerStatus::kNoSolution)
      what = "every pose its search can reach was explored";
    else if (status == PlannerStatus::kBudgetSpent)
      what = "its search budget was spent";
    else if (status == PlannerStatus::kInvalidGoal)
      return "no way over the ground that the car's body clears joins the start to the goal region";
    else
      return {};
    char why[320];
    std::snprintf(why, sizeof why,
                  "a way as wide as the car exists, but no way to steer the car (%.1f m x %.1f m, turning radius "
                  "%.1f m) through it: %s",
                  car.length_m, car.width_m, car.min_turn_radius_m(), what);
    return why;
  }

  /// Where a search that found no path was stopped ("" when it explored nothing), to follow
  /// failure_reason().
  static std::string where_stopped(const HybridAStarResult& search) {
    if (!search.nearest_m.allFinite()) return {};
    char where[200];
    int n = std::snprintf(where, sizeof where, "; it came nearest the goal at (%.1f, %.1f)", search.nearest_m.x(),
                          search.nearest_m.y());
    if (search.grounded_m.allFinite())
      std::snprintf(where + n, sizeof where - n, ", where the chassis would come down on the ground at (%.1f, %.1f)",
                    search.grounded_m.x(), search.grounded_m.y());
    return where;
  }

  /// Why `what` (the routes found, or a line) cannot be raced: every one of its `drives` touched
  /// a wall or the ground.
  std::string undrivable_reason(int drives, const char* what) const {
    char why[240];
    std::snprintf(why, sizeof why,
                  "the car touched a wall or the ground on every one of its %d simulated drives of %s (every line at "
                  "every speed scale down to %.2f)",
                  drives, what, p_.speed_scales.empty() ? 1.0 : p_.speed_scales.back());
    return why;
  }

  static void describe_search(const HybridAStarResult& search, CarRacePlan& plan) {
    plan.status = search.status;
    plan.path_length_m = search.length_m;
    plan.expansions = search.expansions;
    plan.path.clear();
    for (const CarPathPoint& p : search.path) plan.path.push_back({p.pose.x_m, p.pose.z_m});
  }

  /// Drives `trial` until its first wall contact (its body's position then in `hit`); keeps it
  /// when it is the fastest clean run yet (or the first solved route at all). Returns whether it
  /// drove clean. A drive still on the course at the fastest clean time yet is stopped there: it
  /// can no longer be kept, and the scale it is driven at has a clean drive already (the ladder
  /// stops at the first such scale).
  bool keep_if_faster(const World& w, const RaceOptions& opt, CarRacePlan& trial, Route& c,
                      std::optional<GroundPoint>& hit) const {
    SimulationOptions so = opt.simulation(w);
    so.stop_at_first_collision = true;
    so.give_up_s = std::min(
        {so.give_up_s, c.best_s, c.to_beat_s,
         p_.verify_overrun_factor * reference_duration_s(trial.reference, p_.creep_mps) + p_.verify_overrun_s});
    if (!trial.trajectory.empty()) so.expected_duration_s = trial.trajectory.duration_s();
    CarTrackingController ctrl(&trial.reference, p_.vehicle, p_.tracking);
    const RaceResult r = drive(w, *vehicle_, ctrl, so);
    ++c.drives;
    // Clean: no wall touched, and the chassis never down on the ground (over a heightfield the
    // suspension bottoms out in a dip taken too fast, which counts as no collision).
    const bool clean = r.finished && r.collisions == 0 && r.min_ground_clearance_m > 0;
    if (!r.collision_points_m.empty()) hit = GroundPoint(r.collision_points_m[0].x(), r.collision_points_m[0].z());
    if ((clean && r.race_time_s < c.best_s) || !c.solved) {
      if (clean) c.best_s = r.race_time_s, c.best_reference_s = reference_duration_s(trial.reference, p_.creep_mps);
      c.plan = trial;
      c.plan.reference_s = reference_duration_s(trial.reference, p_.creep_mps);
      c.plan.verified = clean;
      c.plan.racing_line.clear();
      for (const CarReference& ref : trial.reference) c.plan.racing_line.push_back({ref.pose.x_m, ref.pose.z_m});
      c.solved = true;
    }
    return clean;
  }

  CarRacerParams p_;
  std::shared_ptr<const Vehicle> vehicle_;
};

}  // namespace

std::shared_ptr<const Racer> make_car_racer(const CarRacerParams& params) { return std::make_shared<CarRacer>(params); }

CarRacePlan car_racer_line_plan(const World& w, const Path2& rear_line, const RaceOptions& opt,
                                const CarRacerParams& params) {
  RaceOptions own = opt;  // the racer parameters are the racer's, with those of `opt` over them
  own.racer_params.clear();
  return CarRacer(with_params(params, opt.racer_params)).line_plan(w, own, rear_line);
}

}  // namespace vehsim
