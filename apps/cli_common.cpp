#include "cli_common.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/output_file.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/render/race_snapshot.hpp"
#include "vehsim/sim/options.hpp"
#include "vehsim/sim/plugin.hpp"

#include <cmath>
#include <cstdio>

namespace vehsim::cli {

namespace {

/// --size as WxH, or the default when it is not given.
void parse_size(const std::string& size, int default_w, int default_h, int* w, int* h) {
  *w = default_w, *h = default_h;
  if (size.empty()) return;
  char x = 0, tail = 0;
  if (std::sscanf(size.c_str(), "%d%c%d%c", w, &x, h, &tail) != 3 || (x != 'x' && x != 'X') ||
      !snapshot_size_ok(*w, *h))
    throw InputError("(command line)", "--size",
                     "expected WxH with sides of " + std::to_string(kMinSnapshotSidePx) + " to " +
                         std::to_string(kMaxSnapshotSidePx) + " pixels, got '" + size + "'");
}

}  // namespace

SnapshotOptions PictureOptions::parsed() const {
  SnapshotOptions o;
  if (view == "chase")
    throw InputError("(command line)", "--view", "chase is a view of videos; a picture is top or oblique");
  o.view = view == "oblique" ? SnapshotView::kOblique : SnapshotView::kTop;
  parse_size(size, SnapshotOptions{}.width, SnapshotOptions{}.height, &o.width, &o.height);
  return o;
}

VideoOptions PictureOptions::video() const {
  VideoOptions o;
  o.view = video_view(view).value_or(VideoView::kTop);
  o.fps = fps;
  o.speed = speed;
  parse_size(size, VideoOptions{}.width_px, VideoOptions{}.height_px, &o.width_px, &o.height_px);
  try {
    check_video_options(o, "(command line)");
  } catch (const InputError& e) {
    throw InputError(e.file(), "--" + e.field(), e.problem());
  }
  return o;
}

void write_snapshot(const World& w, const RaceResult& r, const std::string& png, const PictureOptions& p) {
  write_png(render_snapshot(race_scene(w, r), p.parsed()), png);
}

void check_video_target(const std::string& path, const std::string& flag, const PictureOptions& p) {
  p.video();
  check_video_file(path, flag);
  check_output_file(path, flag);
}

void write_race_video(const World& w, const RaceResult& r, const std::string& path, const PictureOptions& p) {
  write_video({race_video_run(w, r)}, p.video(), path);
}

GroundPoint parse_xz(const std::string& text, const char* flag) {
  double x = 0, z = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%c", &x, &z, &tail) != 2 || !std::isfinite(x) || !std::isfinite(z))
    throw InputError("(command line)", flag, "expected X,Z in metres, got '" + text + "'");
  return {x, z};
}

/// The registered racer of that name; an unknown name is the --racer flag's error.
const Racer& racer_named(const std::string& name) {
  try {
    return RacerRegistry::global().get(name);
  } catch (const UnknownRacer& e) {
    throw InputError("(command line)", "--racer", e.what());
  }
}

RaceOptions race_options(const CommonOptions& c) {
  RaceOptions o;
  o.seed = c.seed;
  o.planner_iterations = c.iterations;
  o.planner_iterations_after_solution = c.iterations_after_solution;
  o.collision_penalty = !c.no_penalty;
  return o;
}

/// One race; its racer plans on `planner_threads` (0: the machine's).
RaceResult race(const World& w, const std::string& racer, const CommonOptions& c, int planner_threads,
                BoundCache* bounds) {
  const Racer& r = racer_named(racer);
  RaceOptions o = race_options(c);
  o.planner_threads = planner_threads;
  o.bounds = bounds;
  for (const std::string& text : c.sets) set_option_text(o, r, text, "(command line)", "--set");
  return run_race(w, r, o);
}

void load_plugins(const std::vector<std::string>& plugins) {
  for (const std::string& p : plugins) load_plugin(p, RacerRegistry::global());
}

/// The racers a command races: --racer, else --vehicle's built-in, else `fallback`.
std::vector<std::string> chosen_racers(const CommonOptions& c, const std::vector<std::string>& fallback) {
  if (!c.racers.empty() && !c.vehicle.empty())
    throw InputError("(command line)", "--vehicle", "give either --racer or --vehicle, not both");
  std::vector<std::string> names = !c.racers.empty()    ? c.racers
                                   : !c.vehicle.empty() ? std::vector<std::string>{c.vehicle}
                                                        : fallback;
  for (const std::string& n : names) racer_named(n);  // unknown names fail here
  return names;
}

std::string fmt(double v, const char* f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace vehsim::cli
