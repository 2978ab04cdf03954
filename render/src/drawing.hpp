// Drawing in the current GL context: colours, triangle batches, a pixel-space canvas with text,
// and the oblique view's camera. Internal to vehsim_render.
#pragma once

#include "font5x7.hpp"
#include "vehsim/render/snapshot.hpp"

#include <GL/gl.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace vehsim::detail {

struct Rgb {
  double r, g, b;
};
constexpr Rgb kBackground{0.93, 0.94, 0.96};
constexpr Rgb kGround{0.80, 0.86, 0.72};
constexpr Rgb kGridLine{0.70, 0.76, 0.62};
constexpr Rgb kWall{0.30, 0.31, 0.35};
constexpr Rgb kTrack{0.66, 0.67, 0.70};  ///< a circuit's surface
constexpr Rgb kStart{0.10, 0.70, 0.20};
constexpr Rgb kGoal{0.85, 0.10, 0.10};
constexpr Rgb kPlan{0.15, 0.35, 0.95};
constexpr Rgb kPose{0.05, 0.05, 0.05};
constexpr Rgb kCollision{1.0, 0.0, 0.9};
constexpr Rgb kText{0.05, 0.05, 0.08};
constexpr Rgb kContour{0.45, 0.40, 0.28};
constexpr Rgb kShadow{0.35, 0.38, 0.33};  // a flying drone's track on the ground

inline void colour(const Rgb& c, double shade = 1.0) { glColor3d(c.r * shade, c.g * shade, c.b * shade); }

/// The ground's colour at `height_share` of the height range (0 lowest, 1 highest) lit by
/// `lit` (1 for level ground; clamped to 0.6-1.1).
inline Rgb ground_colour(double height_share, double lit) {
  const double shade = std::clamp(lit, 0.6, 1.1);
  return {kGround.r * (0.9 + 0.2 * height_share) * shade, kGround.g * (0.95 + 0.05 * height_share) * shade,
          kGround.b * (0.9 + 0.1 * height_share) * shade};
}

/// Coloured triangles gathered and drawn at once through client vertex arrays: immediate mode
/// costs a call per vertex, too slow for the half million triangles of a large heightfield.
class TriangleBatch {
 public:
  void colour(const Rgb& c, double shade = 1.0) {
    rgb_now_[0] = static_cast<float>(c.r * shade);
    rgb_now_[1] = static_cast<float>(c.g * shade);
    rgb_now_[2] = static_cast<float>(c.b * shade);
  }
  /// A triangle in the current drawing space's coordinates.
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    for (const Eigen::Vector3d* v : {&a, &b, &c}) {
      for (int k = 0; k < 3; ++k) xyz_.push_back(static_cast<float>((*v)[k]));
      rgb_.insert(rgb_.end(), rgb_now_, rgb_now_ + 3);
    }
  }
  void draw() {
    if (xyz_.empty()) return;
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, xyz_.data());
    glColorPointer(3, GL_FLOAT, 0, rgb_.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(xyz_.size() / 3));
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
    xyz_.clear();
    rgb_.clear();
  }

 private:
  std::vector<float> xyz_, rgb_;
  float rgb_now_[3] = {0, 0, 0};
};

/// Drawing in pixel coordinates of the (supersampled) frame: x right, y down.
class Canvas {
 public:
  Canvas(int w, int h, double ss) : w_(w), h_(h), ss_(ss) {}
  double ss() const { return ss_; }
  void pixel_space() const {
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, w_, h_, 0, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
  }
  void rect(double x0, double y0, double x1, double y1) const {
    glBegin(GL_QUADS);
    glVertex2d(x0, y0);
    glVertex2d(x1, y0);
    glVertex2d(x1, y1);
    glVertex2d(x0, y1);
    glEnd();
  }
  void disc(double cx, double cy, double r) const {
    glBegin(GL_TRIANGLE_FAN);
    glVertex2d(cx, cy);
    for (int k = 0; k <= 48; ++k)
      glVertex2d(cx + r * std::cos(2 * M_PI * k / 48), cy + r * std::sin(2 * M_PI * k / 48));
    glEnd();
  }
  void ring(double cx, double cy, double r, double width) const {
    glBegin(GL_TRIANGLE_STRIP);
    for (int k = 0; k <= 96; ++k) {
      const double a = 2 * M_PI * k / 96;
      glVertex2d(cx + (r - width / 2) * std::cos(a), cy + (r - width / 2) * std::sin(a));
      glVertex2d(cx + (r + width / 2) * std::cos(a), cy + (r + width / 2) * std::sin(a));
    }
    glEnd();
  }
  void segment(double x0, double y0, double x1, double y1, double width) const {
    const double dx = x1 - x0, dy = y1 - y0, l = std::hypot(dx, dy);
    if (l <= 0) return;
    const double nx = -dy / l * width / 2, ny = dx / l * width / 2;
    glBegin(GL_QUADS);
    glVertex2d(x0 + nx, y0 + ny);
    glVertex2d(x1 + nx, y1 + ny);
    glVertex2d(x1 - nx, y1 - ny);
    glVertex2d(x0 - nx, y0 - ny);
    glEnd();
  }
  /// Text with its top-left corner at (x, y), `px` pixels per font pixel.
  void text(double x, double y, const std::string& s, double px) const {
    glBegin(GL_QUADS);
    font::for_each_pixel(s, x, y, px, [px](double x0, double y0) {
      glVertex2d(x0, y0);
      glVertex2d(x0 + px, y0);
      glVertex2d(x0 + px, y0 + px);
      glVertex2d(x0, y0 + px);
    });
    glEnd();
  }
  static double text_width(const std::string& s, double px) { return font::text_width(s, px); }

 private:
  int w_, h_;
  double ss_;
};

constexpr double kTitleBandPx = 56;  // at 1x
constexpr double kPadPx = 24;

inline double max_speed(const SnapshotScene& s) {
  double v = 1.0;
  for (const auto& d : s.driven) v = std::max(v, d.speed_mps);
  return std::ceil(v);
}

/// Perspective camera of the oblique view, as OpenGL matrices. A ground point (x, z) at height y
/// goes to GL's (x, y, -z), so that the picture is not the mirror image of the top view.
struct ObliqueCamera {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity(), proj = Eigen::Matrix4d::Identity();
  double width = 1, height = 1, metres_per_px = 1;
  GroundPoint right_ground{1, 0};  ///< the camera's right on the ground plane (x, z), unit
  static Eigen::Vector3d gl(const GroundPoint& p, double y) { return {p.x(), y, -p.y()}; }
  void load() const {
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(proj.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(view.data());
  }
  /// Frame pixel (x right, y down) of a ground point at height y; false behind the camera.
  bool project(const GroundPoint& p, double y, double* px, double* py) const {
    const Eigen::Vector4d c = proj * view * gl(p, y).homogeneous();
    if (c.w() <= 1e-9) return false;
    *px = (c.x() / c.w() + 1) / 2 * width;
    *py = (1 - (c.y() / c.w() + 1) / 2) * height;
    return true;
  }
};

/// A perspective camera at `eye` looking at `centre` (GL space), with the principal point in the
/// middle of the frame below a title band of `title_px`, seeing from `near` to `far` metres.
inline ObliqueCamera look_at_camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& centre, int W, int H,
                                    double title_px, double near, double far) {
  const Eigen::Vector3d f = (centre - eye).normalized(), s = f.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector3d u = s.cross(f);
  ObliqueCamera cam;
  cam.view << s.x(), s.y(), s.z(), -s.dot(eye), u.x(), u.y(), u.z(), -u.dot(eye), -f.x(), -f.y(), -f.z(), f.dot(eye), 0,
      0, 0, 1;
  const double focal = 1.05 * std::min(W, H), cx = W / 2.0, cy = (title_px + H) / 2.0;
  const double n = near, fa = far;
  const double l = -n * cx / focal, r = n * (W - cx) / focal, t = n * cy / focal, b = -n * (H - cy) / focal;
  cam.proj << 2 * n / (r - l), 0, (r + l) / (r - l), 0, 0, 2 * n / (t - b), (t + b) / (t - b), 0, 0, 0,
      -(fa + n) / (fa - n), -2 * fa * n / (fa - n), 0, 0, -1, 0;
  cam.width = W;
  cam.height = H;
  cam.right_ground = GroundPoint(s.x(), -s.z()).normalized();
  cam.metres_per_px = (centre - eye).norm() / focal;
  return cam;
}

/// The oblique view: the whole map seen from its south-west, above.
inline ObliqueCamera oblique_camera(const World& w, int W, int H, double title_px) {
  const TerrainGrid& g = w.grid;
  const double span = std::max(g.x_high_m - g.x_low_m, g.z_high_m - g.z_low_m);
  const Eigen::Vector3d centre = ObliqueCamera::gl({0.5 * (g.x_low_m + g.x_high_m), 0.5 * (g.z_low_m + g.z_high_m)}, 0);
  const Eigen::Vector3d eye = ObliqueCamera::gl(
      {0.5 * (g.x_low_m + g.x_high_m) - 0.35 * span, 0.5 * (g.z_low_m + g.z_high_m) - 0.95 * span}, 0.75 * span);
  return look_at_camera(eye, centre, W, H, title_px, 0.05 * span, 5 * span);
}

}  // namespace vehsim::detail
