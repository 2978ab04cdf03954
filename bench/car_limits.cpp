#include "car_limits.hpp"

#include "vehsim/sim/bound.hpp"

#include "vehsim/controllers/car.hpp"

#include <cmath>
#include <cstdio>

namespace vehsim::bench {

namespace {

constexpr double kWorldHalfM = 3000.0;  // flat and wall-free, larger than any manoeuvre here
constexpr double kMovingMps = 0.5;      // the release has ended once the car moves this fast
constexpr double kThrottleRunS = 40.0;  // the full-throttle run: long enough to near the top speed
constexpr double kBrakeFromMps = 50.0;  // braking is measured down from here
constexpr double kBrakeRunS = 40.0;
constexpr double kWindowS = 0.5;  // accelerations are measured over this much time
constexpr int kBrakeLevels = 20;  // footbrake levels tried, 1/20 to 20/20
// Skidpads: radii, the speed ramp along the circle, and how far off the circle counts as leaving it.
constexpr double kSkidpadRadiiM[] = {8, 10, 13, 17, 22, 30, 40, 55, 75, 100, 140, 200};
constexpr double kSkidpadStartMps = 3.0;
constexpr double kSkidpadRampMps2 = 0.2;    // speed gained per second of the ramp: quasi-steady
constexpr double kSkidpadSettleS = 6.0;     // the approach onto the circle is not measured
constexpr double kSkidpadLeftShare = 0.05;  // off the circle by this share of its radius...
constexpr double kSkidpadLeftMinM = 0.5;    // ...or this much, whichever is more: it has left
constexpr double kSkidpadPointSpacingM = 0.5;
constexpr double kReportSpeedsMps[] = {5, 10, 15, 20, 25, 30, 35, 40, 45, 50};

/// A flat world without walls, the car released at its centre heading +z.
World open_world() {
  return open_ground(-kWorldHalfM, kWorldHalfM, -kWorldHalfM, kWorldHalfM, {0, 0},
                            {kWorldHalfM - 20, kWorldHalfM - 20});
}

double ground_speed(const Eigen::Vector3d& v_mps) { return std::hypot(v_mps.x(), v_mps.z()); }
double ground_speed(const Observation& o) { return ground_speed(o.velocity_mps); }
double ground_speed(const StepRecord& s) { return ground_speed(s.v_mps); }

/// Full throttle up to kBrakeFromMps, then the footbrake at `brake` (0 to 1) down to
/// kBrakeEndMps (below it the footbrake turns into reverse); whether the car stayed upright and
/// straight meanwhile, and when the braking began and ended.
class StraightRun final : public Controller {
 public:
  explicit StraightRun(double brake) : brake_(brake) {}
  Command command(const Observation& o) override {
    const double v = ground_speed(o);
    if (begin_s_ < 0 && v >= kBrakeFromMps) {
      begin_s_ = o.time_s;
      y0_ = o.position_m.y();
      heading0_ = o.heading_rad;
    }
    if (begin_s_ >= 0 && end_s_ < 0 && v < kBrakeEndMps) end_s_ = o.time_s;
    if (end_s_ >= 0) return CarCommand{0.0, 0.0, 0.0, 1.0};
    if (begin_s_ >= 0 && (std::abs(o.position_m.y() - y0_) > kUprightM ||
                          std::abs(std::remainder(o.heading_rad - heading0_, 2 * M_PI)) > kStraightRad ||
                          std::abs(o.forward_speed_mps - v) > kSlideMps))
      upset_ = true;
    return begin_s_ >= 0 ? CarCommand{0.0, 0.0, -brake_, 0.0} : CarCommand{0.0, 1.0, 0.0, 0.0};
  }
  bool upset() const { return upset_; }
  double begin_s() const { return begin_s_; }
  double end_s() const { return end_s_; }

 private:
  static constexpr double kUprightM = 0.3, kStraightRad = 0.05, kSlideMps = 1.0;  // what counts as upset
  static constexpr double kBrakeEndMps = 3.0;
  double brake_;
  double begin_s_ = -1, end_s_ = -1, y0_ = 0, heading0_ = 0;
  bool upset_ = false;
};

/// Mean acceleration over each window of kWindowS of the run between `from_s` and `to_s`, by the
/// window's mean speed (drive) or deceleration (braking, `sign` -1).
void add_windowed(const RaceResult& run, double from_s, double to_s, double sign, BySpeed& table) {
  std::size_t j = 0;
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const StepRecord& a = run.steps[i];
    if (a.t_s < from_s || a.t_s + kWindowS > to_s) continue;
    j = std::max(j, i);
    while (j + 1 < run.steps.size() && run.steps[j].t_s < a.t_s + kWindowS) ++j;
    const StepRecord& b = run.steps[j];
    if (b.t_s <= a.t_s) continue;
    table.add(0.5 * (ground_speed(a) + ground_speed(b)), sign * (ground_speed(b) - ground_speed(a)) / (b.t_s - a.t_s));
  }
}

/// A full-throttle run gives the drive table, the release time and the top speed; the firmest
/// footbrake from kBrakeFromMps that keeps the car upright and straight gives the braking table.
void measure_straight(const Vehicle& car, const World& w, Limits& l) {
  SimulationOptions so;
  so.collision_penalty = false;
  so.give_up_s = kThrottleRunS;
  so.stop_at_first_collision = true;  // the map's edge ends a run; none should reach it
  FullThrottle throttle;
  const RaceResult run = drive(w, car, throttle, so);
  for (const StepRecord& s : run.steps) {
    const double v = ground_speed(s);
    if (v > kMovingMps && l.release_s == 0) l.release_s = s.t_s;
    l.top_mps = std::max(l.top_mps, v);
  }
  add_windowed(run, l.release_s, kThrottleRunS, 1.0, l.drive_mps2);
  so.give_up_s = kBrakeRunS;
  for (int level = kBrakeLevels; level >= 1; --level) {
    StraightRun straight(static_cast<double>(level) / kBrakeLevels);
    const RaceResult braking = drive(w, car, straight, so);
    if (straight.upset() || straight.end_s() < 0) continue;
    add_windowed(braking, straight.begin_s(), straight.end_s(), -1.0, l.brake_mps2);
    l.brake_level = static_cast<double>(level) / kBrakeLevels;
    return;
  }
}

/// A circle of `radius_m` from the start (the origin, heading +z) turning left, many laps long,
/// its speed rising by kSkidpadRampMps2 per second from kSkidpadStartMps (v^2 = v0^2 + 2 a s).
std::vector<CarReference> skidpad_reference(double radius_m, double top_mps) {
  std::vector<CarReference> ref;
  const double length_m = (top_mps * top_mps - kSkidpadStartMps * kSkidpadStartMps) / (2 * kSkidpadRampMps2);
  for (double s = 0; s <= length_m; s += kSkidpadPointSpacingM) {
    const double th = s / radius_m;
    const double v = std::sqrt(kSkidpadStartMps * kSkidpadStartMps + 2 * kSkidpadRampMps2 * s);
    ref.push_back(
        {{-radius_m + radius_m * std::cos(th), radius_m * std::sin(th), M_PI / 2 + th}, 1, v, kSkidpadRampMps2, 0.0});
  }
  return ref;
}

/// Drives one skidpad.
Skidpad drive_skidpad(const Vehicle& car, const CarParams& params, const World& w, double radius_m, double top_mps) {
  const std::vector<CarReference> ref = skidpad_reference(radius_m, top_mps);
  CarTrackingController ctrl(&ref, params);
  SimulationOptions so;
  so.collision_penalty = false;
  so.give_up_s = (top_mps - kSkidpadStartMps) / kSkidpadRampMps2;
  Simulation sim(w, car, so);
  const GroundPoint centre(-radius_m, 0.0);
  const double left_m = std::max(kSkidpadLeftMinM, kSkidpadLeftShare * radius_m);
  Skidpad pad{radius_m, radius_m, 0.0, false};
  while (!sim.done()) {
    const Observation& o = sim.observation();
    const double r = (GroundPoint(o.position_m.x(), o.position_m.z()) - centre).norm();
    if (o.time_s > kSkidpadSettleS) {
      if (std::abs(r - radius_m) > left_m) {
        pad.left = true;
        break;
      }
      const double v = ground_speed(o);
      if (v > pad.speed_mps) pad.held_m = r, pad.speed_mps = v;
    }
    sim.step(ctrl.command(o));
  }
  return pad;
}

}  // namespace

Limits measure_limits(const Vehicle& car, const CarParams& params) {
  const World w = open_world();
  Limits l;
  measure_straight(car, w, l);
  for (double r : kSkidpadRadiiM) {
    const Skidpad pad = drive_skidpad(car, params, w, r, l.top_mps);
    l.skidpads.push_back(pad);
    if (pad.left) l.lateral_mps2.add(pad.speed_mps, pad.speed_mps * pad.speed_mps / pad.held_m);
  }
  l.drive_mps2.finish(false);
  l.brake_mps2.finish(false);
  l.lateral_mps2.finish(true);
  return l;
}

void print_limits(const Limits& l) {
  std::printf(
      "## The course car's limits, measured in Bullet\n\nRelease to moving: %.2f s; top speed reached %.1f m/s; "
      "braking with the footbrake at %.2f, the firmest that keeps the car upright and straight from %.0f m/s.\n\n",
      l.release_s, l.top_mps, l.brake_level, kBrakeFromMps);
  std::printf("| speed m/s | drive m/s² | braking m/s² | lateral m/s² |\n|---:|---:|---:|---:|\n");
  for (double v : kReportSpeedsMps)
    std::printf("| %.0f | %.2f | %.2f | %.2f |\n", v, l.drive_mps2.at(v), l.brake_mps2.at(v), l.lateral_mps2.at(v));
  std::printf(
      "\nSkidpads (the circle's radius; the radius held and the speed at the limit, where the car left the "
      "circle; v²/r):\n\n");
  std::printf("| radius m | held m | speed m/s | lateral m/s² |\n|---:|---:|---:|---:|\n");
  for (const Skidpad& pad : l.skidpads) {
    if (pad.left)
      std::printf("| %.0f | %.1f | %.1f | %.2f |\n", pad.radius_m, pad.held_m, pad.speed_mps,
                  pad.speed_mps * pad.speed_mps / pad.held_m);
    else
      std::printf("| %.0f | %.1f | %.1f (top of the ramp: no limit) | - |\n", pad.radius_m, pad.held_m, pad.speed_mps);
  }
}

}  // namespace vehsim::bench
