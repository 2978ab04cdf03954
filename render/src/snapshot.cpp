#include "vehsim/render/snapshot.hpp"

#include "drawing.hpp"
#include "offscreen_context.hpp"
#include "scene_drawer.hpp"

#include <GL/gl.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace vehsim {

using namespace detail;

void speed_colour(double speed, double vmax, double rgb[3]) {
  // Blue (slow) -> cyan -> green -> yellow -> red (fast).
  static const double stops[5][3] = {
      {0.15, 0.20, 0.85}, {0.0, 0.75, 0.95}, {0.10, 0.80, 0.20}, {0.98, 0.85, 0.05}, {0.90, 0.10, 0.05}};
  const double u = std::clamp(speed / std::max(vmax, 1e-9), 0.0, 1.0) * 4;
  const int k = std::min(3, static_cast<int>(u));
  const double f = u - k;
  for (int c = 0; c < 3; ++c) rgb[c] = stops[k][c] + f * (stops[k + 1][c] - stops[k][c]);
}

TopViewProjection top_view_projection(const World& w, int width, int height) {
  const TerrainGrid& g = w.grid;
  const double wm = g.x_high_m - g.x_low_m, hm = g.z_high_m - g.z_low_m;
  const double aw = width - 2 * kPadPx, ah = height - kTitleBandPx - 2 * kPadPx;
  const double s = std::min(aw / wm, ah / hm);
  const double cx = width / 2.0, cy = kTitleBandPx + kPadPx + ah / 2;
  const double xc = 0.5 * (g.x_low_m + g.x_high_m), zc = 0.5 * (g.z_low_m + g.z_high_m);
  return {xc - cx / s, zc + cy / s, s, width, height};
}

Image render_snapshot(const SnapshotScene& scene, const SnapshotOptions& opt) {
  if (!scene.world) throw std::invalid_argument("render_snapshot: no world");
  if (!snapshot_size_ok(opt.width, opt.height))
    throw std::invalid_argument("render_snapshot: size must be " + std::to_string(kMinSnapshotSidePx) + ".." +
                                std::to_string(kMaxSnapshotSidePx) + " pixels a side");
  const int ss = std::clamp(opt.supersample, 1, 4);
  const int W = opt.width * ss, H = opt.height * ss;
  auto ctx = OffscreenContext::create(W, H);
  SceneDrawer(scene, opt, ss).draw();
  return downsample(ctx->pixels(), W, H, ss, opt.width, opt.height);
}

}  // namespace vehsim
