// From a geometric path to a timed trajectory: a low-curvature racing line that keeps clearance,
// then a speed profile under a speed limit and a friction circle |a_tangential, a_centripetal| <= a_max.
#pragma once

#include "vehsim/core/planning.hpp"
#include "vehsim/core/trajectory.hpp"
#include "vehsim/planners/planning_problem.hpp"
#include "vehsim/worlds/ground.hpp"

#include <optional>
#include <span>
#include <vector>

namespace vehsim {

struct MotionLimits {
  double max_speed_mps = 15.0;
  double max_accel_mps2 = 15.0;  ///< total: tangential and centripetal together
  /// Tangential caps inside the friction circle (traction and brakes); 0 = max_accel_mps2.
  double max_drive_accel_mps2 = 0.0;
  double max_brake_decel_mps2 = 0.0;
};

struct RacingLineParams {
  double spacing_m = 1.0;    ///< point spacing of the smoothed curve
  double clearance_m = 2.9;  ///< smoothing keeps every point at least this far from walls
  double stiffness = 0.02;   ///< proximal weight of one implicit smoothing step (smaller: smoother)
  int iterations = 300;
  double max_step_m = 0.5;  ///< largest move of a point in one iteration (keeps homotopy)
  /// Soft walls: points closer than clearance_m + influence_m are pushed out by
  /// repulsion * (penetration of that band) each iteration, so the curve bends smoothly
  /// instead of clinging to the clearance boundary. Hard projection only below clearance_m.
  double influence_m = 1.0;
  double repulsion = 0.3;
  /// Coarse to fine: the curve is first faired this many times at `coarse_spacing_m` (at most
  /// 1.5 clearance_m, so that no chord can cross a wall), then `iterations` times at spacing_m.
  /// Fairing moves a bend of the curve by about the same share per step whatever its length in
  /// points, so the long bends settle far sooner at the coarse spacing. 0: fine only.
  int coarse_iterations = 0;
  double coarse_spacing_m = 4.0;
  /// The path's first this many metres stay as given (with its first point), so that the curve
  /// leaves the way the path does: a car's start pose, which smoothing must not turn.
  double pin_start_m = 0.0;
  /// When positive (and below clearance_m), the last step projects back only to this clearance:
  /// its smoothing is kept wherever it stays this far from the walls. (A projection after the
  /// last step leaves kinks where it pushes single points out at a wall's corner.)
  double last_clearance_m = 0.0;
};

/// Smooths `path` (a free polyline) into a curve of low curvature (implicit fairing of the squared
/// second differences), projecting points back to `clearance_m` after every step, coarse to fine
/// when params.coarse_iterations > 0. The ends stay put. Returns an empty path if the result is
/// not free for `verify` (segments at an end that is itself too close to a wall are not checked:
/// the caller chose that end).
Path2 smooth_racing_line(const Path2& path, const WallClearance& walls, const WallClearance& verify,
                         const RacingLineParams& params = {});

/// Uniform resampling of a polyline by arc length, ends kept.
Path2 resample(const Path2& path, double spacing_m);

/// Signed curvature (1/m, > 0 turning left from +x toward +z) at each point, from its neighbours.
std::vector<double> curvature(const Path2& path);

/// Fastest speed profile along `curve` from `v_start_mps` under `limits` (forward pass for
/// traction, backward pass for braking). The end speed is free unless `v_end_mps` is given.
/// With `ground` (the ground along `curve`, per point) gravity along the path is added to the
/// tangential limits (less traction and more braking uphill, the reverse downhill) and speeds
/// over a crest are capped at 0.95 of sqrt(g cos(grade) / |vertical curvature|), the speed at which
/// the wheels stay down. `cap_mps[i]`, where given, caps the speed at point i (points past its end
/// are not capped).
TimedTrajectory time_parameterize(const Path2& curve, const MotionLimits& limits, double v_start_mps = 0.0,
                                  std::optional<double> v_end_mps = std::nullopt, const GroundProfile* ground = nullptr,
                                  std::span<const double> cap_mps = {});

/// The same for a 3D curve: `curve` on the ground plane with altitude `altitude_m[i]` at point i.
/// Speeds, arc length and curvature are those of the 3D polyline, so the limits bound the 3D
/// velocity and acceleration; the result is vertical().
TimedTrajectory time_parameterize_3d(const Path2& curve, const std::vector<double>& altitude_m,
                                     const MotionLimits& limits, double v_start_mps = 0.0,
                                     std::optional<double> v_end_mps = std::nullopt);

struct MinimumTimeParams {
  double bump_spacing_m = 4.0;       ///< one lateral bump every this much arc length
  double bump_half_width_m = 8.0;    ///< each a raised cosine this wide on either side
  double first_step_m = 1.0;         ///< the first lateral move tried, halved when no move helps
  double last_step_m = 0.05;         ///< stop below this
  int max_evaluations = 2000;        ///< timings of a trial line, at most...
  long max_point_timings = 1200000;  ///< ...and at most this many point speeds retimed over all of them
};

/// Time at which `t` first reaches the disc `goal` (interpolated between knots); its duration
/// when it never does.
double time_to_goal_s(const TimedTrajectory& t, const GoalDisc& goal);

/// Reshapes `line` (about evenly spaced, both ends fixed) for the least time to `goal` under
/// `limits`: coordinate descent on the heights of smooth lateral bumps along the line's normals,
/// each move kept when the profile's time to the goal drops and every piece of the moved line
/// stays free for `walls`. Deterministic; returns `line` itself when nothing helps.
Path2 minimum_time_line(const Path2& line, const WallClearance& walls, const GoalDisc& goal, const MotionLimits& limits,
                        const MinimumTimeParams& params = {});

struct AltitudeParams {
  double stiffness = 0.01;  ///< proximal weight of one implicit smoothing step (smaller: smoother)
  int iterations = 300;
};

/// A smooth altitude profile along `curve` (points about evenly spaced) between `low_m[i]` and
/// `high_m[i]` (the low bound wins where they cross), starting at `y_start_m`, the end free:
/// implicit fairing of the second differences of the altitude, projected back onto the bounds
/// after every step.
std::vector<double> fair_altitude(const Path2& curve, const std::vector<double>& low_m,
                                  const std::vector<double>& high_m, double y_start_m,
                                  const AltitudeParams& params = {});

}  // namespace vehsim
