// The drawing of one scene in the current GL context, for snapshots and video frames: the ground,
// walls, paths, poses, markers and the overlay, in the top or the oblique view. Internal to
// vehsim_render.
#pragma once

#include "drawing.hpp"
#include "vehsim/worlds/track.hpp"

#include <GL/gl.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vehsim::detail {

constexpr int kCircleSegments = 96;  // polyline circles on the ground
constexpr int kDotSegments = 48;
constexpr double kLineLiftM = 0.2;      // lines float just above the ground in the oblique view
constexpr double kBarrierLinePx = 2.0;  // a circuit's barriers and start/finish line
constexpr double kGridSpacingM = 10.0;
constexpr int kLegendSteps = 100;
constexpr double kMaxContours = 25;      // contour lines across the height range, at most
constexpr double kContourLiftM = 0.05;   // contours float this far above the ground (oblique view)
constexpr double kDropLineEveryS = 1.0;  // a flying drone's drop lines to the ground, this often
constexpr int kMaxReliefCells = 160;     // per side of the oblique view's ground mesh

/// Draws one scene into the current GL context: the ground, walls, paths, poses, markers and the
/// overlay, in the view of `opt`. Ground-plane drawing is in pixels in the top view and
/// depth-tested 3D in the oblique view (widths in pixels become metres at the scene's centre).
class SceneDrawer {
 public:
  SceneDrawer(const SnapshotScene& scene, const SnapshotOptions& opt, int ss)
      : scene_(scene),
        w_(*scene.world),
        g_(w_.grid),
        opt_(opt),
        ss_(ss),
        W_(opt.width * ss),
        H_(opt.height * ss),
        cv_(W_, H_, ss),
        top_(top_view_projection(w_, opt.width, opt.height)),
        oblique_(opt.view == SnapshotView::kOblique),
        cam_(oblique_camera(w_, W_, H_, kTitleBandPx * ss)),
        vmax_(max_speed(scene)) {}

  /// The whole snapshot.
  void draw() {
    draw_world();
    draw_paths();
    draw_poses();
    draw_markers();
    draw_overlay();
  }

  /// Clears the frame and draws the ground, its grid and contours and the walls, in the view's
  /// space (left loaded for more drawing in it).
  void draw_world() {
    glViewport(0, 0, W_, H_);
    glClearColor(kBackground.r, kBackground.g, kBackground.b, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    enter_view();
    draw_ground();
    if (w_.is_circuit())
      draw_track();  // a circuit's map cells are only its extent: no grid
    else
      draw_grid();
    if (!w_.ground.flat()) draw_contours();
    draw_walls();
  }
  /// Loads the view's space: the camera with depth testing (oblique), or pixels (top).
  void enter_view() const {
    cv_.pixel_space();
    if (oblique_) {
      cam_.load();
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LEQUAL);
    }
  }
  /// In pixel space: collision crosses, title, speed legend, relief note and scale bar.
  void draw_overlay() const {
    cv_.pixel_space();
    draw_collisions();
    draw_title();
    draw_legend();
    if (!w_.ground.flat()) draw_relief_note();
    if (!oblique_) draw_scale_bar();
  }
  /// The camera of the oblique view, replaced (the chase view moves it every frame).
  void set_camera(const ObliqueCamera& cam) { cam_ = cam; }
  const ObliqueCamera& camera() const { return cam_; }
  bool oblique() const { return oblique_; }
  const Canvas& canvas() const { return cv_; }
  int supersample() const { return ss_; }
  double speed_scale_mps() const { return vmax_; }

  bool to_px(const GroundPoint& p, double y_m, double* px, double* py) const {
    if (oblique_) return cam_.project(p, y_m, px, py);
    top_.to_pixel(p, px, py);
    *px *= ss_;
    *py *= ss_;
    return true;
  }
  static void vertex(const GroundPoint& p, double y) {
    const Eigen::Vector3d v = ObliqueCamera::gl(p, y);
    glVertex3d(v.x(), v.y(), v.z());
  }
  void quad(const GroundPoint& a, const GroundPoint& b, const GroundPoint& c, const GroundPoint& d, double y) const {
    glBegin(GL_QUADS);
    for (const GroundPoint* q : {&a, &b, &c, &d}) {
      if (oblique_) {
        vertex(*q, y);
      } else {
        double x = 0, yy = 0;
        to_px(*q, y, &x, &yy);
        glVertex2d(x, yy);
      }
    }
    glEnd();
  }
  void line(const GroundPoint& a, const GroundPoint& b, double y, double width_px) const {
    if (oblique_) {
      const GroundPoint d = b - a;
      if (d.norm() <= 0) return;
      const GroundPoint n = GroundPoint(-d.y(), d.x()).normalized() * (width_px * ss_ * cam_.metres_per_px / 2);
      quad(a + n, b + n, b - n, a - n, y);
      return;
    }
    double x0, y0, x1, y1;
    if (to_px(a, y, &x0, &y0) && to_px(b, y, &x1, &y1)) cv_.segment(x0, y0, x1, y1, width_px * ss_);
  }
  /// Drawing-space coordinates of a ground point at height y: the world in the oblique view,
  /// frame pixels in the top view.
  Eigen::Vector3d space(const GroundPoint& p, double y) const {
    if (oblique_) return ObliqueCamera::gl(p, y);
    double x = 0, yy = 0;
    to_px(p, y, &x, &yy);
    return {x, yy, 0};
  }
  /// A line of `width_px` between two ground points at their heights, into `batch`.
  void batch_segment(TriangleBatch& batch, const GroundPoint& a, double ya, const GroundPoint& b, double yb,
                     double width_px) const {
    const GroundPoint d = b - a;
    if (d.norm() <= 0) return;
    if (oblique_) {
      const GroundPoint n = GroundPoint(-d.y(), d.x()).normalized() * (width_px * ss_ * cam_.metres_per_px / 2);
      const Eigen::Vector3d p0 = space(a + n, ya), p1 = space(b + n, yb), p2 = space(b - n, yb), p3 = space(a - n, ya);
      batch.add(p0, p1, p2);
      batch.add(p0, p2, p3);
      return;
    }
    const Eigen::Vector3d pa = space(a, ya), pb = space(b, yb);
    const Eigen::Vector2d t = (pb - pa).head<2>();
    const Eigen::Vector2d n2 = Eigen::Vector2d(-t.y(), t.x()).normalized() * (width_px * ss_ / 2);
    const Eigen::Vector3d n(n2.x(), n2.y(), 0);
    batch.add(pa + n, pb + n, pb - n);
    batch.add(pa + n, pb - n, pa - n);
  }

  /// A line whose ends lie at their own heights (the oblique view); as line() in the top view.
  void line3(const GroundPoint& a, double ya, const GroundPoint& b, double yb, double width_px) const {
    if (!oblique_) return line(a, b, ya, width_px);
    const GroundPoint d = b - a;
    if (d.norm() <= 0) return;
    const GroundPoint n = GroundPoint(-d.y(), d.x()).normalized() * (width_px * ss_ * cam_.metres_per_px / 2);
    glBegin(GL_QUADS);
    vertex(a + n, ya);
    vertex(b + n, yb);
    vertex(b - n, yb);
    vertex(a - n, ya);
    glEnd();
  }
  /// A vertical line from height y0 to y1 at p, facing the camera (oblique view only).
  void vertical_line(const GroundPoint& p, double y0, double y1, double width_px) const {
    const GroundPoint n = cam_.right_ground * (width_px * ss_ * cam_.metres_per_px / 2);
    glBegin(GL_QUADS);
    vertex(p - n, y0);
    vertex(p + n, y0);
    vertex(p + n, y1);
    vertex(p - n, y1);
    glEnd();
  }
  /// Height at which ground-plane drawing sits: the ground under p in the oblique view of a
  /// heightfield, plus `lift_m`; just `lift_m` otherwise (flat ground at 0).
  double on_ground(const GroundPoint& p, double lift_m) const {
    return oblique_ && w_.has_heightfield ? ground_height_m(w_, p) + lift_m : lift_m;
  }
  /// Height of a driven sample: its own in the oblique view of a heightfield, else on the ground.
  double at_sample(const SnapshotScene::Sample& d, double lift_m) const {
    return oblique_ && w_.has_heightfield ? d.y_m + lift_m : lift_m;
  }

  void dot(const GroundPoint& p, double y, double r_px) const {
    if (oblique_) {
      const double r = r_px * ss_ * cam_.metres_per_px;
      glBegin(GL_TRIANGLE_FAN);
      vertex(p, y);
      for (int k = 0; k <= kDotSegments; ++k)
        vertex(p + r * GroundPoint(std::cos(2 * M_PI * k / kDotSegments), std::sin(2 * M_PI * k / kDotSegments)), y);
      glEnd();
      return;
    }
    double x, yy;
    if (to_px(p, y, &x, &yy)) cv_.disc(x, yy, r_px * ss_);
  }
  /// A ground-plane circle (metres), drawn as a polyline so it follows the view; at height y, or
  /// draped over the ground `y` above it when `on_terrain`.
  void circle_m(const GroundPoint& c, double r_m, double y, double width_px, bool on_terrain = false) const {
    for (int k = 0; k < kCircleSegments; ++k) {
      const double a0 = 2 * M_PI * k / kCircleSegments, a1 = 2 * M_PI * (k + 1) / kCircleSegments;
      const GroundPoint p = c + r_m * GroundPoint(std::cos(a0), std::sin(a0));
      const GroundPoint q = c + r_m * GroundPoint(std::cos(a1), std::sin(a1));
      if (on_terrain)
        line3(p, on_ground(p, y), q, on_ground(q, y), width_px);
      else
        line(p, q, y, width_px);
    }
  }

  /// The ground: each heightfield cell's colour (by height, slope and light) as one texel of a
  /// texture, laid over the map rectangle in the top view and over the relief in the oblique
  /// view, whose mesh takes every stride-th sample so that it has at most kMaxReliefCells per
  /// side (llvmpipe sets up each triangle, half a million would take half a second).
  void draw_ground() const {
    const HeightField& hf = w_.ground;
    const int cx = std::max(1, hf.x_nodes - 1), cz = std::max(1, hf.z_nodes - 1);
    if (hf.flat()) {  // one colour: no texture to sample
      colour(ground_colour(0.0, 1.0));
      draw_ground_mesh(std::max(cx, cz));
      return;
    }
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
    const int tex_stride = std::max(1, (std::max(cx, cz) + max_size - 1) / std::max(1, max_size));
    const std::vector<std::uint8_t> texels = ground_texels(tex_stride);
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, (cx + tex_stride - 1) / tex_stride, (cz + tex_stride - 1) / tex_stride, 0,
                 GL_RGB, GL_UNSIGNED_BYTE, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    glEnable(GL_TEXTURE_2D);
    draw_ground_mesh(oblique_ && w_.has_heightfield
                         ? std::max(1, (std::max(cx, cz) + kMaxReliefCells - 1) / kMaxReliefCells)
                         : std::max(cx, cz));
    glDisable(GL_TEXTURE_2D);
    glDeleteTextures(1, &tex);
  }

  /// RGB per cell (every `stride`-th along each axis), rows along z.
  std::vector<std::uint8_t> ground_texels(int stride) const {
    const HeightField& hf = w_.ground;
    const int cx = std::max(1, hf.x_nodes - 1), cz = std::max(1, hf.z_nodes - 1);
    const double dx = (g_.x_high_m - g_.x_low_m) / cx, dz = (g_.z_high_m - g_.z_low_m) / cz;
    const double hmin = hf.min_height_m(), hmax = hf.max_height_m();
    auto h = [&](int a, int b) {
      return hf
          .height_m[static_cast<std::size_t>(std::min(a, hf.x_nodes - 1)) * hf.z_nodes + std::min(b, hf.z_nodes - 1)];
    };
    std::vector<std::uint8_t> out;
    for (int iz = 0; iz < cz; iz += stride)
      for (int ix = 0; ix < cx; ix += stride) {
        const double mean = 0.25 * (h(ix, iz) + h(ix + 1, iz) + h(ix, iz + 1) + h(ix + 1, iz + 1));
        const double sx = (h(ix + 1, iz) - h(ix, iz)) / dx, sz = (h(ix, iz + 1) - h(ix, iz)) / dz;
        const double lit =
            1.0 / std::sqrt(1 + sx * sx + sz * sz) * (1 - 0.3 * (sx + sz) / std::sqrt(2.0 + sx * sx + sz * sz));
        const double hn = hmax > hmin ? (mean - hmin) / (hmax - hmin) : 0.0;
        const Rgb c = ground_colour(hn, lit);
        for (double v : {c.r, c.g, c.b})
          out.push_back(static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)));
      }
    return out;
  }

  /// The textured ground as a mesh over every `stride`-th sample (a single quad when the stride
  /// spans the map: the top view and flat ground).
  void draw_ground_mesh(int stride) const {
    const HeightField& hf = w_.ground;
    const int nx = std::max(2, hf.x_nodes), nz = std::max(2, hf.z_nodes);
    std::vector<int> is, js;
    for (int i = 0; i < nx - 1; i += stride) is.push_back(i);
    for (int j = 0; j < nz - 1; j += stride) js.push_back(j);
    is.push_back(nx - 1);
    js.push_back(nz - 1);
    const bool relief = oblique_ && w_.has_heightfield;
    std::vector<float> xyz, uv;
    auto vert = [&](int i, int j) {
      const GroundPoint p(g_.x_low_m + (g_.x_high_m - g_.x_low_m) * i / (nx - 1),
                          g_.z_low_m + (g_.z_high_m - g_.z_low_m) * j / (nz - 1));
      const double y = relief ? hf.height_m[static_cast<std::size_t>(i) * hf.z_nodes + j] : 0.0;
      const Eigen::Vector3d v = space(p, y);
      for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<float>(v[k]));
      uv.push_back(static_cast<float>(static_cast<double>(i) / (nx - 1)));
      uv.push_back(static_cast<float>(static_cast<double>(j) / (nz - 1)));
    };
    for (std::size_t a = 0; a + 1 < is.size(); ++a)
      for (std::size_t b = 0; b + 1 < js.size(); ++b) {
        // Two triangles split as Bullet's: (i, j) (i, j+1) (i+1, j) and (i+1, j) (i, j+1) (i+1, j+1).
        vert(is[a], js[b]), vert(is[a], js[b + 1]), vert(is[a + 1], js[b]);
        vert(is[a + 1], js[b]), vert(is[a], js[b + 1]), vert(is[a + 1], js[b + 1]);
      }
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, xyz.data());
    glTexCoordPointer(2, GL_FLOAT, 0, uv.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(xyz.size() / 3));
    glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
  }

  /// The light 10 m grid, in the top view and over flat ground.
  void draw_grid() const {
    if (oblique_ && w_.has_heightfield) return;  // a flat grid would cut through the hills
    colour(kGridLine);
    for (double x = std::ceil(g_.x_low_m / kGridSpacingM) * kGridSpacingM; x <= g_.x_high_m; x += kGridSpacingM)
      line({x, g_.z_low_m}, {x, g_.z_high_m}, 0.01, 1.0);
    for (double z = std::ceil(g_.z_low_m / kGridSpacingM) * kGridSpacingM; z <= g_.z_high_m; z += kGridSpacingM)
      line({g_.x_low_m, z}, {g_.x_high_m, z}, 0.01, 1.0);
  }

  /// Contour spacing: 1, 2, 5, 10, ... m, the smallest giving at most kMaxContours lines.
  double contour_step_m() const {
    const double range = w_.ground.max_height_m() - w_.ground.min_height_m();
    for (double p10 = 1;; p10 *= 10)
      for (double m : {1.0, 2.0, 5.0})
        if (range / (m * p10) <= kMaxContours) return m * p10;
  }

  /// Contour lines of the ground, exact on its triangles: each triangle crossing a level gets the
  /// segment between the two edge points at that height.
  void draw_contours() const {
    const HeightField& hf = w_.ground;
    const double step = contour_step_m();
    const double dx = (g_.x_high_m - g_.x_low_m) / (hf.x_nodes - 1), dz = (g_.z_high_m - g_.z_low_m) / (hf.z_nodes - 1);
    auto corner = [&](int i, int j) {
      return Eigen::Vector3d(g_.x_low_m + i * dx, g_.z_low_m + j * dz,
                             hf.height_m[static_cast<std::size_t>(i) * hf.z_nodes + j]);
    };
    TriangleBatch batch;
    batch.colour(kContour);
    auto triangle = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
      const double lo = std::min({a.z(), b.z(), c.z()}), hi = std::max({a.z(), b.z(), c.z()});
      for (double level = std::ceil(lo / step) * step; level < hi; level += step) {
        GroundPoint ends[2];
        int n = 0;
        for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
          if ((p.z() < level) == (q.z() < level) || n == 2) continue;
          const double t = (level - p.z()) / (q.z() - p.z());
          ends[n++] = GroundPoint(p.x() + t * (q.x() - p.x()), p.y() + t * (q.y() - p.y()));
        }
        if (n == 2) batch_segment(batch, ends[0], level + kContourLiftM, ends[1], level + kContourLiftM, 1.0);
      }
    };
    for (int i = 0; i + 1 < hf.x_nodes; ++i)
      for (int j = 0; j + 1 < hf.z_nodes; ++j) {
        // Bullet's split of the cell, as ground_height_m.
        triangle(corner(i, j), corner(i, j + 1), corner(i + 1, j));
        triangle(corner(i + 1, j), corner(i, j + 1), corner(i + 1, j + 1));
      }
    batch.draw();
  }

  /// The height range and the contour spacing, above the speed legend.
  void draw_relief_note() const {
    const double px = unit() / 2 * ss_;
    char buf[96];
    std::snprintf(buf, sizeof buf, "GROUND %.1f TO %.1f M, CONTOURS EVERY %g M", w_.ground.min_height_m(),
                  w_.ground.max_height_m(), contour_step_m());
    colour(kText);
    cv_.text(W_ - kPadPx * ss_ - Canvas::text_width(buf, px), H_ - kPadPx * ss_ * 0.6 - 3 * unit() * ss_ - 22 * px, buf,
             px);
  }

  /// A circuit: its surface piece by piece, its barriers, and the start/finish line.
  void draw_track() const {
    const Track& t = *w_.track;
    const std::size_t n = t.points.size();
    colour(kTrack);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = (i + 1) % n;
      quad(t.left_edge(i), t.left_edge(k), t.right_edge(k), t.right_edge(i), 0.0);
    }
    colour(kWall);
    for (const TrackBarrier& b : t.barriers) line(b.a_m, b.b_m, kLineLiftM, kBarrierLinePx);
    colour(kText);
    line(t.gates[0].left_m, t.gates[0].right_m, kLineLiftM, kBarrierLinePx);
  }

  /// Tops in the top view; boxes with lit sides in the oblique view.
  void draw_walls() const {
    for (std::size_t k = 0; k < w_.walls.size(); ++k) {
      const Box2& b = w_.walls[k];
      const GroundPoint c0 = b.min_m, c2 = b.max_m, c1(c2.x(), c0.y()), c3(c0.x(), c2.y());
      const double top_y = oblique_ ? w_.wall_spans[k].top_m : 0.0;
      const double bottom_y = w_.has_heightfield ? w_.wall_spans[k].bottom_m : 0.0;
      if (oblique_) {
        const GroundPoint corners[4] = {c0, c1, c2, c3};
        const double shade[4] = {0.75, 1.0, 0.85, 0.6};  // faces -z, +x, +z, -x
        for (int k = 0; k < 4; ++k) {
          const GroundPoint &p = corners[k], &q = corners[(k + 1) % 4];
          colour(kWall, shade[k] * 1.3);
          glBegin(GL_QUADS);
          vertex(p, bottom_y);
          vertex(q, bottom_y);
          vertex(q, top_y);
          vertex(p, top_y);
          glEnd();
        }
      }
      colour(kWall);
      quad(c0, c1, c2, c3, top_y);
    }
  }

  /// Goal tolerance circle, planned path, and the driven trajectory coloured by speed.
  void draw_paths() const {
    colour(kGoal);
    if (!w_.is_circuit()) circle_m(w_.goal_ground(), scene_.goal_radius_m, kLineLiftM, 3.0, true);
    colour(kPlan);
    const auto& plan = scene_.planned_path;
    for (std::size_t k = 1; k < plan.size(); ++k)
      line3(plan[k - 1], on_ground(plan[k - 1], kLineLiftM), plan[k], on_ground(plan[k], kLineLiftM), 2.0);
    if (oblique_ && w_.has_heightfield && scene_.vehicle == VehicleKind::kDrone) draw_flight_shadow();
    const auto& driven = scene_.driven;
    for (std::size_t k = 1; k < driven.size(); ++k) {
      double rgb[3];
      speed_colour(driven[k].speed_mps, vmax_, rgb);
      glColor3d(rgb[0], rgb[1], rgb[2]);
      line3(driven[k - 1].p_m, at_sample(driven[k - 1], kLineLiftM + 0.05), driven[k].p_m,
            at_sample(driven[k], kLineLiftM + 0.05), 5.0);
    }
  }

  /// A flying drone over a heightfield: its track on the ground as a shadow, and a drop line
  /// from it to the ground every kDropLineEveryS.
  void draw_flight_shadow() const {
    const auto& driven = scene_.driven;
    colour(kShadow);
    for (std::size_t k = 1; k < driven.size(); ++k)
      line3(driven[k - 1].p_m, on_ground(driven[k - 1].p_m, kLineLiftM), driven[k].p_m,
            on_ground(driven[k].p_m, kLineLiftM), 3.0);
    double next = 0;
    for (const auto& d : driven) {
      if (d.t_s + 1e-9 < next) continue;
      next = d.t_s + kDropLineEveryS;
      vertical_line(d.p_m, on_ground(d.p_m, 0.0), d.y_m, 1.5);
    }
  }

  /// The vehicle every pose_every_s: the drone's disc, the car's rectangle with a heading tick.
  void draw_poses() const {
    colour(kPose);
    double next_pose = 0;
    for (const auto& d : scene_.driven) {
      if (d.t_s + 1e-9 < next_pose) continue;
      next_pose = d.t_s + scene_.pose_every_s;
      if (scene_.vehicle == VehicleKind::kCar) {
        const GroundPoint f = scene_.car_half_length_m * GroundPoint(std::cos(d.heading_rad), std::sin(d.heading_rad));
        const GroundPoint l = scene_.car_half_width_m * GroundPoint(-std::sin(d.heading_rad), std::cos(d.heading_rad));
        const GroundPoint c = d.p_m;  // body origin, the box's centre on the ground
        const GroundPoint q[4] = {c + f + l, c + f - l, c - f - l, c - f + l};
        for (int k = 0; k < 4; ++k)
          line3(q[k], on_ground(q[k], kLineLiftM + 0.1), q[(k + 1) % 4], on_ground(q[(k + 1) % 4], kLineLiftM + 0.1),
                2.0);
        line3(c, on_ground(c, kLineLiftM + 0.1), c + f, on_ground(c + f, kLineLiftM + 0.1), 2.0);  // heading tick
      } else {
        circle_m(d.p_m, scene_.vehicle_radius_m, at_sample(d, kLineLiftM + 0.1), 2.0);
      }
    }
  }

  void draw_markers() const {
    colour(kGoal);
    dot(w_.goal_ground(), on_ground(w_.goal_ground(), kLineLiftM + 0.2), 7.0);
    colour(kStart);
    dot(w_.start_ground(), on_ground(w_.start_ground(), kLineLiftM + 0.2), 8.0);
  }

  /// Crosses, in pixels on top of everything.
  void draw_collisions() const {
    colour(kCollision);
    for (const GroundPoint& c : scene_.collisions_m) {
      double x, y;
      if (!to_px(c, on_ground(c, kLineLiftM + 0.2), &x, &y)) continue;
      const double r = 9 * ss_;
      cv_.segment(x - r, y - r, x + r, y + r, 3 * ss_);
      cv_.segment(x - r, y + r, x + r, y - r, 3 * ss_);
    }
  }

  /// Font pixels per image pixel: 4 at 1600 wide, at least 2; title and legend scale with it.
  double unit() const { return std::clamp(opt_.width / 400.0, 2.0, 4.0); }

  void draw_title() const {
    colour(kText);
    const double title_px = unit() * ss_;
    cv_.text(kPadPx * ss_, (kTitleBandPx * ss_ - 7 * title_px) / 2, scene_.title, title_px);
  }

  /// Speed legend at the bottom right, clear of the title.
  void draw_legend() const {
    const double px = unit() / 2 * ss_, lw = 50 * unit() * ss_, lh = 3 * unit() * ss_;
    const double lx = W_ - kPadPx * ss_ - lw - Canvas::text_width("SPEED ", px), ly = H_ - kPadPx * ss_ * 0.6 - lh;
    for (int k = 0; k < kLegendSteps; ++k) {
      double rgb[3];
      speed_colour(vmax_ * (k + 0.5) / kLegendSteps, vmax_, rgb);
      glColor3d(rgb[0], rgb[1], rgb[2]);
      cv_.rect(lx + lw * k / kLegendSteps, ly, lx + lw * (k + 1) / kLegendSteps + 0.5, ly + lh);
    }
    colour(kText);
    const double label_y = ly - 9 * px;
    cv_.text(lx, label_y, "0", px);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f M/S", vmax_);
    cv_.text(lx + lw - Canvas::text_width(buf, px), label_y, buf, px);
    cv_.text(lx + lw + 6 * px, ly, "SPEED", px);
  }

  /// A round length near a sixth of the map's width, bottom left of the map (top view only).
  void draw_scale_bar() const {
    const double span = (g_.x_high_m - g_.x_low_m) / 6;
    const double p10 = std::pow(10, std::floor(std::log10(span)));
    const double len_m = span >= 5 * p10 ? 5 * p10 : span >= 2 * p10 ? 2 * p10 : p10;
    const double len_px = len_m * top_.scale_px_per_m * ss_;
    const double x0 = kPadPx * ss_, y0 = H_ - kPadPx * ss_ * 0.6;
    colour(kText);
    cv_.rect(x0, y0 - 4 * ss_, x0 + len_px, y0);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f M", len_m);
    cv_.text(x0 + len_px + 8 * ss_, y0 - 10 * ss_, buf, 2.0 * ss_);
  }

 private:
  const SnapshotScene& scene_;
  const World& w_;
  const TerrainGrid& g_;
  const SnapshotOptions& opt_;
  const int ss_, W_, H_;
  Canvas cv_;
  const TopViewProjection top_;
  const bool oblique_;
  ObliqueCamera cam_;
  const double vmax_;
};

}  // namespace vehsim::detail
