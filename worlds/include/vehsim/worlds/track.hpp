// Closed race tracks (circuits) in the TUM racetrack database's format, and the laps a vehicle
// drives on them.
#pragma once

#include "vehsim/core/geometry.hpp"
#include "vehsim/worlds/world.hpp"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace vehsim {

/// One row of a track file: a centre-line point and the track's width to either side of it,
/// right and left of the direction of travel.
struct TrackPoint {
  GroundPoint centre_m{0, 0};
  double right_m = 0, left_m = 0;
  std::size_t row = 0;  ///< the file's line it was read from (1-based), for errors
};

/// A line across the track at one centre-line point, from its left edge to its right edge.
/// Gate 0 is the start/finish line; the others, in order along the track, are the sector gates
/// a lap must pass so that no shortcut counts.
struct TrackGate {
  std::size_t point = 0;
  double at_m = 0;  ///< along the centre line from the start
  GroundPoint left_m{0, 0}, right_m{0, 0};
  GroundPoint forward{1, 0};  ///< unit direction of travel there
};

/// A barrier along one of the track's edges: the edge from `a_m` to `b_m`, the wall standing on
/// the side `outward` (a unit vector) points to, away from the track.
struct TrackBarrier {
  GroundPoint a_m{0, 0}, b_m{0, 0}, outward{0, 1};
  std::size_t piece = 0;  ///< the piece of track from centre-line point `piece` to the next
  bool left = true;       ///< its left edge, else its right
};

/// A closed track. The file's x is vehsim's x and its y is vehsim's z, so that a track keeps its
/// handedness (the right width stays on the right of the direction of travel) and its picture.
struct Track {
  std::string name, source_path;
  std::vector<TrackPoint> points;  ///< the centre line; the last point joins the first
  double length_m = 0;             ///< of the closed centre line
  std::vector<TrackGate> gates;    ///< gate 0 the start/finish line, then the sector gates
  /// Both edges, piece by piece, left out where another stretch of the track covers them (where
  /// the track overlaps itself, and the inside of a corner tighter than its width).
  std::vector<TrackBarrier> barriers;

  /// Unit direction of travel at point i (from its neighbours).
  GroundPoint forward(std::size_t i) const;
  GroundPoint left_edge(std::size_t i) const;
  GroundPoint right_edge(std::size_t i) const;
};

/// Most centre-line points a track file may have (the database's longest track has 1401).
constexpr std::size_t kMaxTrackPoints = 20000;
/// Farthest apart two consecutive centre-line points may be, m (the database's are about 5 m).
constexpr double kMaxTrackSpacingM = 100.0;
/// Widest the track may be to either side of its centre line, m.
constexpr double kMaxTrackSideWidthM = 100.0;
/// Sector gates are about this far apart along the track, at least two of them.
constexpr double kSectorSpacingM = 300.0;

/// Parses a TUM racetrack-database file: optional '#' comment lines (its header
/// `# x_m,y_m,w_tr_right_m,w_tr_left_m`), then rows of those four numbers, the centre line closed
/// (its last point followed by its first). A centre line may cross itself (a figure of eight);
/// its edges may overlap only there. `path` names the file in errors; the track's name is its
/// stem. @throws InputError naming the row: a row not of four finite numbers, a width not above
/// zero or over kMaxTrackSideWidthM, a point beyond kMaxMapCoordinateM, two points in one place
/// or more than kMaxTrackSpacingM apart, fewer than 4 points or more than kMaxTrackPoints, a line whose
/// end is far from its start (open), edges that overlap where the centre line does not cross
/// (a track folded onto itself).
Track parse_tum_track(const std::string& text, const std::string& path);
Track load_tum_track(const std::string& path);

/// Most laps a race may be run for.
constexpr int kMaxLaps = 100;
/// Most extra walls a circuit world file may stand on its track.
constexpr std::size_t kMaxCircuitWalls = 10000;

/// Where on cross-section i of a track a vehicle's measured position may pass: from `right_m`
/// right of the centre line to `left_m` left of it (negative: across the centre), keeping
/// `reach_m` from both edges and from every wall box. Where walls stand across the section, the
/// widest stretch left between them is taken; `blocked` when none is left, `wall` then the
/// first wall on the section (or walls.size() when the track alone is too narrow).
struct SectionRoom {
  double right_m = 0, left_m = 0;
  bool blocked = false;
  std::size_t wall = 0;
};
/// Walls are grown by `reach_m` and by half the distance to the neighbouring sections, so that a
/// wall between two sections narrows both.
SectionRoom section_room(const Track& track, std::size_t i, double reach_m, const std::vector<Box2>& walls);
/// A circuit race gives up at its laps' centre-line distance at this mean speed (at least the
/// course's 150 s, at most rules::kMaxGiveUpS): the longest race a circuit takes is its laps at
/// this speed within that hour.
constexpr double kCircuitGiveUpSpeedMps = 10.0;
/// The give-up time of `laps` laps of `track` (kCircuitGiveUpSpeedMps).
double circuit_give_up_s(const Track& track, int laps);

/// The world of a race of `laps` laps on `track`: flat open ground over the track's extent, the
/// barriers its walls, the start on the first centre-line point facing along the track (the
/// goal there too: the race ends at the laps' end, not at the goal). The name is the track's.
/// @throws InputError naming the track's file: laps not in [1, kMaxLaps], or more laps than
/// the give-up time allows at kCircuitGiveUpSpeedMps.
World circuit_world(std::shared_ptr<const Track> track, int laps);

/// The least distance a vehicle's position travels in `laps` laps of `track` from the start,
/// for a vehicle whose body reaches `radius_m` around its position. A finished lap crosses every
/// gate in order, and every cross-section whose barriers stand on both sides (the position stays
/// `radius_m` from them, so it crosses the section's middle, shortened by that much at both ends).
/// The laps are at least the chain of least distances from each such section to the next, a
/// section kept only where it does not meet the last one kept.
double least_laps_distance_m(const Track& track, int laps, double radius_m);

/// Counts the laps of a vehicle from its position at each step: a lap ends at the step whose
/// motion crosses the start/finish line forward after every sector gate in order since the last.
/// A gate crossed backward undoes its passing, so rocking across a line gains nothing, and a
/// gate the vehicle does not reach (a shortcut) leaves the lap unfinished.
class LapCounter {
 public:
  /// The vehicle starts on the start/finish line (gate 0), facing along the track.
  explicit LapCounter(const Track& track);
  /// The vehicle moved from `from` to `to` in the step that ends at `t_s`; true when the step
  /// ended a lap.
  bool step(const GroundPoint& from, const GroundPoint& to, double t_s);
  std::size_t laps() const { return lap_end_s_.size(); }
  /// When each lap ended, from the start.
  const std::vector<double>& lap_end_s() const { return lap_end_s_; }
  /// Each lap's time: the first from the standing start, the others flying.
  std::vector<double> lap_times_s() const;
  /// The gate the vehicle must cross next (0: the start/finish line).
  std::size_t next_gate() const;

 private:
  const Track& track_;
  long passed_ = 0;  ///< gates passed in order since the start, less those crossed back
  std::vector<double> lap_end_s_;
};

}  // namespace vehsim
