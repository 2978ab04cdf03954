// Minimum-time flight of the course's drone model, optimised step by step: on the ground plane,
// and in 3D over a heightfield. Free functions without shared state: safe to call from several
// threads at once.
#pragma once

#include "vehsim/core/planning.hpp"
#include "vehsim/core/trajectory.hpp"
#include "vehsim/worlds/clearance.hpp"

#include <functional>
#include <vector>

namespace vehsim {

/// A point mass's motion in steps of equal length (a flight of the course's discrete drone model,
/// or the car's reference drive): at step k the acceleration a[k] is held for `step_s`, then v[k+1] = v[k] + a[k]
/// step_s and p[k+1] = p[k] + v[k+1] step_s (the model's semi-implicit update, exact while |v| stays within the speed
/// limit). p and v have one more entry than a: p[0], v[0] is the release. On the ground plane, or in 3D with the
/// vertical channel (y up) beside it.
struct PointMassMotion {
  double step_s = 0.02;
  std::vector<GroundPoint> p_m, v_mps, a_mps2;
  std::vector<double> y_m, vy_mps, ay_mps2;  ///< the vertical channel: empty on the ground plane
  long steps() const { return static_cast<long>(a_mps2.size()); }
  double duration_s() const { return step_s * static_cast<double>(steps()); }
  bool vertical() const { return !y_m.empty(); }
  /// As a trajectory whose knots are the steps: a tracking controller that samples it at the
  /// step times reads back the states and, as feed-forward, the accelerations exactly.
  TimedTrajectory trajectory() const;
};

struct ExactFlightParams {
  double max_speed_mps = 15.0;
  double max_accel_mps2 = 15.0;
  /// Convex rounds at most: each linearises the walls at the last flight (a half-plane tangent
  /// to each nearby wall, inflated by the walls' radius) and solves again, at the fewest steps
  /// the last round's time allows.
  int rounds = 6;
  /// Walls within this distance beyond the radius of a step's position get a half-plane.
  double wall_search_m = 4.0;
  /// The first rounds take steps of this many base steps, until their step count settles (at a
  /// quarter of the steps, the corridor and the time are found at a quarter of the cost); the
  /// rounds at the base step then start from their flight. 1: every round at the base step.
  /// On the ground plane only: in 3D each round moves the flight at most its ground trust
  /// region, and coarse rounds there led to slower flights over the shipped heightfields.
  int coarse_steps = 4;
  /// Rounds at the base step after coarse ones, at most: the first lands the coarse flight on
  /// the base step, the second takes up what re-linearising the corners there gives...
  int rounds_after_coarse = 2;
  /// ...while it may save a step: while the last flight's time is within this share of a step
  /// of one step fewer than the best flight's. (Further away, a round seldom gains that much.)
  double next_step_within = 0.5;
  /// Interior-point iterations per round at most: a round that has not converged by then is
  /// stalled on a corridor its start cannot enter, and the flight keeps the rounds before it.
  int max_iterations = 35;
};

/// Where a 3D flight ends: the ball of `radius_m` about (centre_m, y_m), entered strictly.
struct FlightGoal {
  GroundPoint centre_m{0, 0};
  double y_m = 0;
  double radius_m = 10;
  bool contains(const GroundPoint& p, double y) const {
    const double dy = y - y_m;
    return (p - centre_m).squaredNorm() + dy * dy < radius_m * radius_m;
  }
};

/// The lowest altitude (m) the drone's centre may have above any ground point within `reach_m`
/// of `p`: its floor over a heightfield.
using FlightFloor = std::function<double(const GroundPoint& p, double reach_m)>;

/// Shortens `guess`, a flight that reaches `goal` clear of `walls` (a WallClearance for the
/// drone's radius plus margin), toward the minimum time under the course's exact model:
/// |a| <= max_accel, |v| <= max_speed at every step, every step's position at least
/// walls.radius_m() from every wall and inside the map, the last inside `goal`.
///
/// Sequential convex programming. Each round fixes the step count N and a corridor of
/// half-planes around the last flight, and minimises the step length h (a time scale, which
/// keeps the problem convex) by a primal-dual interior-point method whose Newton systems are
/// solved by a Riccati recursion over the steps, O(N) each. A round whose h is at most the
/// model's step is a flight at that step; the next round takes the fewest steps its time
/// allows; on the ground plane the flight slowed to fill those steps is a candidate too. The
/// first rounds run at `coarse_steps` times the model's step. Deterministic: the same guess
/// gives the same flight, bit for bit.
/// @return the flight with the fewest steps that was checked feasible (limits, walls by
///   WallClearance::segment_free between steps, goal), or `guess` itself.
PointMassMotion minimum_time_flight(const PointMassMotion& guess, const WallClearance& walls, const GoalDisc& goal,
                                    const ExactFlightParams& params = {});

/// The same in 3D over a heightfield: `guess` is vertical(), the limits bound the 3D vectors and
/// the last step is inside `goal`. The walls stand in the ground plane as before. Each round
/// keeps every step within 1 m (on the ground plane) of the last round's and above the floor
/// anywhere there; while the last round's flight climbs from the release to its floor, at no
/// lower altitude than it had. The ground is not checked again: the caller flies the result
/// over it.
PointMassMotion minimum_time_flight_3d(const PointMassMotion& guess, const WallClearance& walls,
                                       const FlightFloor& floor, const FlightGoal& goal,
                                       const ExactFlightParams& params = {});

}  // namespace vehsim
