#include "vehsim/sim/racer.hpp"

#include "vehsim/sim/bound.hpp"
#include "vehsim/sim/options.hpp"
#include "vehsim/worlds/track.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace vehsim {

namespace {

bool valid_name(const std::string& n) {
  if (n.empty()) return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.';
  });
}

/// `name` for a one-line message: control characters (a newline, say) written as \xNN.
std::string printable(std::string_view name) {
  std::string out;
  for (const char c : name) {
    if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) {
      out += c;
      continue;
    }
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(c));
    out += hex;
  }
  return out;
}

/// A racer's own message as one line of at most kMaxRacerMessageBytes: control characters
/// escaped, the rest cut, so that no racer can make a refusal span lines or megabytes.
std::string racer_message(std::string_view what) {
  std::string out = printable(what.substr(0, kMaxRacerMessageBytes));
  if (what.size() > kMaxRacerMessageBytes)
    out += "... (" + std::to_string(what.size() - kMaxRacerMessageBytes) + " more bytes cut)";
  return out;
}

/// Runs a part of the racer's own code (`what`, as "plan()"): anything it throws but an InputError
/// or a PlanningFailed (which say what was wrong) becomes the race's refusal naming the racer, so
/// that a racer that throws costs only its own race. Every message is cut to one short line.
template <class F>
auto guarded(const World& w, const Racer& racer, const char* what, F&& f) -> decltype(f()) {
  const auto failed = [&](const std::string& why) {
    return InputError(w.source_path, "racer",
                      "racer '" + racer.name() + "' failed in " + what + ": " + racer_message(why));
  };
  try {
    return f();
  } catch (const InputError& e) {
    if (racer_message(e.problem()) == e.problem()) throw;
    throw InputError(e.file(), e.field(), racer_message(e.problem()));
  } catch (const PlanningFailed& e) {
    if (racer_message(e.what()) == e.what()) throw;
    throw PlanningFailed(e.status(), racer_message(e.what()));
  } catch (const std::exception& e) {
    throw failed(e.what());
  } catch (...) {
    throw failed("it threw something that is not a std::exception");
  }
}

/// The first of the plan's point lists that holds more than kMaxPlanPoints, named, or empty.
std::string first_oversized(const RacePlan& plan) {
  if (plan.path.size() > kMaxPlanPoints) return "path";
  if (plan.racing_line.size() > kMaxPlanPoints) return "racing_line";
  if (plan.trajectory.knots().size() > kMaxPlanPoints) return "trajectory";
  return {};
}

/// The first point of the plan that is not finite, named ("racing_line[12]"), or empty.
std::string first_non_finite(const RacePlan& plan) {
  for (std::size_t k = 0; k < plan.path.size(); ++k)
    if (!plan.path[k].allFinite()) return "path[" + std::to_string(k) + "]";
  for (std::size_t k = 0; k < plan.racing_line.size(); ++k)
    if (!plan.racing_line[k].allFinite()) return "racing_line[" + std::to_string(k) + "]";
  const auto& knots = plan.trajectory.knots();
  for (std::size_t k = 0; k < knots.size(); ++k)
    if (!std::isfinite(knots[k].t_s) || !knots[k].p_m.allFinite() || !knots[k].v_mps.allFinite() ||
        !knots[k].a_mps2.allFinite())
      return "trajectory[" + std::to_string(k) + "]";
  if (!std::isfinite(plan.path_length_m)) return "path_length_m";
  return {};
}

}  // namespace

RacerRegistry& RacerRegistry::global() {
  static RacerRegistry* registry = new RacerRegistry;  // never destroyed: plugins' racers may outlive it
  return *registry;
}

void RacerRegistry::add(std::shared_ptr<const Racer> racer) {
  if (!racer) throw std::invalid_argument("cannot register a null racer");
  const std::string name = racer->name();
  if (!valid_name(name))
    throw std::invalid_argument("racer name '" + printable(name) + "' must be letters, digits, '_', '-' or '.'");
  if (find(name)) throw std::invalid_argument("a racer named '" + name + "' is already registered");
  racers_.push_back(std::move(racer));
}

const Racer* RacerRegistry::find(std::string_view name) const {
  for (const auto& r : racers_)
    if (r->name() == name) return r.get();
  return nullptr;
}

const Racer& RacerRegistry::get(std::string_view name) const {
  if (const Racer* r = find(name)) return *r;
  std::string known;
  for (const auto& r : racers_) known += (known.empty() ? "" : ", ") + r->name();
  throw UnknownRacer("unknown racer '" + printable(name) + "' (known: " + known + ")");
}

std::vector<const Racer*> RacerRegistry::racers() const {
  std::vector<const Racer*> out;
  for (const auto& r : racers_) out.push_back(r.get());
  return out;
}

void Racer::check(const World& w) const {
  const Vehicle& v = vehicle();
  check_race_input(w, v.footprint_radius_m(), height_at_goal_m(w, v.ride_height_m()), to_string(v.kind()),
                   v.max_grade());
}

RaceRegion race_region(const World& w, const Vehicle& v) {
  return {Pose2::at(w.start_ground(), M_PI / 2),
          {w.goal_ground(), goal_radius_in_plane_m(w, height_at_goal_m(w, v.ride_height_m()))}};
}

SimulationOptions RaceOptions::simulation(const World& world) const {
  SimulationOptions so{collision_penalty, give_up_s, false, 0};
  if (world.is_circuit()) so.give_up_s = std::max(give_up_s, circuit_give_up_s(*world.track, world.laps));
  return so;
}

void attach_plan(RaceResult& r, const Racer& racer, const RacePlan& plan, std::uint64_t seed) {
  r.racer = racer.name();
  r.seed = seed;
  r.planning_time_s = plan.planning_time_s;
  r.planned_path = plan.path;
  r.path_length_m = plan.path_length_m;
  r.racing_line = plan.racing_line;
  r.trajectory = plan.trajectory;
}

RaceResult race_plan(const World& w, const Racer& racer, const RacePlan& plan, Controller& controller,
                     const RaceOptions& opt) {
  SimulationOptions so = opt.simulation(w);
  if (!plan.trajectory.empty()) so.expected_duration_s = plan.trajectory.duration_s();
  RaceResult r = drive(w, racer.vehicle(), controller, so);
  attach_plan(r, racer, plan, opt.seed);
  r.lower_bound_s =
      opt.bounds ? opt.bounds->get(w, racer.vehicle()).lower_bound_s : race_bound(w, racer.vehicle()).lower_bound_s;
  return r;
}

namespace {

/// The plan raced by a controller of the racer's own making.
RaceResult race_with_own_controller(const World& w, const Racer& racer, const RacePlan& plan, const RaceOptions& opt) {
  const std::unique_ptr<Controller> ctrl = guarded(w, racer, "controller()", [&] { return racer.controller(w, plan); });
  if (!ctrl) throw InputError(w.source_path, "racer", "racer '" + racer.name() + "' made no controller (null)");
  return guarded(w, racer, "its controller", [&] { return race_plan(w, racer, plan, *ctrl, opt); });
}

/// Where the finished race `r` spent its time. A race with collisions under the penalty is raced
/// again without it (races are deterministic) to price them; none when that race does not finish.
std::optional<TimeSplit> split_time(const World& w, const Racer& racer, const RacePlan& plan, const RaceOptions& opt,
                                    const RaceResult& r) {
  if (!r.finished) return std::nullopt;
  TimeSplit split;
  split.plan_s = plan.duration_s();
  if (r.collisions > 0 && opt.collision_penalty) {
    RaceOptions free = opt;
    free.collision_penalty = false;
    const RaceResult without = race_with_own_controller(w, racer, plan, free);
    if (!without.finished) return std::nullopt;
    split.collisions_s = r.race_time_s - without.race_time_s;
  }
  split.tracking_s = r.race_time_s - split.plan_s.value_or(0) - split.collisions_s;
  return split;
}

}  // namespace

RaceResult race_plan(const World& w, const Racer& racer, const RacePlan& plan, const RaceOptions& opt) {
  BoundCache own;  // the race and its re-race without the penalty share one bound
  RaceOptions o = opt;
  if (!o.bounds) o.bounds = &own;
  RaceResult r = race_with_own_controller(w, racer, plan, o);
  r.time_split = split_time(w, racer, plan, o, r);
  return r;
}

std::unique_ptr<RacePlan> make_race_plan(const World& w, const Racer& racer, const RaceOptions& opt) {
  check_racer_params(opt, racer, "race options");
  if (opt.seed > kMaxSeed)
    throw InputError("race options", "seed", std::to_string(opt.seed) + " is above " + std::to_string(kMaxSeed));
  guarded(w, racer, "check()", [&] { racer.check(w); });
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<RacePlan> plan;
  try {
    plan = guarded(w, racer, "plan()", [&] { return racer.plan(w, opt); });
  } catch (const PlanningFailed& e) {
    plan = std::make_unique<RacePlan>();
    plan->status = e.status() == PlannerStatus::kExactSolution ? PlannerStatus::kNoSolution : e.status();
    plan->failure = e.what();
  }
  if (!plan) throw InputError(w.source_path, "racer", "racer '" + racer.name() + "' returned no plan (null)");
  plan->planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (plan->status != PlannerStatus::kExactSolution) {
    const std::string why = plan->failure.empty() ? to_string(plan->status) : racer_message(plan->failure);
    throw InputError(w.source_path, plan->status == PlannerStatus::kInvalidStart ? w.start_field : w.goal_field,
                     racer.name() + " planner failed: " + why);
  }
  if (const std::string big = first_oversized(*plan); !big.empty())
    throw InputError(w.source_path, "racer",
                     "racer '" + racer.name() + "' planned more than " + std::to_string(kMaxPlanPoints) +
                         " points in its " + big + ", the most a plan may hold");
  if (const std::string bad = first_non_finite(*plan); !bad.empty())
    throw InputError(w.source_path, "racer",
                     "racer '" + racer.name() + "' planned a point that is not finite (" + bad + ")");
  return plan;
}

RaceResult run_race(const World& w, const Racer& racer, const RaceOptions& opt) {
  const std::unique_ptr<RacePlan> plan = make_race_plan(w, racer, opt);
  return race_plan(w, racer, *plan, opt);
}

}  // namespace vehsim
