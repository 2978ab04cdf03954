// Minimum-time drive of a ground vehicle modelled as a point mass within a grip envelope: the
// car's reference along a route, and a racing line at the limit of its measured grip. A free
// function without shared state: safe to call from several threads at once.
#pragma once

#include "vehsim/core/planning.hpp"
#include "vehsim/planners/exact_flight.hpp"
#include "vehsim/worlds/clearance.hpp"

#include <vector>

namespace vehsim {

/// A ground vehicle's acceleration limits by ground speed (its g-g-v diagram): the drive it
/// has forward, the braking and the lateral grip at each speed, shared as an ellipse (forward
/// half with the drive, rear half with the braking), beside its top speed and tightest turn.
/// Limits between the tabled speeds are linear; beyond the ends, the end's value.
struct GripEnvelope {
  std::vector<double> speed_mps;     ///< ascending
  std::vector<double> drive_mps2;    ///< forward acceleration at full drive, at each speed
  std::vector<double> brake_mps2;    ///< deceleration at full braking, at each speed
  std::vector<double> lateral_mps2;  ///< centripetal acceleration held, at each speed
  double max_speed_mps = 50.0;
  double min_turn_radius_m = 0.0;  ///< of the point the motion describes

  double drive_at(double speed_mps) const;
  double brake_at(double speed_mps) const;
  /// The lateral grip at this speed, and no more than the tightest turn allows there (v^2 / R).
  double lateral_at(double speed_mps) const;
  /// How much of the envelope an acceleration uses at a velocity: 1 on its boundary. The larger
  /// of the ellipse's (its halves with the drive or the braking along the velocity, the lateral
  /// grip across) and the turning circle's (the lateral acceleration over v^2 / R): the steering
  /// lock is a limit of its own, beside the grip.
  double use(const GroundPoint& v_mps, const GroundPoint& a_mps2) const;
  /// @throws std::invalid_argument unless the tables have the same, nonzero length, speeds
  ///   ascend and every limit is positive.
  void validate() const;
};

struct MinTimeDriveParams {
  /// The motion's steps are at most this long: walls are kept at the steps, and a chord between
  /// two may sag toward a corner by what this allows at top speed (added to the walls' radius).
  double max_step_s = 0.025;
  /// Convex rounds at most. Each linearises the walls and the envelope (its direction and its
  /// speed-dependent limits) at the last round's motion and solves again; the rounds stop when
  /// the time changes by less than `settled_share`.
  int rounds = 30;
  double settled_share = 1e-4;
  /// Each round keeps every step's direction of travel within this of the last round's (a trust
  /// region: the envelope's lines are drawn about the last direction).
  double wedge_rad = 0.05;
  /// Walls within this distance beyond the radius of a step's position get a half-plane.
  double wall_search_m = 4.0;
  /// Each half of the grip ellipse is bounded by this many tangent lines plus one, the two
  /// halves sharing the lines across (the polygon reaches at most 1 / cos(90 deg / facets) of
  /// the ellipse: 0.2% at 24).
  int ellipse_facets = 24;
};

/// What minimum_time_drive found: the last round's motion (before any round whose solve failed
/// or whose motion cut a wall), and how far it is from a motion of the envelope.
struct MinTimeDrive {
  PointMassMotion motion;  ///< on the ground plane, steps of equal length
  double time_s = 0;       ///< its duration: steps() * step_s
  int rounds = 0;          ///< convex rounds solved
  bool converged = false;  ///< the time settled (to settled_share) within the rounds
  /// The largest use() of any step moving at 1 m/s or more, at its own speed: above 1 by the
  /// rounds' linearisation (the envelope's lines are drawn about the last round's direction and
  /// speed, to first order) and the facets' overreach.
  double worst_use = 0;
  bool clear = false;  ///< every step clear of the walls, and every chord between steps
};

/// Shortens `guess`, a motion from rest at p[0] that ends in `goal`, toward the minimum time
/// of a point mass within `grip` that starts there at rest, keeps at least walls.radius_m()
/// from every wall and the map's edges, and ends strictly inside `goal`. `guess` only
/// chooses the route (the homotopy around the walls) and the first linearisation; it need not
/// keep the limits, nor its steps any length.
///
/// Sequential convex programming on the problems of the drone's minimum-time flight: a fixed
/// number of steps, a time scale, a corridor of half-planes tangent to the walls near each step,
/// the grip ellipse as tangent lines and the turning circle, both to first order about each
/// step's last direction and speed, and each direction within a wedge of the last. Deterministic.
///
/// Not yet a reference of the envelope by itself: the rounds are not held to a fixed point of
/// the linearisation, so a result may draw more of the envelope than its own speeds allow
/// (MinTimeDrive::worst_use says how much). Its path, re-timed at the envelope's limits, is.
/// @throws std::invalid_argument when `grip` is invalid (GripEnvelope::validate) or `guess` has
///   fewer than two steps.
MinTimeDrive minimum_time_drive(const PointMassMotion& guess, const WallClearance& walls, const GoalDisc& goal,
                                const GripEnvelope& grip, const MinTimeDriveParams& params = {});

}  // namespace vehsim
