#include "vehsim/worlds/race_checks.hpp"

#include "vehsim/worlds/clearance.hpp"
#include "vehsim/worlds/free_space_grid.hpp"
#include "vehsim/worlds/ground.hpp"
#include "vehsim/worlds/region.hpp"
#include "vehsim/worlds/track.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace vehsim {

namespace {

constexpr double kGoalInsetM = 0.05;         // a goal region thinner than this cannot be planned into
constexpr double kReachabilityCellM = 0.5;   // free-space raster for the reachability proof
constexpr int kReachabilityMaxCells = 4096;  // per side; coarser cells on regions over 2 km across

std::string fmt_point(const GroundPoint& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}

}  // namespace

double goal_radius_in_plane_m(const World& w, double altitude_m) {
  const double dy = altitude_m - w.goal_m.y();
  const double r_sq = w.goal_tolerance_m * w.goal_tolerance_m - dy * dy;
  return r_sq > 0 ? std::sqrt(r_sq) : 0.0;
}

double height_at_goal_m(const World& w, double ride_height_m) {
  return (w.has_heightfield ? w.goal_m.y() : w.start_m.y()) + ride_height_m;
}

namespace {

/// A circuit is raced on its track: refuses one narrower than the vehicle at some point, and
/// walls that leave the vehicle no way past them.
void check_circuit_width(const World& w, double radius_m, const std::string& vehicle) {
  const Track& t = *w.track;
  char what[320];
  if (!w.walls.empty() && !WallClearance(w, radius_m).point_free(w.start_ground())) {
    std::snprintf(what, sizeof what, "a wall stands within the %s's %.2f m of the start %s", vehicle.c_str(), radius_m,
                  fmt_point(w.start_ground()).c_str());
    throw InputError(w.source_path, "walls", what);
  }
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const TrackPoint& p = t.points[i];
    if (p.left_m + p.right_m < 2 * radius_m) {
      std::snprintf(what, sizeof what, "the track is %.2f m wide at %s, narrower than the %s (%.2f m across)",
                    p.left_m + p.right_m, fmt_point(p.centre_m).c_str(), vehicle.c_str(), 2 * radius_m);
      throw InputError(t.source_path, "row " + std::to_string(p.row), what);
    }
    if (w.walls.empty()) continue;
    const SectionRoom room = section_room(t, i, radius_m, w.walls);
    if (room.blocked && room.wall < w.walls.size()) {
      std::snprintf(what, sizeof what, "the walls leave the %s no way across the track at %s (row %zu)",
                    vehicle.c_str(), fmt_point(p.centre_m).c_str(), p.row);
      throw InputError(w.source_path, "walls[" + std::to_string(room.wall) + "]", what);
    }
  }
}

}  // namespace

void check_race_input(const World& w, double radius_m, double altitude_m, const std::string& vehicle,
                      double max_grade) {
  if (w.is_circuit()) return check_circuit_width(w, radius_m, vehicle);
  const GroundPoint s = w.start_ground();
  const TerrainGrid& g = w.grid;
  char what[320];
  if (g.is_wall(g.index_x(s.x()), g.index_z(s.y()))) {
    std::snprintf(what, sizeof what, "%s lies inside wall cell (%d, %d)", fmt_point(s).c_str(), g.index_x(s.x()),
                  g.index_z(s.y()));
    throw InputError(w.source_path, w.start_field, what);
  }
  const WallClearance exact(w, radius_m);
  if (!exact.point_free(s)) {
    std::snprintf(what, sizeof what, "a %s of radius %.2f m at %s overlaps a wall or the map edge", vehicle.c_str(),
                  radius_m, fmt_point(s).c_str());
    throw InputError(w.source_path, w.start_field, what);
  }
  const double goal_r = goal_radius_in_plane_m(w, altitude_m);
  if (goal_r <= kGoalInsetM) {
    std::snprintf(what, sizeof what, "%.2f m cannot be reached from the %s's height %.2f m above goal_pos",
                  w.goal_tolerance_m, vehicle.c_str(), altitude_m - w.goal_m.y());
    throw InputError(w.source_path, "goal_tolerance", what);
  }
  const Box2 region = race_region(w);
  const bool limited = w.has_heightfield && std::isfinite(max_grade);
  std::function<bool(const GroundPoint&)> steep;
  if (limited) steep = [&](const GroundPoint& p) { return ground_grade(w, p, kGradeBaselineM) > max_grade; };
  const double cell_m = raster_cell_m(region, kReachabilityCellM, kReachabilityMaxCells);
  if (!disc_reachable(exact, region, cell_m, steep, s, w.goal_ground(), goal_r - kGoalInsetM)) {
    if (limited) {
      std::snprintf(what, sizeof what,
                    "no way for a %s of radius %.2f m from the start into %.2f m of %s without crossing walls or "
                    "ground steeper than %.0f%% (%.1f degrees)",
                    vehicle.c_str(), radius_m, goal_r, fmt_point(w.goal_ground()).c_str(), 100 * max_grade,
                    std::atan(max_grade) * 180 / M_PI);
      throw InputError(w.source_path, "heightfield", what);
    }
    std::snprintf(what, sizeof what, "no collision-free way for a %s of radius %.2f m from the start into %.2f m of %s",
                  vehicle.c_str(), radius_m, goal_r, fmt_point(w.goal_ground()).c_str());
    throw InputError(w.source_path, w.goal_field, what);
  }
}

}  // namespace vehsim
