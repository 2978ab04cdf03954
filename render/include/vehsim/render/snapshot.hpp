// Off-screen snapshots of a world, a plan and a driven trajectory, written as PNG.
//
// Rendering runs in an off-screen OpenGL context (OSMesa, Mesa's llvmpipe) with no window system
// and no GPU. The context sits behind OffscreenContext so another backend (EGL surfaceless) can
// replace it.
#pragma once

#include "vehsim/core/car.hpp"
#include "vehsim/core/control.hpp"
#include "vehsim/core/drone.hpp"
#include "vehsim/worlds/world.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace vehsim {

/// 8-bit RGB image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  const std::uint8_t* pixel(int col, int row) const { return &rgb[(static_cast<std::size_t>(row) * width + col) * 3]; }
};

enum class SnapshotView { kTop, kOblique };

/// Sides a snapshot may have, pixels. A 4096 x 4096 snapshot (supersampled twice) peaks near
/// 0.9 GB of memory.
constexpr int kMinSnapshotSidePx = 64;
constexpr int kMaxSnapshotSidePx = 4096;
constexpr bool snapshot_size_ok(int width_px, int height_px) {
  return width_px >= kMinSnapshotSidePx && height_px >= kMinSnapshotSidePx && width_px <= kMaxSnapshotSidePx &&
         height_px <= kMaxSnapshotSidePx;
}

struct SnapshotOptions {
  int width = 1600, height = 1200;
  SnapshotView view = SnapshotView::kTop;
  int supersample = 2;  ///< render at this multiple and average down (antialiasing)
};

/// What a snapshot shows. Points are on the ground plane (x, z), metres. Vehicle sizes default
/// to the course's drone and car.
struct SnapshotScene {
  const World* world = nullptr;
  std::string title;
  VehicleKind vehicle = VehicleKind::kDrone;                  ///< drone: disc poses; car: rectangle poses
  double vehicle_radius_m = DroneParams{}.radius_m;           ///< drone disc
  double car_half_length_m = CarParams{}.chassis_half_m.z();  ///< car rectangle, along the heading
  double car_half_width_m = CarParams{}.chassis_half_m.x();
  double goal_radius_m = 10.0;  ///< drawn around the goal
  std::vector<GroundPoint> planned_path;
  struct Sample {
    double t_s;
    GroundPoint p_m;
    double speed_mps;
    double heading_rad;
    double y_m = 0;      ///< height of the measured position; drawn at it in the oblique view of a heightfield
    int collisions = 0;  ///< wall contacts up to this sample
  };
  std::vector<Sample> driven;
  std::vector<GroundPoint> collisions_m;
  double pose_every_s = 3.0;  ///< vehicle outline drawn this often along the driven trajectory
  /// A circuit race's laps asked, and when each lap driven ended (from the start).
  int laps = 0;
  std::vector<double> lap_end_s;
  /// The lap under way at time t (1-based, at most `laps`); 0 for a race without laps.
  int lap_at(double t_s) const {
    if (laps == 0) return 0;
    int k = 1;
    for (const double end : lap_end_s) k += t_s >= end ? 1 : 0;
    return k < laps ? k : laps;
  }
};

/// Maps ground points to pixels of the top view of `options` (what the tests probe).
struct TopViewProjection {
  double x0, z0, scale_px_per_m;  ///< pixel = ((x - x0) * s, (z0 - z) * s), rows downward
  int width, height;
  void to_pixel(const GroundPoint& p, double* col, double* row) const {
    *col = (p.x() - x0) * scale_px_per_m;
    *row = (z0 - p.y()) * scale_px_per_m;
  }
};
TopViewProjection top_view_projection(const World& world, int width, int height);

/// Renders the scene in an off-screen context of its own. Call it from one thread at a time (not
/// tested concurrently). Throws std::runtime_error when no off-screen backend is available.
Image render_snapshot(const SnapshotScene& scene, const SnapshotOptions& options);

void write_png(const Image& image, const std::string& path);
Image read_png(const std::string& path);

/// Colours of the legend, exposed for tests: speed colour map from 0 to vmax.
void speed_colour(double speed_mps, double max_speed_mps, double rgb[3]);

}  // namespace vehsim
