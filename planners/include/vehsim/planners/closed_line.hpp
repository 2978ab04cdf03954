// Closed racing lines through a corridor: a circuit's track narrowed by a vehicle's margin. The
// line is the classic minimum-curvature race line: of all closed lines through the corridor's
// cross-sections, the one of least summed squared curvature (squared second differences of its
// points), found exactly as a quadratic programme with bounds by a primal active-set method.
#pragma once

#include "vehsim/core/geometry.hpp"
#include "vehsim/worlds/track.hpp"

#include <cstddef>
#include <vector>

namespace vehsim {

/// One cross-section of a corridor: where the line may pass, `centre_m + offset * left` for an
/// offset from -right_m to left_m (metres; `left` a unit vector, left of the direction of travel).
struct CorridorSection {
  GroundPoint centre_m{0, 0}, left{0, 1};
  double right_m = 0, left_m = 0;
};

struct MinCurvatureParams {
  /// Section 0's offset is held here (0: the line passes through its centre), so that a line
  /// raced from a standing start on that point begins on it.
  double first_offset_m = 0;
  /// Weight of the summed squared lengths of the pieces beside the squared second differences:
  /// above 0, the line shortens where it can (a line driven flat out wants the shortest way).
  double length_weight = 0;
  /// Most active-set steps (each adds or drops one bound); the line found by then is returned.
  int max_steps = 20000;
};

struct MinCurvatureLine {
  std::vector<double> offset_m;  ///< one per section, within its bounds
  Path2 points;                  ///< centre_m + offset * left, closed (the last joins the first)
  int steps = 0;                 ///< active-set steps taken
  bool converged = false;        ///< the optimum was reached within max_steps
};

/// The closed line through the sections (the last joined to the first) minimising the sum over
/// every point of |p[i-1] - 2 p[i] + p[i+1]|^2, each point inside its section and section 0 at
/// params.first_offset_m (clamped to its bounds). A section with right_m + left_m < 0 (narrower
/// than nothing) is held at the middle of its bounds. @throws std::invalid_argument for fewer
/// than 4 sections.
MinCurvatureLine min_curvature_line(const std::vector<CorridorSection>& sections,
                                    const MinCurvatureParams& params = {});

/// A closed centripetal Catmull-Rom spline through `points` (the last joined to the first),
/// sampled about every `spacing_m` along each piece; the first point is the first sample, and
/// the last sample lies short of it (the line closes to it).
Path2 closed_spline(const Path2& points, double spacing_m);

/// A circuit's corridor: the track's cross-sections at its centre-line points, where a vehicle's
/// measured position may pass with its footprint `reach_m` from the edges and from the walls
/// standing on the track (section_room(), vehsim/worlds/track.hpp).
std::vector<CorridorSection> track_corridor(const Track& track, double reach_m, const std::vector<Box2>& walls = {});

/// The closed minimum-curvature line through track_corridor(track, reach_m, walls), through the
/// start (the first centre-line point), sampled about every `spacing_m`; its first point is the
/// start. `length_weight` as MinCurvatureParams's.
Path2 circuit_loop(const Track& track, const std::vector<Box2>& walls, double reach_m, double spacing_m,
                   double length_weight = 0);

/// The line of a race of `laps` laps round `loop` from its first point, run on `run_through_m`
/// past the last finish so that the vehicle crosses it at speed.
Path2 laps_line(const Path2& loop, int laps, double run_through_m);

}  // namespace vehsim
