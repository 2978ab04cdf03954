// A plugin as a user writes one: a racer of its own, built from vehsim's public parts (the
// built-in drone's plan with a slower, simpler controller of its own).
#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/plugin.hpp"

#include <memory>

namespace {

using namespace vehsim;

/// Flies the built-in drone's timed trajectory with a softer PD and no feed-forward.
class SoftTracker final : public Controller {
 public:
  explicit SoftTracker(const TimedTrajectory* t) : t_(t) {}
  Command command(const Observation& o) override {
    const TrajectorySample ref = t_->sample(o.time_s);
    const GroundPoint p{o.position_m.x(), o.position_m.z()}, v{o.velocity_mps.x(), o.velocity_mps.z()};
    return DroneCommand{clip_norm(ref.a_mps2 + 16.0 * (ref.p_m - p) + 8.0 * (ref.v_mps - v), o.max_accel_mps2)};
  }

 private:
  const TimedTrajectory* t_;
};

class SoftDrone final : public Racer {
 public:
  std::string name() const override { return "test-soft-drone"; }
  std::string description() const override { return "built-in drone plan, plugin's own PD tracker"; }
  const Vehicle& vehicle() const override { return base_->vehicle(); }
  std::unique_ptr<RacePlan> plan(const World& w, const RaceOptions& o) const override { return base_->plan(w, o); }
  std::unique_ptr<Controller> controller(const World&, const RacePlan& p) const override {
    return std::make_unique<SoftTracker>(&p.trajectory);
  }

 private:
  std::shared_ptr<const Racer> base_ = make_drone_racer();
};

}  // namespace

VEHSIM_PLUGIN(registry) { registry.add(std::make_shared<SoftDrone>()); }
