// Racers that misbehave, one way each, for the tests that a misbehaving racer costs only its own
// run: each plans like the built-in drone and then does one thing wrong.
#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/plugin.hpp"

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

namespace {

using namespace vehsim;

enum class Fault {
  kThrowInPlan,
  kThrowIntInPlan,
  kNullController,
  kNanPlan,
  kNanCommand,
  kInfCommand,
  kThrowInCommand,
  kCrashInPlan,
  kExitInPlan,
  kHugePlan,
  kLongMessage
};

/// The built-in drone's tracking, but from the command for step kFaultStep + 1 on (the
/// observation after step kFaultStep) the controller's fault.
class FaultyController final : public Controller {
 public:
  FaultyController(std::unique_ptr<Controller> inner, Fault fault) : inner_(std::move(inner)), fault_(fault) {}
  Command command(const Observation& o) override {
    if (o.step >= kFaultStep) {
      if (fault_ == Fault::kNanCommand) return DroneCommand{{NAN, 0.0}};
      if (fault_ == Fault::kInfCommand) return DroneCommand{{0.0, INFINITY}};
      if (fault_ == Fault::kThrowInCommand) throw std::runtime_error("command exploded");
    }
    return inner_->command(o);
  }

 private:
  static constexpr long kFaultStep = 10;
  std::unique_ptr<Controller> inner_;
  Fault fault_;
};

class EvilRacer final : public Racer {
 public:
  EvilRacer(std::string name, Fault fault) : name_(std::move(name)), fault_(fault) {}
  std::string name() const override { return name_; }
  std::string description() const override { return "test: misbehaves on purpose"; }
  const Vehicle& vehicle() const override { return base_->vehicle(); }
  std::unique_ptr<RacePlan> plan(const World& w, const RaceOptions& o) const override {
    if (fault_ == Fault::kThrowInPlan) throw std::runtime_error("plan exploded");
    if (fault_ == Fault::kThrowIntInPlan) throw 42;
    if (fault_ == Fault::kCrashInPlan) std::raise(SIGKILL);  // as a segfault would, without a sanitizer's report
    if (fault_ == Fault::kExitInPlan) std::exit(0);
    if (fault_ == Fault::kLongMessage) throw std::runtime_error("a\nmessage " + std::string(10 << 20, 'x'));
    std::unique_ptr<RacePlan> plan = base_->plan(w, o);
    if (fault_ == Fault::kNanPlan) plan->racing_line.push_back({NAN, 1.0});
    if (fault_ == Fault::kHugePlan) plan->path.resize(kMaxPlanPoints + 1, plan->path.back());
    return plan;
  }
  std::unique_ptr<Controller> controller(const World& w, const RacePlan& p) const override {
    if (fault_ == Fault::kNullController) return nullptr;
    return std::make_unique<FaultyController>(base_->controller(w, p), fault_);
  }

 private:
  std::string name_;
  Fault fault_;
  std::shared_ptr<const Racer> base_ = make_drone_racer();
};

/// The built-in drone's vehicle, stating half its real limits: its races beat their "bound".
class UnderstatedDrone final : public Vehicle {
 public:
  explicit UnderstatedDrone(const Vehicle& real) : real_(real) {}
  VehicleKind kind() const override { return real_.kind(); }
  double footprint_radius_m() const override { return real_.footprint_radius_m(); }
  double ride_height_m() const override { return real_.ride_height_m(); }
  VehicleLimits vehicle_limits() const override {
    VehicleLimits m = real_.vehicle_limits();
    m.max_speed_mps /= 2, m.max_drive_accel_mps2 /= 2;
    return m;
  }
  std::unique_ptr<VehicleBody> spawn(btDiscreteDynamicsWorld& physics, const World& w) const override {
    return real_.spawn(physics, w);
  }

 private:
  const Vehicle& real_;
};

/// The built-in drone on a vehicle that understates its limits.
class UnderstatingRacer final : public Racer {
 public:
  std::string name() const override { return "evil-understated-limits"; }
  std::string description() const override { return "test: states half its drone's limits"; }
  const Vehicle& vehicle() const override { return vehicle_; }
  std::unique_ptr<RacePlan> plan(const World& w, const RaceOptions& o) const override { return base_->plan(w, o); }
  std::unique_ptr<Controller> controller(const World& w, const RacePlan& p) const override {
    return base_->controller(w, p);
  }

 private:
  std::shared_ptr<const Racer> base_ = make_drone_racer();
  UnderstatedDrone vehicle_{base_->vehicle()};
};

}  // namespace

VEHSIM_PLUGIN(registry) {
  registry.add(std::make_shared<EvilRacer>("evil-throw-plan", Fault::kThrowInPlan));
  registry.add(std::make_shared<EvilRacer>("evil-throw-int", Fault::kThrowIntInPlan));
  registry.add(std::make_shared<EvilRacer>("evil-null-controller", Fault::kNullController));
  registry.add(std::make_shared<EvilRacer>("evil-nan-plan", Fault::kNanPlan));
  registry.add(std::make_shared<EvilRacer>("evil-nan-command", Fault::kNanCommand));
  registry.add(std::make_shared<EvilRacer>("evil-inf-command", Fault::kInfCommand));
  registry.add(std::make_shared<EvilRacer>("evil-throw-command", Fault::kThrowInCommand));
  registry.add(std::make_shared<EvilRacer>("evil-crash", Fault::kCrashInPlan));
  registry.add(std::make_shared<EvilRacer>("evil-exit", Fault::kExitInPlan));
  registry.add(std::make_shared<EvilRacer>("evil-huge-plan", Fault::kHugePlan));
  registry.add(std::make_shared<EvilRacer>("evil-long-message", Fault::kLongMessage));
  registry.add(std::make_shared<UnderstatingRacer>());
}
