#include "vehsim/racers/params.hpp"

#include "vehsim/core/error.hpp"

#include <cmath>
#include <functional>
#include <type_traits>
#include <utility>

namespace vehsim {

namespace {

/// One named scalar of a parameter struct P: its spec (the default read from P{}) and where it is.
template <class P>
struct Param {
  std::string name;
  OptionKind kind;
  double min, max;
  std::string help;
  std::function<double(const P&)> get;
  std::function<void(P&, double)> set;
};

/// The parameter that `field` (P& -> a double or an int of it) reaches; an int is a whole number.
template <class P, class Field>
Param<P> param(std::string name, double min, double max, std::string help, Field field) {
  using T = std::remove_reference_t<decltype(field(std::declval<P&>()))>;
  return {std::move(name),
          std::is_integral_v<T> ? OptionKind::kWhole : OptionKind::kNumber,
          min,
          max,
          std::move(help),
          [field](const P& p) { return double(field(const_cast<P&>(p))); },
          [field](P& p, double v) { field(p) = static_cast<T>(v); }};
}

template <class P, class T>
Param<P> number(std::string name, T P::*m, double min, double max, std::string help) {
  return param<P>(std::move(name), min, max, std::move(help), [m](P& p) -> T& { return p.*m; });
}
template <class P, class T>
Param<P> whole(std::string name, T P::*m, double min, double max, std::string help) {
  static_assert(std::is_integral_v<T>, "a whole-number parameter is an integer field");
  return number(std::move(name), m, min, max, std::move(help));
}

/// A field of a member struct of P (a MotionLimits, say).
template <class P, class S>
Param<P> nested(std::string name, S P::*outer, double S::*m, double min, double max, std::string help) {
  return param<P>(std::move(name), min, max, std::move(help), [outer, m](P& p) -> double& { return p.*outer.*m; });
}

const std::vector<Param<DroneRacerParams>>& drone_params() {
  using P = DroneRacerParams;
  static const std::vector<Param<P>> params = {
      number("plan_margin_m", &P::plan_margin_m, 0, 10, "RRT* clearance beyond the radius"),
      number("thin_plan_margin_m", &P::thin_plan_margin_m, 0, 10, "the retry's clearance, for narrow passages"),
      number("smooth_share", &P::smooth_share, 0, 1, "racing lines are smoothed at this share of the margin"),
      number("verify_share", &P::verify_share, 0, 1, "and must keep this share of it"),
      number("rollout_margin_m", &P::rollout_margin_m, 0, 10, "the exact-model rollout keeps this from the walls"),
      number("goal_inset_m", &P::goal_inset_m, 0, 5, "plan this far inside the finish circle"),
      number("finish_inset_m", &P::finish_inset_m, 0, 5, "the minimum-time flight ends this far inside it"),
      number("run_through_goal_m", &P::run_through_goal_m, 0, 100, "the line goes on this far past the goal"),
      number("unsmoothed_spacing_m", &P::unsmoothed_spacing_m, 0.05, 10, "resampling of a path raced unsmoothed"),
      number("ground_margin_m", &P::ground_margin_m, 0, 20, "heightfield: the sphere's bottom above the ground"),
      number("ground_disc_margin_m", &P::ground_disc_margin_m, 0, 20,
             "heightfield: ground looked at beyond the radius"),
      number("exact_ground_disc_margin_m", &P::exact_ground_disc_margin_m, 0, 20,
             "heightfield: the minimum-time flight's ground look-around"),
      number("exact_ground_margin_m", &P::exact_ground_margin_m, 0, 20,
             "heightfield: the minimum-time flight's height above the ground"),
      number("tight_line_margin_m", &P::tight_line_margin_m, 0, 10, "the best line tried again this close to walls"),
      whole("flat_fairing_iterations", &P::flat_fairing_iterations, 1, 100000,
            "fairing steps of a line on the ground plane"),
      nested("circuit_margin_m", &P::circuit, &CircuitLineParams::margin_m, 0, 20,
             "a circuit line's room to the edges"),
      nested("circuit_spacing_m", &P::circuit, &CircuitLineParams::spacing_m, 0.1, 10, "a circuit line's spacing"),
      nested("circuit_run_through_m", &P::circuit, &CircuitLineParams::run_through_m, 0, 500,
             "a circuit line's run past the last finish"),
  };
  return params;
}

const std::vector<Param<CarRacerParams>>& car_params() {
  using P = CarRacerParams;
  static const std::vector<Param<P>> params = {
      number("goal_inset_m", &P::goal_inset_m, 0, 5, "plan this far inside the finish circle"),
      nested("max_speed_mps", &P::forward_limits, &MotionLimits::max_speed_mps, 0.1, 200, "the profile's top speed"),
      nested("lateral_mps2", &P::forward_limits, &MotionLimits::max_accel_mps2, 0.1, 200,
             "the profile's acceleration in bends (the friction ellipse's size)"),
      nested("drive_mps2", &P::forward_limits, &MotionLimits::max_drive_accel_mps2, 0, 200,
             "the profile's acceleration along the line"),
      nested("brake_mps2", &P::forward_limits, &MotionLimits::max_brake_decel_mps2, 0, 200, "the profile's braking"),
      whole("slow_down_drives", &P::slow_down_drives, 0, 100, "drives slowed where they touched, per speed scale"),
      whole("slowed_drives_per_route", &P::slowed_drives_per_route, 0, 1000, "slowed drives per route, at most"),
      number("slow_back_m", &P::slow_back_m, 0, 1000, "a slow-down starts this far behind the touch"),
      number("slow_ahead_m", &P::slow_ahead_m, 0, 1000, "and ends this far ahead of it"),
      number("slow_share", &P::slow_share, 0.01, 1, "the slowed speeds' share of the reference's"),
      nested("circuit_margin_m", &P::circuit, &CircuitLineParams::margin_m, 0, 20,
             "a circuit line's room to the edges beyond the car's sides"),
      nested("circuit_max_speed_mps", &P::circuit_limits, &MotionLimits::max_speed_mps, 0.1, 200,
             "the profile's top speed on a circuit"),
      nested("circuit_lateral_mps2", &P::circuit_limits, &MotionLimits::max_accel_mps2, 0.1, 200,
             "the profile's acceleration in a circuit's bends"),
      nested("circuit_drive_mps2", &P::circuit_limits, &MotionLimits::max_drive_accel_mps2, 0, 200,
             "the profile's acceleration along a circuit's line"),
      nested("circuit_brake_mps2", &P::circuit_limits, &MotionLimits::max_brake_decel_mps2, 0, 200,
             "the profile's braking on a circuit"),
      nested("circuit_length_weight", &P::circuit, &CircuitLineParams::length_weight, 0, 100,
             "a circuit line's weight on its length beside its curvature"),
      nested("circuit_spacing_m", &P::circuit, &CircuitLineParams::spacing_m, 0.1, 10, "a circuit line's spacing"),
      nested("circuit_run_through_m", &P::circuit, &CircuitLineParams::run_through_m, 0, 500,
             "a circuit line's run past the last finish"),
      number("profile_baseline_m", &P::profile_baseline_m, 0.1, 100, "the ground's grade read over +- this"),
      number("rough_speed_mps", &P::rough_speed_mps, 0.5, 100,
             "heightfield: a bump at this speed uses the suspension's whole travel"),
      number("rough_keep_m", &P::rough_keep_m, 0, 1, "heightfield: the underside keeps this above the ground"),
      number("verify_overrun_factor", &P::verify_overrun_factor, 1, 100,
             "a verifying drive may take this times its reference's duration..."),
      number("verify_overrun_s", &P::verify_overrun_s, 0, 3600, "...plus this, before it has failed"),
      number("creep_mps", &P::creep_mps, 0.01, 10, "slower reference speeds count as this for its duration"),
      number("last_step_give_share", &P::last_step_give_share, 0, 1, "the last fairing step gives this share back"),
      number("start_look_m", &P::start_look_m, 0.1, 1000, "the start heading is judged over this much line"),
      number("start_slack_rad", &P::start_slack_rad, 0, M_PI, "a line may leave this far off the start heading"),
  };
  return params;
}

template <class P>
std::vector<OptionSpec> specs_of(const std::vector<Param<P>>& params) {
  const P defaults;
  std::vector<OptionSpec> out;
  for (const Param<P>& p : params) out.push_back({p.name, p.kind, p.min, p.max, p.get(defaults), p.help});
  return out;
}

template <class P>
P with(P base, const std::vector<Param<P>>& table, const std::map<std::string, double>& values) {
  for (const auto& [name, value] : values) {
    const Param<P>* found = nullptr;
    for (const Param<P>& p : table)
      if (p.name == name) found = &p;
    if (!found) throw InputError("race options", "racer_params." + name, "no such parameter");
    found->set(base, value);
  }
  return base;
}

}  // namespace

std::vector<OptionSpec> drone_racer_param_specs() { return specs_of(drone_params()); }
std::vector<OptionSpec> car_racer_param_specs() { return specs_of(car_params()); }

DroneRacerParams with_params(DroneRacerParams base, const std::map<std::string, double>& values) {
  base = with(std::move(base), drone_params(), values);
  if (base.tight_line_margin_m / 2 < base.rollout_margin_m)
    throw InputError("race options", "racer_params.tight_line_margin_m",
                     "a tight line is verified at half its margin, which must be at least rollout_margin_m");
  return base;
}

CarRacerParams with_params(CarRacerParams base, const std::map<std::string, double>& values) {
  return with(std::move(base), car_params(), values);
}

}  // namespace vehsim
