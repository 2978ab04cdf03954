#include "vehsim/render/video.hpp"

#include "drawing.hpp"
#include "offscreen_context.hpp"
#include "scene_drawer.hpp"
#include "video_encoder.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace vehsim {

using namespace detail;

std::optional<VideoView> video_view(std::string_view name) {
  if (name == "top") return VideoView::kTop;
  if (name == "oblique") return VideoView::kOblique;
  if (name == "chase") return VideoView::kChase;
  return std::nullopt;
}

const char* to_string(VideoView v) {
  switch (v) {
    case VideoView::kTop: return "top";
    case VideoView::kOblique: return "oblique";
    case VideoView::kChase: return "chase";
  }
  return "?";
}

void check_video_options(const VideoOptions& o, const std::string& path) {
  char what[160];
  if (!(o.fps >= kMinVideoFps && o.fps <= kMaxVideoFps)) {
    std::snprintf(what, sizeof what, "%g frames per second is not between %g and %g", o.fps, kMinVideoFps,
                  kMaxVideoFps);
    throw InputError(path, "fps", what);
  }
  if (!(o.speed >= kMinVideoSpeed && o.speed <= kMaxVideoSpeed)) {
    std::snprintf(what, sizeof what, "%g is not between %g and %g", o.speed, kMinVideoSpeed, kMaxVideoSpeed);
    throw InputError(path, "speed", what);
  }
  if (!snapshot_size_ok(o.width_px, o.height_px) || o.width_px % 2 || o.height_px % 2) {
    std::snprintf(what, sizeof what, "%dx%d: each side must be even and %d to %d pixels", o.width_px, o.height_px,
                  kMinSnapshotSidePx, kMaxSnapshotSidePx);
    throw InputError(path, "size", what);
  }
  if (o.supersample < 1 || o.supersample > 4) throw InputError(path, "supersample", "must be 1 to 4");
}

void check_video_file(const std::string& path, const std::string& field) {
  try {
    detail::check_video_container(path);
  } catch (const InputError& e) {
    throw InputError(path, field, e.problem());
  }
}

long video_frame_count(double duration_s, const VideoOptions& o) {
  return static_cast<long>(std::ceil(std::max(0.0, duration_s) * o.fps / o.speed - 1e-9)) + 1;
}

namespace {

constexpr Rgb kMarker{1.0, 0.0, 1.0};  // the vehicle, in a colour no other drawing uses
constexpr Rgb kMarkerRim{0.0, 0.0, 0.0};
constexpr Rgb kPanel{0.97, 0.97, 0.98};
/// Run colours of a ghost replay, in order.
constexpr Rgb kRunColours[] = {{0.90, 0.10, 0.05}, {0.15, 0.35, 0.95}, {0.10, 0.65, 0.20},
                               {0.95, 0.60, 0.05}, {0.55, 0.15, 0.75}, {0.00, 0.60, 0.70}};
constexpr double kPlanShare = 0.45;
constexpr double kGhostTrailShare = 0.55;  // a ghost's trail, this share of its colour over white        // the planned
                                           // line, this share of its colour over the ground
constexpr double kTrailWidthPx = 5;        // as in snapshots
constexpr double kMarkerRadiusPx = 9;      // at least, at 1x
constexpr double kFlashS = 0.6;            // a collision's ring grows this long where it happened
constexpr double kFlashRadiusPx = 40;      // its largest radius, at 1x
constexpr double kChaseBackM = 24;         // the chase camera: this far behind the vehicle,
constexpr double kChaseUpM = 11;           // this high above it,
constexpr double kChaseAheadM = 12;        // looking at a point this far ahead of it,
constexpr double kChaseHeadingTauS = 0.8;  // turning with the heading smoothed over this time.
constexpr double kChaseNearM = 0.5;

/// A run at one time: its position interpolated between the samples around it.
struct RunState {
  GroundPoint p{0, 0};
  double y = 0, speed = 0, heading = 0;
  int collisions = 0;
  std::size_t next = 0;  ///< the first sample after the time
};

RunState state_at(const SnapshotScene& s, double t) {
  const auto& d = s.driven;
  const auto it = std::upper_bound(d.begin(), d.end(), t, [](double v, const auto& q) { return v < q.t_s; });
  const std::size_t k = static_cast<std::size_t>(it - d.begin());
  if (k == 0) return {d.front().p_m, d.front().y_m, d.front().speed_mps, d.front().heading_rad, 0, 0};
  const auto& a = d[k - 1];
  if (k == d.size()) return {a.p_m, a.y_m, a.speed_mps, a.heading_rad, a.collisions, k};
  const auto& b = d[k];
  const double f = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 0;
  return {a.p_m + f * (b.p_m - a.p_m),
          a.y_m + f * (b.y_m - a.y_m),
          a.speed_mps + f * (b.speed_mps - a.speed_mps),
          a.heading_rad,
          a.collisions,
          k};
}

Rgb mix(const Rgb& a, const Rgb& b, double share_a) {
  return {a.r * share_a + b.r * (1 - share_a), a.g * share_a + b.g * (1 - share_a),
          a.b * share_a + b.b * (1 - share_a)};
}

/// A rectangle of the frame (pixels, y down), saved before an overlay covers it.
struct SavedRect {
  int x, y, w, h;
  std::vector<std::uint8_t> rgba;
};

/// Renders the frames of a video and hands them to the encoder. In the top and oblique views the
/// scene that does not move is drawn once and each trail grows in place; what moves (markers,
/// readout, flashes) is drawn over it and the pixels under it put back after the frame is read.
/// The chase view draws every frame whole from its camera.
class VideoMaker {
 public:
  VideoMaker(const std::vector<VideoRun>& runs, const VideoOptions& opt)
      : runs_(runs),
        opt_(opt),
        ss_(opt.supersample),
        W_(opt.width_px * ss_),
        H_(opt.height_px * ss_),
        chase_(opt.view == VideoView::kChase),
        base_(base_scene(runs)),
        snap_{opt.width_px, opt.height_px, opt.view == VideoView::kTop ? SnapshotView::kTop : SnapshotView::kOblique,
              ss_},
        ctx_(OffscreenContext::create(W_, H_)),
        d_(base_, snap_, ss_),
        drawn_(runs.size()),
        end_s_(0) {
    if (runs.size() > 1) standings_.emplace(runs);
    for (const VideoRun& r : runs) end_s_ = std::max(end_s_, r.scene.driven.back().t_s);
  }

  void make(VideoEncoder& out) {
    const long frames = video_frame_count(end_s_, opt_);
    if (!chase_) draw_still();
    for (long k = 0; k < frames; ++k) {
      const double t = std::min(end_s_, static_cast<double>(k) * opt_.speed / opt_.fps);
      if (chase_) {
        aim_chase(t, k == 0);
        draw_still();
        drawn_.assign(runs_.size(), Drawn{});
      }
      d_.enter_view();
      for (std::size_t i = 0; i < runs_.size(); ++i) grow_trail(i, t);
      glDepthMask(GL_FALSE);
      d_.canvas().pixel_space();
      draw_crosses(t);
      draw_moving(t);
      out.add(downsample(ctx_->pixels(), W_, H_, ss_, opt_.width_px, opt_.height_px));
      restore();
      glDepthMask(GL_TRUE);
    }
  }

 private:
  /// How far a run's trail is drawn: up to `p` at time `t_s`, samples before `next` done.
  struct Drawn {
    std::size_t next = 0;
    bool started = false;
    GroundPoint p{0, 0};
    double y = 0;
    int collisions = 0;
  };

  static SnapshotScene base_scene(const std::vector<VideoRun>& runs) {
    SnapshotScene s = runs.front().scene;
    if (runs.size() > 1) {
      char title[160];
      std::snprintf(title, sizeof title, "%s  GHOST REPLAY OF %zu RUNS", s.world->name.c_str(), runs.size());
      s.title = title;
    }
    return s;
  }
  bool ghost() const { return runs_.size() > 1; }
  Rgb run_colour(std::size_t i) const { return kRunColours[i % std::size(kRunColours)]; }

  /// The scene that does not move: ground, walls, planned lines, goal, start, title, legend.
  void draw_still() {
    d_.draw_world();
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      colour(mix(ghost() ? run_colour(i) : kPlan, kGround, kPlanShare));
      const auto& plan = runs_[i].scene.planned_path;
      for (std::size_t k = 1; k < plan.size(); ++k)
        d_.line3(plan[k - 1], d_.on_ground(plan[k - 1], 0.2), plan[k], d_.on_ground(plan[k], 0.2), 2.0);
    }
    colour(kGoal);
    d_.circle_m(base_.world->goal_ground(), base_.goal_radius_m, 0.2, 3.0, true);
    d_.draw_markers();
    glDepthMask(GL_FALSE);
    d_.canvas().pixel_space();
    d_.draw_title();
    if (!ghost()) d_.draw_legend();
    if (!base_.world->ground.flat()) d_.draw_relief_note();
    if (opt_.view == VideoView::kTop) d_.draw_scale_bar();
    glDepthMask(GL_TRUE);
  }

  /// The trail of run i from where it was drawn to time t.
  void grow_trail(std::size_t i, double t) {
    const SnapshotScene& s = runs_[i].scene;
    Drawn& dr = drawn_[i];
    const RunState now = state_at(s, t);
    if (!dr.started) {
      dr = {0, true, s.driven.front().p_m, d_.at_sample(s.driven.front(), 0.25), 0};
    }
    auto segment_to = [&](const GroundPoint& p, double y, double speed) {
      if (ghost()) {
        colour(mix(run_colour(i), Rgb{1, 1, 1}, kGhostTrailShare));  // lighter than the marker
      } else {
        double rgb[3];
        speed_colour(speed, d_.speed_scale_mps(), rgb);
        glColor3d(rgb[0], rgb[1], rgb[2]);
      }
      d_.line3(dr.p, dr.y, p, y, kTrailWidthPx);
      dr.p = p;
      dr.y = y;
    };
    for (; dr.next < now.next; ++dr.next) {
      const auto& q = s.driven[dr.next];
      segment_to(q.p_m, d_.at_sample(q, 0.25), q.speed_mps);
    }
    SnapshotScene::Sample at{t, now.p, now.speed, now.heading, now.y, now.collisions};
    segment_to(now.p, d_.at_sample(at, 0.25), now.speed);
  }

  /// Collision crosses, kept where each happened from then on (drawn into the still scene).
  void draw_crosses(double t) {
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      const auto& d = runs_[i].scene.driven;
      Drawn& dr = drawn_[i];
      for (std::size_t k = 1; k < d.size() && d[k].t_s <= t; ++k) {
        if (d[k].collisions <= d[k - 1].collisions || d[k].collisions <= dr.collisions) continue;
        dr.collisions = d[k].collisions;
        double x, y;
        if (!pixel_of(d[k], &x, &y)) continue;
        colour(kCollision);
        const double r = 9 * ss_;
        d_.canvas().segment(x - r, y - r, x + r, y + r, 3 * ss_);
        d_.canvas().segment(x - r, y + r, x + r, y - r, 3 * ss_);
      }
    }
  }

  bool pixel_of(const SnapshotScene::Sample& q, double* x, double* y) const {
    return d_.to_px(q.p_m, d_.at_sample(q, 0.25), x, y);
  }

  /// Markers, collision flashes and the readout or leaderboard, over the still scene.
  void draw_moving(double t) {
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      const RunState now = state_at(runs_[i].scene, t);
      draw_flashes(runs_[i].scene, t);
      draw_marker(runs_[i].scene, now, ghost() ? run_colour(i) : kMarker);
    }
    if (ghost())
      draw_leaderboard(t);
    else
      draw_readout(t);
  }

  /// The vehicle where it is: the drone a disc, the car its body's rectangle along its heading,
  /// each at least kMarkerRadiusPx across so that it shows at any map size, and centred on the
  /// vehicle (no mark on one side), so that its middle is where the vehicle is.
  void draw_marker(const SnapshotScene& s, const RunState& now, const Rgb& fill) {
    double x, y;
    const SnapshotScene::Sample at{0, now.p, now.speed, now.heading, now.y, 0};
    if (!pixel_of(at, &x, &y)) return;
    const double r = kMarkerRadiusPx * ss_, rim = 1.5 * ss_;
    if (s.vehicle != VehicleKind::kCar) {
      save(x - r - 2 * rim, y - r - 2 * rim, x + r + 2 * rim, y + r + 2 * rim);
      colour(kMarkerRim);
      d_.canvas().disc(x, y, r + rim);
      colour(fill);
      d_.canvas().disc(x, y, r);
      return;
    }
    const GroundPoint f = s.car_half_length_m * GroundPoint(std::cos(now.heading), std::sin(now.heading));
    const GroundPoint l = s.car_half_width_m * GroundPoint(-std::sin(now.heading), std::cos(now.heading));
    double cx[4], cy[4];
    const GroundPoint corners[4] = {now.p + f + l, now.p + f - l, now.p - f - l, now.p - f + l};
    for (int k = 0; k < 4; ++k) {
      const SnapshotScene::Sample c{0, corners[k], 0, 0, now.y, 0};
      if (!pixel_of(c, &cx[k], &cy[k])) return;
    }
    const double half_px = 0.5 * std::hypot(cx[0] - cx[3], cy[0] - cy[3]);
    const double grow = half_px > 0 ? std::max(1.0, r / half_px) : 1.0;
    double lo_x = x, hi_x = x, lo_y = y, hi_y = y;
    for (int k = 0; k < 4; ++k) {
      cx[k] = x + grow * (cx[k] - x), cy[k] = y + grow * (cy[k] - y);
      lo_x = std::min(lo_x, cx[k]), hi_x = std::max(hi_x, cx[k]), lo_y = std::min(lo_y, cy[k]),
      hi_y = std::max(hi_y, cy[k]);
    }
    save(lo_x - 3 * rim, lo_y - 3 * rim, hi_x + 3 * rim, hi_y + 3 * rim);
    colour(fill);
    glBegin(GL_QUADS);
    for (int k = 0; k < 4; ++k) glVertex2d(cx[k], cy[k]);
    glEnd();
    colour(kMarkerRim);
    for (int k = 0; k < 4; ++k) d_.canvas().segment(cx[k], cy[k], cx[(k + 1) % 4], cy[(k + 1) % 4], rim);
  }

  void draw_flashes(const SnapshotScene& s, double t) {
    const auto& d = s.driven;
    for (std::size_t k = 1; k < d.size() && d[k].t_s <= t; ++k) {
      if (d[k].collisions <= d[k - 1].collisions || t - d[k].t_s > kFlashS) continue;
      double x, y;
      if (!pixel_of(d[k], &x, &y)) continue;
      const double share = (t - d[k].t_s) / kFlashS, r = (10 + share * (kFlashRadiusPx - 10)) * ss_;
      save(x - r - 4 * ss_, y - r - 4 * ss_, x + r + 4 * ss_, y + r + 4 * ss_);
      colour(kCollision);
      d_.canvas().ring(x, y, r, 4 * ss_);
    }
  }

  /// Time, speed and collisions at the right of the title band.
  void draw_readout(double t) {
    const VideoRun& run = runs_.front();
    const RunState now = state_at(run.scene, t);
    char buf[128], lap[32] = "";
    const SnapshotScene& s = run.scene;
    if (s.laps > 0) std::snprintf(lap, sizeof lap, "LAP %d/%d   ", s.lap_at(t), s.laps);
    if (run.finish_s && t >= *run.finish_s - 1e-9)
      std::snprintf(buf, sizeof buf, "FINISHED %.2f S   %d COLLISIONS", *run.finish_s, now.collisions);
    else
      std::snprintf(buf, sizeof buf, "%sT %6.2f S   %5.1f M/S   %d COLLISIONS", lap, t, now.speed, now.collisions);
    draw_text_right(buf, 0);
  }

  /// The runs in race order, each with its gap to the leader, or its finish time once finished.
  void draw_leaderboard(double t) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "T %6.2f S", t);
    draw_text_right(buf, 0);
    const double px = unit() / 2 * ss_, line = 10 * px, x0 = kPadPx * ss_, y0 = (kTitleBandPx + 6) * ss_;
    double width = 0;
    std::vector<std::pair<std::size_t, std::string>> rows;
    const std::vector<Standing> order = standings_->at(t);
    for (std::size_t place = 0; place < order.size(); ++place) {
      const Standing& st = order[place];
      const VideoRun& r = runs_[st.run];
      if (st.finished)
        std::snprintf(buf, sizeof buf, "%zu %s  FINISHED %.2f S", place + 1, r.label.c_str(), *r.finish_s);
      else if (place == 0)
        std::snprintf(buf, sizeof buf, "%zu %s  %.1f M/S", place + 1, r.label.c_str(), state_at(r.scene, t).speed);
      else
        std::snprintf(buf, sizeof buf, "%zu %s  +%.2f S  +%.0f M", place + 1, r.label.c_str(), st.gap_s, st.gap_m);
      rows.emplace_back(st.run, buf);
      width = std::max(width, Canvas::text_width(buf, px));
    }
    const double box_w = width + 12 * px + line, box_h = line * rows.size() + 4 * px;
    save(x0, y0, x0 + box_w, y0 + box_h);
    colour(kPanel);
    d_.canvas().rect(x0, y0, x0 + box_w, y0 + box_h);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const double y = y0 + 2 * px + line * k;
      colour(run_colour(rows[k].first));
      d_.canvas().rect(x0 + 3 * px, y, x0 + 3 * px + 7 * px, y + 7 * px);
      colour(kText);
      d_.canvas().text(x0 + 6 * px + line, y, rows[k].second, px);
    }
  }

  /// Text at the right of the title band, as large as fits beside the title.
  void draw_text_right(const std::string& text, double row) {
    const double title_w = Canvas::text_width(base_.title, unit() * ss_);
    const double room = W_ - title_w - 3 * kPadPx * ss_;
    const double px =
        std::max(1.0 * ss_, std::min(unit() * 0.75 * ss_, room / std::max(1.0, Canvas::text_width(text, 1))));
    const double w = Canvas::text_width(text, px), x = W_ - kPadPx * ss_ - w;
    const double y = (kTitleBandPx * ss_ - 7 * px) / 2 + row;
    save(x - 4 * px, 0, W_, kTitleBandPx * ss_);
    colour(kBackground);
    d_.canvas().rect(x - 4 * px, 0, W_, kTitleBandPx * ss_);
    colour(kText);
    d_.canvas().text(x, y, text, px);
  }
  double unit() const { return std::clamp(opt_.width_px / 400.0, 2.0, 4.0); }

  /// Keeps the pixels of a rectangle (frame pixels, y down) to put back after the frame.
  void save(double x0, double y0, double x1, double y1) {
    if (chase_) return;  // the chase view draws every frame anew
    const int a = std::clamp(static_cast<int>(std::floor(x0)), 0, W_),
              b = std::clamp(static_cast<int>(std::ceil(x1)), 0, W_);
    const int c = std::clamp(static_cast<int>(std::floor(y0)), 0, H_),
              e = std::clamp(static_cast<int>(std::ceil(y1)), 0, H_);
    if (b <= a || e <= c) return;
    SavedRect r{a, H_ - e, b - a, e - c, std::vector<std::uint8_t>(static_cast<std::size_t>(b - a) * (e - c) * 4)};
    glReadPixels(r.x, r.y, r.w, r.h, GL_RGBA, GL_UNSIGNED_BYTE, r.rgba.data());
    saved_.push_back(std::move(r));
  }
  /// Puts the saved rectangles back, the last saved first.
  void restore() {
    if (saved_.empty()) return;
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, W_, 0, H_, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (auto it = saved_.rbegin(); it != saved_.rend(); ++it) {
      glRasterPos2i(it->x, it->y);
      glDrawPixels(it->w, it->h, GL_RGBA, GL_UNSIGNED_BYTE, it->rgba.data());
    }
    saved_.clear();
  }

  /// Points the chase camera at the first run at time t, its heading smoothed.
  void aim_chase(double t, bool first) {
    const RunState now = state_at(runs_.front().scene, t);
    const GroundPoint v = now.speed * GroundPoint(std::cos(now.heading), std::sin(now.heading));
    if (first) {
      const auto& plan = runs_.front().scene.planned_path;
      chase_dir_ = plan.size() > 1 && (plan[1] - plan[0]).norm() > 0 ? GroundPoint((plan[1] - plan[0]).normalized())
                                                                     : GroundPoint(0, 1);
    }
    const double share = 1 - std::exp(-opt_.speed / opt_.fps / kChaseHeadingTauS);
    if (v.norm() > 0.5) chase_dir_ = (chase_dir_ + share * (v.normalized() - chase_dir_)).normalized();
    const TerrainGrid& g = base_.world->grid;
    const double span = std::max(g.x_high_m - g.x_low_m, g.z_high_m - g.z_low_m);
    const GroundPoint eye_g = now.p - kChaseBackM * chase_dir_, look_g = now.p + kChaseAheadM * chase_dir_;
    const double ground = base_.world->has_heightfield ? ground_height_m(*base_.world, now.p) : 0.0;
    const Eigen::Vector3d eye = ObliqueCamera::gl(eye_g, std::max(now.y, ground) + kChaseUpM);
    const Eigen::Vector3d look = ObliqueCamera::gl(look_g, std::max(now.y, ground));
    d_.set_camera(look_at_camera(eye, look, W_, H_, kTitleBandPx * ss_, kChaseNearM, 3 * span + 100));
  }

  const std::vector<VideoRun>& runs_;
  const VideoOptions& opt_;
  const int ss_, W_, H_;
  const bool chase_;
  const SnapshotScene base_;
  const SnapshotOptions snap_;
  std::unique_ptr<OffscreenContext> ctx_;
  SceneDrawer d_;
  std::vector<Drawn> drawn_;
  std::vector<SavedRect> saved_;
  GroundPoint chase_dir_{0, 1};
  double end_s_;
  std::optional<GhostStandings> standings_;  ///< a ghost replay's
};

}  // namespace

void write_video(const std::vector<VideoRun>& runs, const VideoOptions& opt, const std::string& path) {
  check_video_options(opt, path);
  if (runs.empty()) throw std::invalid_argument("write_video: no runs");
  for (const VideoRun& r : runs) {
    if (!r.scene.world || r.scene.driven.empty())
      throw std::invalid_argument("write_video: a run without its world or samples");
    if (r.scene.world != runs.front().scene.world) throw std::invalid_argument("write_video: runs of different worlds");
  }
  VideoEncoder out(path, opt.width_px, opt.height_px, opt.fps);
  VideoMaker(runs, opt).make(out);
  out.finish();
}

}  // namespace vehsim
