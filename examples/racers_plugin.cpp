// Two racers of a user's own, registered by a plugin:
//   pd-drone      the built-in RRT* path, flown by a PD waypoint follower written here;
//   stanley-car   the built-in Hybrid A* path, driven by Stanley steering written here.
// Build against an installed vehsim (see CMakeLists.txt), then
//   vehsim racers --plugin ./libexample_racers.so
//   vehsim race --racer pd-drone --racer stanley-car --plugin ./libexample_racers.so
#include <vehsim/planners/planner.hpp>
#include <vehsim/sim/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

namespace {

using namespace vehsim;

// ---------------------------------------------------------------------------------------------
// pd-drone

constexpr double kDroneMarginsM[] = {1.5, 0.3};  // planning clearance beyond the radius, wide first
constexpr double kCornerDeviationM = 0.15;       // allowed overshoot at a corner
constexpr double kDroneBrakeMps2 = 6.0;          // braking toward a corner (keeps authority to steer)
constexpr double kVelocityGain = 6.0;            // 1/s, velocity error -> acceleration
constexpr double kCrossTrackGain = 6.0;          // 1/s^2, distance from the segment -> acceleration
constexpr double kSwitchM = 0.05;                // take the next segment this close to a waypoint
constexpr double kDroneLateralMps2 = 6.0;        // through a run of close waypoints (a curve)

/// Speed at which the drone may pass a waypoint turning by `turn_rad`: overshooting the corner
/// by at most kCornerDeviationM while braking at kDroneBrakeMps2.
double corner_speed_mps(double turn_rad, double v_max) {
  const double c = 1 - std::cos(turn_rad);
  return c < 1e-9 ? v_max : std::min(v_max, std::sqrt(2 * kDroneBrakeMps2 * kCornerDeviationM / c));
}

/// Flies a polyline waypoint by waypoint: a velocity of the allowed speed along the current
/// segment, a = kv (v_des - v) + kp (nearest point on the segment - p), clipped to the limit.
/// Each waypoint has a speed limit from its turn (corner_speed_mps) and from the curve it lies
/// on (v^2 = a_lat R, R = segment length / turn), lowered so the drone can brake from one to the
/// next; between waypoints v_des = sqrt(v_next^2 + 2 a_brake d).
class PdWaypointFollower final : public Controller {
 public:
  PdWaypointFollower(const Path2& path, const DroneParams& p) : path_(path), p_(p) {
    corner_mps_.assign(path_.size(), p.max_speed_mps);
    for (std::size_t k = 1; k + 1 < path_.size(); ++k) {
      const GroundPoint a = path_[k] - path_[k - 1], b = path_[k + 1] - path_[k];
      const double turn = std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
      const double radius_m = turn > 1e-9 ? std::min(a.norm(), b.norm()) / turn : 1e9;
      corner_mps_[k] = std::min(corner_speed_mps(turn, p.max_speed_mps), std::sqrt(kDroneLateralMps2 * radius_m));
    }
    for (std::size_t k = path_.size() - 1; k-- > 0;) {
      const double d = (path_[k + 1] - path_[k]).norm();
      corner_mps_[k] =
          std::min(corner_mps_[k], std::sqrt(corner_mps_[k + 1] * corner_mps_[k + 1] + 2 * kDroneBrakeMps2 * d));
    }
  }

  Command command(const Observation& o) override {
    const GroundPoint p{o.position_m.x(), o.position_m.z()}, v{o.velocity_mps.x(), o.velocity_mps.z()};
    while (seg_ + 2 < path_.size() && (path_[seg_ + 1] - p).norm() < kSwitchM) ++seg_;
    const GroundPoint a = path_[seg_], b = path_[seg_ + 1];
    const GroundPoint t = (b - a).normalized();
    const double along = std::clamp((p - a).dot(t), 0.0, (b - a).norm());
    const GroundPoint nearest = a + along * t;
    if (seg_ + 2 < path_.size() && along >= (b - a).norm() - 1e-9) ++seg_;  // passed the waypoint
    const double to_corner = (b - p).norm();
    const double v_corner = corner_mps_[seg_ + 1];
    const double v_des = std::min(p_.max_speed_mps, std::sqrt(v_corner * v_corner + 2 * kDroneBrakeMps2 * to_corner));
    const GroundPoint accel = kVelocityGain * (v_des * t - v) + kCrossTrackGain * (nearest - p);
    return DroneCommand{clip_norm(accel, o.max_accel_mps2)};
  }

 private:
  Path2 path_;
  DroneParams p_;
  std::vector<double> corner_mps_;
  std::size_t seg_ = 0;
};

class PdDrone final : public Racer {
 public:
  std::string name() const override { return "pd-drone"; }
  std::string description() const override { return "example: built-in RRT* path, PD waypoint follower"; }
  const Vehicle& vehicle() const override { return *vehicle_; }

  std::unique_ptr<RacePlan> plan(const World& w, const RaceOptions& opt) const override {
    auto plan = std::make_unique<RacePlan>();
    const RaceRegion region = race_region(w, vehicle());
    PathRequest req;
    req.world = &w;
    req.start = region.start;
    req.goal = {region.goal.centre_m, region.goal.radius_m - 0.05};
    req.budget = opt.planner_budget();
    req.seed = opt.seed;
    for (double margin_m : kDroneMarginsM) {
      const PlannedPath path = make_rrt_star_planner(drone_.radius_m, margin_m)->solve(req);
      plan->status = path.status;
      if (path.status != PlannerStatus::kExactSolution) continue;
      plan->path = plan->racing_line = path.points();
      plan->path_length_m = path.length_m;
      break;
    }
    return plan;
  }

  std::unique_ptr<Controller> controller(const World&, const RacePlan& plan) const override {
    return std::make_unique<PdWaypointFollower>(plan.path, drone_);
  }

 private:
  DroneParams drone_;
  std::shared_ptr<const Vehicle> vehicle_ = make_drone_vehicle(drone_);
};

// ---------------------------------------------------------------------------------------------
// stanley-car

constexpr double kCarMarginsM[] = {1.0, 0.6, 0.3};  // footprint margin of the search, wide first
constexpr double kStanleyGain = 2.5;                // 1/s: cross-track error -> steering
constexpr double kStanleySoftMps = 1.0;             // keeps the gain finite at standstill
constexpr double kCarTopMps = 14.0;
constexpr double kCarLateralMps2 = 3.0;      // curvature speed limit
constexpr double kCarBrakeMps2 = 4.0;        // planned deceleration toward slow stretches
constexpr double kSpeedGain = 0.5;           // pedal per m/s of speed error
constexpr double kCurvatureWindowM = 6.0;    // curvature taken over this much path ahead
constexpr double kPlannedSteerShare = 0.85;  // plan with less than full lock: steering left to correct with

/// Stanley steering (Hoffmann et al. 2007) on the front axle: delta = heading error +
/// atan(k e / (v + v_soft)), with a curvature- and braking-limited speed target held by a P
/// controller on the pedals. Forward paths only.
class StanleyController final : public Controller {
 public:
  StanleyController(std::vector<Pose2> rear_path, const CarParams& car) : car_(car) {
    // Front-axle path: the rear-axle poses moved one wheelbase along their heading.
    for (const Pose2& q : rear_path)
      path_.push_back({q.x_m + car.wheelbase_m() * std::cos(q.heading_rad),
                       q.z_m + car.wheelbase_m() * std::sin(q.heading_rad), q.heading_rad});
    speed_limit_.assign(path_.size(), kCarTopMps);
    for (std::size_t k = 0; k < path_.size(); ++k) speed_limit_[k] = std::min(kCarTopMps, curvature_speed(k));
    for (std::size_t k = path_.size() - 1; k-- > 0;) {  // brake in time for slow stretches
      const double ds = std::hypot(path_[k + 1].x_m - path_[k].x_m, path_[k + 1].z_m - path_[k].z_m);
      speed_limit_[k] =
          std::min(speed_limit_[k], std::sqrt(speed_limit_[k + 1] * speed_limit_[k + 1] + 2 * kCarBrakeMps2 * ds));
    }
  }

  Command command(const Observation& o) override {
    const Pose2 rear = car_.rear_axle_pose(o.position_m, o.heading_rad);
    const double fx = rear.x_m + car_.wheelbase_m() * std::cos(rear.heading_rad);
    const double fz = rear.z_m + car_.wheelbase_m() * std::sin(rear.heading_rad);
    const std::size_t end = std::min(path_.size(), index_ + 40);
    for (std::size_t k = index_; k < end; ++k)
      if (std::hypot(path_[k].x_m - fx, path_[k].z_m - fz) < std::hypot(path_[index_].x_m - fx, path_[index_].z_m - fz))
        index_ = k;
    const Pose2& ref = path_[index_];
    // Cross-track error, > 0 when the car is left of the path.
    const double e = -std::sin(ref.heading_rad) * (fx - ref.x_m) + std::cos(ref.heading_rad) * (fz - ref.z_m);
    const double heading_error = wrap_angle(ref.heading_rad - o.heading_rad);
    const double v = std::max(0.0, o.forward_speed_mps);
    const double delta = heading_error + std::atan2(-kStanleyGain * e, v + kStanleySoftMps);
    CarCommand c;
    c.steering = std::clamp(-delta / car_.max_steer_rad, -1.0, 1.0);  // the course's +1 is right
    const double u = kSpeedGain * (speed_limit_[index_] - o.forward_speed_mps);
    c.accel = std::clamp(u, 0.0, 1.0);
    c.footbrake = std::clamp(u, -1.0, 0.0);
    return c;
  }

 private:
  double curvature_speed(std::size_t k) const {
    std::size_t j = k;
    double s = 0;
    while (j + 1 < path_.size() && s < kCurvatureWindowM) {
      s += std::hypot(path_[j + 1].x_m - path_[j].x_m, path_[j + 1].z_m - path_[j].z_m);
      ++j;
    }
    if (s < 1e-6) return kCarTopMps;
    // Total turning over the window, so that an S-bend counts as much as a bend.
    double turning = 0;
    for (std::size_t i = k; i < j; ++i)
      turning += std::abs(wrap_angle(path_[i + 1].heading_rad - path_[i].heading_rad));
    const double kappa = turning / s;
    return kappa < 1e-6 ? kCarTopMps : std::sqrt(kCarLateralMps2 / kappa);
  }

  CarParams car_;
  std::vector<Pose2> path_;
  std::vector<double> speed_limit_;
  std::size_t index_ = 0;
};

/// The Stanley car's plan: the Hybrid A* rear-axle poses.
struct StanleyPlan : RacePlan {
  std::vector<Pose2> rear_axle;
};

class StanleyCar final : public TypedRacer<StanleyPlan> {
 public:
  std::string name() const override { return "stanley-car"; }
  std::string description() const override { return "example: built-in Hybrid A* path (forward), Stanley steering"; }
  const Vehicle& vehicle() const override { return *vehicle_; }

  std::unique_ptr<StanleyPlan> plan_for(const World& w, const RaceOptions&) const override {
    auto plan = std::make_unique<StanleyPlan>();
    const RaceRegion region = race_region(w, vehicle());
    PathRequest req;
    req.world = &w;
    req.start = region.start.ahead(car_.rear_wheel_z_m);  // the rear axle, which Hybrid A* plans
    req.goal = {region.goal.centre_m, region.goal.radius_m - 0.1};
    for (double margin_m : kCarMarginsM) {
      HybridAStarParams hp;
      hp.allow_reverse = false;
      hp.footprint_margin_m = margin_m;
      CarShape shape = car_.shape();
      shape.max_steer_rad *= kPlannedSteerShare;
      const PlannedPath path = make_hybrid_a_star_planner(shape, hp)->solve(req);
      if (path.status != PlannerStatus::kExactSolution) continue;
      plan->rear_axle = path.poses;
      plan->path = plan->racing_line = path.points();
      plan->path_length_m = path.length_m;
      return plan;
    }
    throw PlanningFailed(PlannerStatus::kNoSolution, "no forward Hybrid A* path at any margin");
  }

  std::unique_ptr<Controller> controller_for(const World&, const StanleyPlan& plan) const override {
    return std::make_unique<StanleyController>(plan.rear_axle, car_);
  }

 private:
  CarParams car_;
  std::shared_ptr<const Vehicle> vehicle_ = make_car_vehicle(car_);
};

}  // namespace

VEHSIM_PLUGIN(registry) {
  registry.add(std::make_shared<PdDrone>());
  registry.add(std::make_shared<StanleyCar>());
}
