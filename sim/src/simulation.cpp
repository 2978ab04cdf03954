#include "vehsim/sim/simulation.hpp"

#include "vehsim/sim/physics_world.hpp"
#include "vehsim/worlds/ground.hpp"
#include "vehsim/worlds/track.hpp"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <stdexcept>

namespace vehsim {

namespace {

constexpr double kClimbHysteresisM = 0.1;  // rises smaller than this are not counted as climbing

/// FNV-1a 64-bit hash of every recorded number, fed one step at a time as the race records it
/// (the multiplications of a step overlap the physics of the next, instead of running in one
/// chain at the end).
class StepHash {
 public:
  void add(const StepRecord& s) {
    mix(s.t_s);
    for (int k = 0; k < 3; ++k) mix(s.p_m[k]), mix(s.v_mps[k]), mix(s.a_mps2[k]);
    mix(s.collisions);
  }
  /// As 16 hex digits.
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  void mix(double v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) h_ = (h_ ^ c) * 1099511628211ull;
  }
  std::uint64_t h_ = 1469598103934665603ull;
};

/// @throws std::invalid_argument for a give-up time that is not in (0, rules::kMaxGiveUpS].
void check_give_up(double give_up_s) {
  if (!(give_up_s > 0 && give_up_s <= rules::kMaxGiveUpS))
    throw std::invalid_argument("Simulation: give_up_s must be more than 0 and at most " +
                                std::to_string(rules::kMaxGiveUpS) + " s");
}

/// Every number of the command is finite.
bool finite(const Command& command) {
  if (const auto* d = std::get_if<DroneCommand>(&command))
    return d->accel_mps2.allFinite() && std::isfinite(d->accel_y_mps2);
  const CarCommand& c = std::get<CarCommand>(command);
  return std::isfinite(c.steering) && std::isfinite(c.accel) && std::isfinite(c.footbrake) &&
         std::isfinite(c.handbrake);
}

}  // namespace

struct Simulation::Impl {
  const World& world;
  SimulationOptions options;
  PhysicsWorld physics;
  std::unique_ptr<VehicleBody> body;
  std::vector<std::unique_ptr<StepMetric>> metrics;
  std::set<const btCollisionObject*> touching;
  RaceResult result;
  StepHash hash;  // of result.steps, as they are recorded
  Observation obs;
  std::optional<LapCounter> laps;  // a circuit's
  long lap_start_step = 0;
  long max_steps;
  double climb_anchor_m;  // the lowest altitude since the last counted rise, or its highest while rising
  bool rising = false;
  bool done = false;

  Impl(const World& w, const Vehicle& v, const SimulationOptions& o)
      : world((check_give_up(o.give_up_s), w)),
        options(o),
        physics(w),
        body(v.spawn(physics.dynamics(), w)),
        metrics(v.metrics()),
        max_steps(static_cast<long>(std::floor(o.give_up_s / rules::kStepS + 1e-9))) {
    result.world = w.name;
    result.vehicle = v.kind();
    if (w.is_circuit()) {
      laps.emplace(*w.track);
      result.laps = w.laps;
    }
    body->observe(obs);
    if (o.expected_duration_s > 0)
      result.steps.reserve(static_cast<std::size_t>(std::min(o.expected_duration_s, o.give_up_s) / rules::kStepS) + 2);
    result.steps.push_back({0.0, obs.position_m, obs.velocity_mps, {0, 0, 0}, 0, ground_under(obs.position_m)});
    hash.add(result.steps.back());
    result.min_ground_clearance_m = body->ground_clearance_m(world);
    climb_anchor_m = obs.position_m.y();
    done = max_steps <= 0;
  }

  double ground_under(const Eigen::Vector3d& p) const { return ground_height_m(world, {p.x(), p.z()}); }

  /// New wall and ground contacts of the last step: counted, and penalised when the race says so.
  int count_new_contacts() {
    auto now = physics.obstacles_touching(body->collision_object());
    int fresh = 0;
    for (const auto* wall : now) {
      if (touching.count(wall)) continue;
      ++fresh;
      if (options.collision_penalty) body->apply_collision_penalty();
    }
    touching = std::move(now);
    return fresh;
  }

  /// Appends the step, updates the maxima and tests the finish: the 3D goal tolerance, or on a
  /// circuit the laps' end.
  void record(const Eigen::Vector3d& v_before) {
    const Eigen::Vector3d p_before = result.steps.back().p_m;
    StepRecord rec;
    rec.t_s = obs.time_s;
    rec.p_m = obs.position_m;
    rec.v_mps = obs.velocity_mps;
    rec.a_mps2 = (obs.velocity_mps - v_before) / rules::kStepS;
    rec.collisions = result.collisions;
    rec.ground_y_m = ground_under(rec.p_m);
    result.steps.push_back(rec);
    hash.add(rec);
    update_ground_figures(rec.p_m.y());
    result.max_speed_mps = std::max(result.max_speed_mps, rec.v_mps.norm());
    result.max_accel_mps2 = std::max(result.max_accel_mps2, rec.a_mps2.norm());
    if (laps) {
      if (laps->step({p_before.x(), p_before.z()}, {rec.p_m.x(), rec.p_m.z()}, rec.t_s)) {
        // Counted in steps, so that each lap's time is a whole number of steps exactly.
        result.lap_times_s.push_back(rules::time_after(obs.step - lap_start_step));
        lap_start_step = obs.step;
        if (static_cast<int>(laps->laps()) >= world.laps) result.finished = true, result.race_time_s = rec.t_s;
      }
    } else if ((rec.p_m - world.goal_m).norm() < world.goal_tolerance_m) {
      result.finished = true;
      result.race_time_s = rec.t_s;
    }
  }

  /// Climb with hysteresis: a rise counts once it exceeds kClimbHysteresisM above the lowest
  /// point since the last counted rise, and goes on counting until a dip of that much.
  void update_ground_figures(double y_m) {
    if (rising ? y_m > climb_anchor_m : y_m > climb_anchor_m + kClimbHysteresisM) {
      result.climb_m += y_m - climb_anchor_m;
      climb_anchor_m = y_m;
      rising = true;
    } else if (rising ? y_m < climb_anchor_m - kClimbHysteresisM : y_m < climb_anchor_m) {
      climb_anchor_m = y_m;
      rising = false;
    }
    result.min_ground_clearance_m = std::min(result.min_ground_clearance_m, body->ground_clearance_m(world));
  }

  void step(const Command& command) {
    if (done) throw std::logic_error("Simulation::step called after the race ended");
    if (!finite(command)) {  // the vehicle leaves the race; nothing that is not finite reaches the physics
      result.retired = "the controller's command at step " + std::to_string(obs.step + 1) + " is not finite";
      done = true;
      return;
    }
    const Eigen::Vector3d v_before = obs.velocity_mps;
    body->apply(command);
    physics.step();
    const long k = obs.step + 1;
    const int fresh = count_new_contacts();
    obs.step = k;
    obs.time_s = rules::time_after(k);
    body->observe(obs);
    result.collisions += fresh;
    obs.collisions = result.collisions;
    for (int c = 0; c < fresh; ++c) result.collision_points_m.push_back(obs.position_m);
    if (options.stop_at_first_collision && result.collisions > 0) {
      done = true;
      return;
    }
    for (auto& m : metrics) m->update(result.steps, obs);
    record(v_before);
    result.retired = body->retired();
    done = result.finished || k >= max_steps || !result.retired.empty();
  }

  RaceResult finish(RaceResult r) const {
    if (!r.finished) r.race_time_s = options.give_up_s;
    for (const auto& m : metrics) r.metrics.push_back({m->name(), m->value()});
    r.trajectory_hash = hash.hex();
    return r;
  }
};

Simulation::Simulation(const World& world, const Vehicle& vehicle, const SimulationOptions& options)
    : impl_(std::make_unique<Impl>(world, vehicle, options)) {}
Simulation::~Simulation() = default;

const Observation& Simulation::observation() const { return impl_->obs; }
const Observation& Simulation::step(const Command& command) {
  impl_->step(command);
  return impl_->obs;
}
bool Simulation::done() const { return impl_->done; }
bool Simulation::finished() const { return impl_->result.finished; }
const std::string& Simulation::retired() const { return impl_->result.retired; }
RaceResult Simulation::result() const { return impl_->finish(impl_->result); }
RaceResult Simulation::take_result() {
  impl_->done = true;
  return impl_->finish(std::move(impl_->result));
}

RaceResult drive(const World& world, const Vehicle& vehicle, Controller& controller, const SimulationOptions& options) {
  Simulation sim(world, vehicle, options);
  while (!sim.done()) sim.step(controller.command(sim.observation()));
  return sim.take_result();
}

}  // namespace vehsim
