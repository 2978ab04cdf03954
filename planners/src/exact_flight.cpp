// Minimum-time flight of the course's drone model: sequential convex programming over the
// problems of convex_motion.hpp. A solution with theta <= 1 is itself a flight at h0 within the
// limits.
#include "vehsim/planners/exact_flight.hpp"

#include "convex_motion.hpp"
#include "vehsim/core/rules.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace vehsim {

namespace {

using namespace convex_motion;

// Limits are asked this much inside the model's, so the model's clips never act on the answer.
constexpr double kLimitInsetShare = 1e-6;
// Half-planes are this much beyond the walls' radius: a chord between two steps 0.3 m apart that
// each keep the radius from a wall corner sags at most 0.3^2 / (8 * 2.7) = 4 mm toward it.
constexpr double kChordSagM = 0.005;
// The flight ends this far inside the goal.
constexpr double kGoalInsetM = 1e-3;
// Flights shorter than this many coarse steps go straight to the base step.
constexpr long kMinCoarseSteps = 40;
// The rounds at the base step start from the coarse flight slowed by this share. The coarse
// time is within about 0.1% of what the base step allows, either way; a first round that
// already lands on a flight at the base step (theta <= 1) spares the round that would find one.
constexpr double kFineStartShare = 5e-4;

/// Is the last step of `f` inside `goal` (at the goal's own altitude on the ground plane)?
bool ends_in(const PointMassMotion& f, const FlightGoal& goal) {
  return goal.contains(f.p_m.back(), f.vertical() ? f.y_m.back() : goal.y_m);
}

/// Does `f`, at step h0, keep the limits and the walls' radius, and end inside the goal? (The
/// ground is the caller's to check: the floor was relaxed where the guess was below it.)
bool feasible(const PointMassMotion& f, const WallClearance& walls, const FlightGoal& goal,
              const ExactFlightParams& prm) {
  const bool vertical = f.vertical();
  auto norm3 = [&](const std::vector<GroundPoint>& g, const std::vector<double>& y, long k) {
    return std::hypot(g[k].x(), vertical ? y[k] : 0.0, g[k].y());
  };
  for (long k = 0; k < f.steps(); ++k) {
    if (norm3(f.a_mps2, f.ay_mps2, k) > prm.max_accel_mps2) return false;
    if (norm3(f.v_mps, f.vy_mps, k + 1) > prm.max_speed_mps) return false;
  }
  return clear_between_steps(f, walls) && ends_in(f, goal);
}

/// `f`, a flight at a step of at most h0, flown in `steps` steps of exactly h0 (as long as f or
/// longer): resampled over its own time, then slowed uniformly to fill the steps, which keeps
/// the positions and scales velocities by the slow-down and accelerations by its square. Within
/// the limits wherever f is; only the resampling moves its positions.
PointMassMotion retimed(const PointMassMotion& f, long steps, double h0) {
  PointMassMotion out = resampled(f, steps);
  const double slow = h0 / out.step_s;
  out.step_s = h0;
  for (GroundPoint& v : out.v_mps) v /= slow;
  for (GroundPoint& a : out.a_mps2) a /= slow * slow;
  for (double& v : out.vy_mps) v /= slow;
  for (double& a : out.ay_mps2) a /= slow * slow;
  return out;
}

/// What the minimum-time rounds share: the limits, the goal and the corridor's inputs.
template <int D>
struct Rounds {
  const WallClearance& walls;
  const FlightFloor* floor;
  const FlightGoal& goal;
  const ExactFlightParams& prm;
  double amax, vmax;

  /// One convex round over `f`'s steps at base step h (chords `sag_m` toward corners): the
  /// solution within the limits, or nothing when the round stalled.
  std::optional<Iterate<D>> solve(const PointMassMotion& f, double h, double sag_m) const {
    Iterate<D> x = iterate_of<D>(f, h, amax, vmax);
    const ConvexFlight<D> problem(h, amax, vmax, vec_of<D>(goal.centre_m, goal.y_m), goal.radius_m - kGoalInsetM,
                                  corridor<D>(x.p, walls, floor, prm.wall_search_m, sag_m));
    if (!problem.solve(x, prm.max_iterations)) return std::nullopt;
    return tightened(std::move(x), amax, vmax);
  }
};

/// The steps of base step h that the flight x stands for allows: its time over h, rounded up.
template <int D>
long steps_allowed(const Iterate<D>& x) {
  return static_cast<long>(std::ceil(static_cast<double>(x.a.size()) * std::sqrt(x.theta) - 1e-9));
}

/// Rounds at `coarse` times the base step h0 from `guess`, until the step count settles: the
/// corridor and the time found cheaply, at a fraction of the steps. Returns the last round's
/// flight resampled at h0 (it need not be feasible there: the rounds at h0 start from it), or
/// `guess` when no round was faster than it. A round slower than the guess has lost its
/// corridor (its half-planes left it no way through but a long detour or none), and the
/// rounds stop there: what came after it would only take more steps.
template <int D>
PointMassMotion coarse_flight(const PointMassMotion& guess, const Rounds<D>& r, double h0, int coarse) {
  const double h = coarse * h0;
  PointMassMotion current = resampled(guess, static_cast<long>(std::ceil(guess.duration_s() / h - 1e-9)));
  std::optional<PointMassMotion> last;  // the last round's flight faster than the guess
  for (int round = 0; round < r.prm.rounds; ++round) {
    const std::optional<Iterate<D>> x = r.solve(current, h, kChordSagM * coarse * coarse);
    if (!x) break;
    current = flight_of(*x, h);
    if (current.duration_s() >= guess.duration_s()) break;
    last = current;
    const long steps = steps_allowed(*x);
    if (steps == current.steps() && x->theta <= 1) break;
    current = resampled(current, std::max(steps, 2L));
  }
  if (!last) return guess;
  const double steps_at_h0 = last->duration_s() * (1 + kFineStartShare) / h0;
  return resampled(*last, static_cast<long>(std::ceil(steps_at_h0 - 1e-9)));
}

template <int D>
PointMassMotion minimum_time(const PointMassMotion& guess, const WallClearance& walls, const FlightFloor* floor,
                             const FlightGoal& goal, const ExactFlightParams& prm) {
  if (guess.steps() < 2 || !ends_in(guess, goal)) return guess;
  const double h0 = guess.step_s;
  const Rounds<D> r{
      walls, floor, goal, prm, prm.max_accel_mps2 * (1 - kLimitInsetShare), prm.max_speed_mps * (1 - kLimitInsetShare)};
  PointMassMotion best = guess;
  auto keep_if_better = [&](PointMassMotion f) {
    if (f.steps() < best.steps() && feasible(f, walls, goal, prm)) best = std::move(f);
  };
  const bool coarse = D == 2 && prm.coarse_steps > 1 && guess.steps() >= kMinCoarseSteps * prm.coarse_steps;
  PointMassMotion current = coarse ? coarse_flight(guess, r, h0, prm.coarse_steps) : guess;
  for (int round = 0; round < (coarse ? prm.rounds_after_coarse : prm.rounds); ++round) {
    std::optional<Iterate<D>> x = r.solve(current, h0, kChordSagM);
    if (!x) break;
    current = flight_of(*x, h0);
    // The next round: the fewest steps of h0 that this flight's time allows (no more than the
    // best's: a slower flight is of no use).
    const long steps = steps_allowed(*x);
    if (x->theta <= 1) {
      // At theta <= 1 the iterate is a flight at h0 itself, within the limits; slowed to fill
      // `steps`, it may be one of fewer steps, tried first. (On the ground plane only: over a
      // heightfield only the rounds' own positions were kept above the floor.)
      if (D == 2 && steps < current.steps()) keep_if_better(retimed(current, steps, h0));
      keep_if_better(flight_of(Iterate<D>{1, x->a, x->v, x->p}, h0));
    }
    if ((steps == current.steps() && x->theta <= 1) || steps >= best.steps() + 1) break;
    // After coarse rounds, another round only while it may well save a step.
    const double steps_over_one_fewer = current.duration_s() / h0 - static_cast<double>(best.steps() - 1);
    if (coarse && steps_over_one_fewer > prm.next_step_within) break;
    current = resampled(current, std::max(steps, 2L));
  }
  return best;
}

}  // namespace

TimedTrajectory PointMassMotion::trajectory() const {
  std::vector<TrajectorySample> knots(p_m.size());
  // The race's clock, rules::time_after, rounds k / 50 as it does; at its step these are its times.
  const double scale = step_s / rules::kStepS;
  for (std::size_t k = 0; k < p_m.size(); ++k) {
    knots[k].t_s = rules::time_after(static_cast<long>(k)) * scale;
    knots[k].p_m = p_m[k];
    knots[k].v_mps = v_mps[k];
    if (k < a_mps2.size()) knots[k].a_mps2 = a_mps2[k];
    if (vertical()) {
      knots[k].y_m = y_m[k];
      knots[k].vy_mps = vy_mps[k];
      if (k < ay_mps2.size()) knots[k].ay_mps2 = ay_mps2[k];
    }
  }
  return TimedTrajectory(std::move(knots), vertical());
}

PointMassMotion minimum_time_flight(const PointMassMotion& guess, const WallClearance& walls, const GoalDisc& goal,
                                    const ExactFlightParams& params) {
  return minimum_time<2>(guess, walls, nullptr, FlightGoal{goal.centre_m, 0.0, goal.radius_m}, params);
}

PointMassMotion minimum_time_flight_3d(const PointMassMotion& guess, const WallClearance& walls,
                                       const FlightFloor& floor, const FlightGoal& goal,
                                       const ExactFlightParams& params) {
  return minimum_time<3>(guess, walls, &floor, goal, params);
}

}  // namespace vehsim
