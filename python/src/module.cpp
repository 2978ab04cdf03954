// The vehsim Python extension: worlds, races, a step-by-step environment and snapshots, over the
// C++ core. Physics steps and whole races run with the GIL released.
#include "vehsim/core/output_file.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/render/race_snapshot.hpp"
#include "vehsim/sim/baseline.hpp"
#include "vehsim/sim/bound.hpp"
#include "vehsim/sim/options.hpp"
#include "vehsim/sim/plugin.hpp"
#include "vehsim/sim/race_io.hpp"
#include "vehsim/worlds/ground.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace py = pybind11;
using namespace vehsim;

namespace {

using WorldPtr = std::shared_ptr<const World>;

py::array_t<double> vec3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  auto m = a.mutable_unchecked<1>();
  for (int k = 0; k < 3; ++k) m(k) = v[k];
  return a;
}

py::array_t<double> points(const Path2& p) {
  py::array_t<double> a({static_cast<py::ssize_t>(p.size()), py::ssize_t{2}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < p.size(); ++k) m(k, 0) = p[k].x(), m(k, 1) = p[k].y();
  return a;
}

/// The timed reference as rows t, x, y, z, vx, vy, vz, ax, ay, az (y: the altitude channel, or 0).
py::array_t<double> trajectory_rows(const TimedTrajectory& t) {
  const auto& k = t.knots();
  py::array_t<double> a({static_cast<py::ssize_t>(k.size()), py::ssize_t{10}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < k.size(); ++i) {
    const double row[10] = {k[i].t_s,    k[i].p_m.x(),   k[i].y_m,        k[i].p_m.y(), k[i].v_mps.x(),
                            k[i].vy_mps, k[i].v_mps.y(), k[i].a_mps2.x(), k[i].ay_mps2, k[i].a_mps2.y()};
    for (int c = 0; c < 10; ++c) m(i, c) = row[c];
  }
  return a;
}

py::dict plan_dict(const RacePlan& p) {
  py::dict d;
  d["path"] = points(p.path);
  d["racing_line"] = points(p.racing_line);
  d["trajectory"] = trajectory_rows(p.trajectory);
  d["trajectory_columns"] = py::make_tuple("t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az");
  d["path_length_m"] = p.path_length_m;
  d["planning_time_s"] = p.planning_time_s;
  return d;
}

/// The columns of trajectory.csv, one 1-D array each.
py::dict steps_dict(const std::vector<StepRecord>& steps) {
  const auto n = static_cast<py::ssize_t>(steps.size());
  const char* names[] = {"t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "collisions", "ground_y"};
  std::vector<py::array_t<double>> cols;
  for (int c = 0; c < 12; ++c) cols.emplace_back(n);
  std::vector<double*> ptr;
  for (auto& c : cols) ptr.push_back(c.mutable_data());
  for (py::ssize_t i = 0; i < n; ++i) {
    const StepRecord& s = steps[i];
    const double row[12] = {s.t_s,       s.p_m.x(),    s.p_m.y(),    s.p_m.z(),    s.v_mps.x(),          s.v_mps.y(),
                            s.v_mps.z(), s.a_mps2.x(), s.a_mps2.y(), s.a_mps2.z(), double(s.collisions), s.ground_y_m};
    for (int c = 0; c < 12; ++c) ptr[c][i] = row[c];
  }
  py::dict d;
  for (int c = 0; c < 12; ++c) d[names[c]] = cols[c];
  return d;
}

const Racer& racer_named(const std::string& vehicle, const std::optional<std::string>& racer) {
  if (racer && !vehicle.empty() && vehicle != "drone")
    throw InputError("(python)", "racer", "give either racer or vehicle, not both");
  return RacerRegistry::global().get(racer ? *racer : vehicle);
}

/// The race's options: `options` holds race options and the racer's parameters by name
/// (vehsim/sim/options.hpp), checked as the command line's --set is.
RaceOptions options_for(const Racer& racer, std::uint64_t seed, bool collision_penalty,
                        const std::map<std::string, double>& options) {
  // One bound per world and vehicle for the session: the racers (and so their vehicles) are the
  // registry's, which lives as long as the module.
  static BoundCache bounds;
  RaceOptions o;
  o.bounds = &bounds;
  o.seed = seed;
  o.collision_penalty = collision_penalty;
  for (const auto& [name, value] : options) set_option(o, racer, name, value, "(python)", "options");
  return o;
}

/// A command from a Python action: [ax, az] or [ax, ay, az] for a drone, [steering, accel,
/// footbrake, handbrake] for a car. @throws ValueError for another shape or a non-finite value.
Command command_from(VehicleKind kind, bool flies_3d, const py::array_t<double, py::array::forcecast>& a) {
  if (a.ndim() != 1) throw py::value_error("action: expected a 1-D array");
  const auto n = a.shape(0);
  const double* v = a.data();
  for (py::ssize_t k = 0; k < n; ++k)
    if (!std::isfinite(v[k])) throw py::value_error("action: not a finite number");
  if (kind == VehicleKind::kCar) {
    if (n != 4) throw py::value_error("action: a car takes [steering, accel, footbrake, handbrake]");
    return CarCommand{v[0], v[1], v[2], v[3]};
  }
  if (flies_3d) {
    if (n != 3) throw py::value_error("action: over a heightfield the drone takes [ax, ay, az] in m/s^2");
    return DroneCommand{{v[0], v[2]}, v[1]};
  }
  if (n != 2) throw py::value_error("action: the drone takes [ax, az] in m/s^2");
  return DroneCommand{{v[0], v[1]}};
}

py::dict observation_dict(const Observation& o, VehicleKind kind) {
  py::dict d;
  d["time_s"] = o.time_s;
  d["position_m"] = vec3(o.position_m);
  d["velocity_mps"] = vec3(o.velocity_mps);
  d["collisions"] = o.collisions;
  if (kind == VehicleKind::kCar) {
    d["heading_rad"] = o.heading_rad;
    d["speed_mps"] = o.forward_speed_mps;
    d["steering"] = o.steering;
  } else {
    d["max_accel_mps2"] = o.max_accel_mps2;
  }
  return d;
}

/// A Python callable as a controller: observation dict in, action out (with the GIL held).
class PythonController final : public Controller {
 public:
  PythonController(py::function fn, VehicleKind kind, bool flies_3d)
      : fn_(std::move(fn)), kind_(kind), flies_3d_(flies_3d) {}
  Command command(const Observation& o) override {
    py::gil_scoped_acquire gil;
    return command_from(kind_, flies_3d_,
                        fn_(observation_dict(o, kind_)).cast<py::array_t<double, py::array::forcecast>>());
  }

 private:
  py::function fn_;
  VehicleKind kind_;
  bool flies_3d_;
};

RaceResult race(const WorldPtr& w, const std::string& vehicle, std::uint64_t seed,
                const std::optional<std::string>& racer_name, const std::optional<py::function>& controller,
                bool collision_penalty, const std::map<std::string, double>& options) {
  const Racer& racer = racer_named(vehicle, racer_name);
  const RaceOptions opt = options_for(racer, seed, collision_penalty, options);
  py::gil_scoped_release nogil;
  if (!controller) return run_race(*w, racer, opt);
  // The racer's plan, driven by the Python controller.
  const std::unique_ptr<RacePlan> plan = make_race_plan(*w, racer, opt);
  PythonController ctrl(*controller, racer.vehicle().kind(), w->has_heightfield);
  RaceResult r = race_plan(*w, racer, *plan, ctrl, opt);
  r.racer = "python:" + racer.name();
  return r;
}

/// Arc-length progress along a polyline, found near the last one (a window ahead).
class Progress {
 public:
  void reset(const Path2* line) {
    line_ = line;
    index_ = 0;
    cum_.assign(line->size(), 0.0);
    for (std::size_t k = 1; k < line->size(); ++k) cum_[k] = cum_[k - 1] + ((*line)[k] - (*line)[k - 1]).norm();
  }
  double update(const GroundPoint& p) {
    if (!line_ || line_->empty()) return 0.0;
    const std::size_t end = std::min(line_->size(), index_ + kWindow);
    double best = (p - (*line_)[index_]).squaredNorm();
    for (std::size_t k = index_ + 1; k < end; ++k) {
      const double d = (p - (*line_)[k]).squaredNorm();
      if (d < best) best = d, index_ = k;
    }
    return cum_[index_];
  }

 private:
  static constexpr std::size_t kWindow = 60;
  const Path2* line_ = nullptr;
  std::size_t index_ = 0;
  std::vector<double> cum_;
};

/// reset/step over one Simulation: the core of vehsim.Env.
class EnvCore {
 public:
  static constexpr double kCollisionPenalty = 10.0;  // reward lost per new collision

  EnvCore(WorldPtr w, const std::string& vehicle, std::uint64_t seed, const std::optional<std::string>& racer,
          bool collision_penalty, const std::map<std::string, double>& options)
      : world_(std::move(w)),
        racer_(&racer_named(vehicle, racer)),
        opt_(options_for(*racer_, seed, collision_penalty, options)) {}

  VehicleKind kind() const { return racer_->vehicle().kind(); }
  bool flies_3d() const { return kind() == VehicleKind::kDrone && world_->has_heightfield; }

  py::tuple reset(std::optional<std::uint64_t> seed) {
    const Busy busy(*this);
    if (seed) opt_.seed = *seed;
    {
      py::gil_scoped_release nogil;
      plan_ = make_race_plan(*world_, *racer_, opt_);
      sim_ = std::make_unique<Simulation>(*world_, racer_->vehicle(), opt_.simulation(*world_));
    }
    progress_.reset(plan_->racing_line.empty() ? &plan_->path : &plan_->racing_line);
    last_progress_ = progress_.update(ground(sim_->observation()));
    last_collisions_ = 0;
    py::dict info = info_dict();
    info["plan"] = plan_dict(*plan_);
    info["seed"] = opt_.seed;
    return py::make_tuple(observation_dict(sim_->observation(), kind()), info);
  }

  py::tuple step(const py::array_t<double, py::array::forcecast>& action) {
    const Busy busy(*this);
    if (!sim_) throw py::value_error("step() before reset()");
    if (sim_->done()) throw py::value_error("step() after the episode ended; call reset()");
    const Command c = command_from(kind(), flies_3d(), action);
    {
      py::gil_scoped_release nogil;
      sim_->step(c);
    }
    const Observation& o = sim_->observation();
    const double now = progress_.update(ground(o));
    const double reward = (now - last_progress_) - kCollisionPenalty * (o.collisions - last_collisions_);
    last_progress_ = now;
    last_collisions_ = o.collisions;
    const bool terminated = sim_->finished() || !sim_->retired().empty();
    const bool truncated = sim_->done() && !terminated;
    return py::make_tuple(observation_dict(o, kind()), reward, terminated, truncated, info_dict());
  }

  /// The whole episode so far as a race result.
  RaceResult result() {
    const Busy busy(*this);
    if (!sim_) throw py::value_error("result() before reset()");
    RaceResult r = sim_->result();
    attach_plan(r, *racer_, *plan_, opt_.seed);
    return r;
  }

 private:
  /// An Env serves one thread at a time: reset() and step() release the GIL, so a second thread
  /// could otherwise enter the simulation while the first steps it. The second call raises.
  class Busy {
   public:
    explicit Busy(EnvCore& env) : lock_(env.busy_, std::try_to_lock) {
      if (!lock_.owns_lock())
        throw std::runtime_error("vehsim.Env is in reset() or step() on another thread; an Env serves one thread");
    }

   private:
    std::unique_lock<std::mutex> lock_;
  };

  static GroundPoint ground(const Observation& o) { return {o.position_m.x(), o.position_m.z()}; }
  py::dict info_dict() const {
    py::dict d;
    d["collisions"] = sim_->observation().collisions;
    d["finished"] = sim_->finished();
    d["retired"] = sim_->retired();
    d["progress_m"] = last_progress_;
    return d;
  }

  std::mutex busy_;
  WorldPtr world_;
  const Racer* racer_;
  RaceOptions opt_;
  std::unique_ptr<RacePlan> plan_;
  std::unique_ptr<Simulation> sim_;
  Progress progress_;
  double last_progress_ = 0;
  int last_collisions_ = 0;
};

WorldPtr load(const std::string& path, std::optional<double> cell_size, std::optional<std::pair<double, double>> start,
              std::optional<std::pair<double, double>> goal, std::optional<double> goal_tolerance,
              std::optional<int> laps) {
  // A C string ends at its first NUL: "terrainC.json\0junk" would open terrainC.json.
  if (path.find('\0') != std::string::npos) throw InputError("(python)", "path", "contains a NUL character");
  WorldOverrides ov;
  ov.movingai_cell_size_m = cell_size.value_or(1.0);
  ov.map_resolution_m = cell_size;  // a ROS map's resolution, when given
  if (start) ov.start_m = GroundPoint(start->first, start->second);
  if (goal) ov.goal_m = GroundPoint(goal->first, goal->second);
  ov.goal_tolerance_m = goal_tolerance;
  ov.laps = laps;  // a circuit's
  return std::make_shared<const World>(load_world(path, ov));
}

/// A video's options from Python's arguments, checked with its file before anything is drawn.
VideoOptions video_options(const std::string& path, const std::string& view, int width, int height, double fps,
                           double speed) {
  const std::optional<VideoView> v = video_view(view);
  if (!v) throw py::value_error("view: expected 'top', 'oblique' or 'chase'");
  VideoOptions o;
  o.view = *v;
  o.width_px = width;
  o.height_px = height;
  o.fps = fps;
  o.speed = speed;
  check_video_options(o, "(python)");
  check_video_file(path, "path");
  check_output_file(path, "path");
  return o;
}

}  // namespace

PYBIND11_MODULE(_vehsim, m) {
  m.doc() = "vehsim's C++ core; use the vehsim package.";
  register_builtin_racers();
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });

  py::class_<World, std::shared_ptr<World>>(m, "World")
      .def_static("load", &load, py::arg("path"), py::arg("cell_size") = py::none(), py::arg("start") = py::none(),
                  py::arg("goal") = py::none(), py::arg("goal_tolerance") = py::none(), py::arg("laps") = py::none())
      .def_readonly("name", &World::name)
      .def_readonly("laps", &World::laps)
      .def_readonly("source_path", &World::source_path)
      .def_readonly("has_heightfield", &World::has_heightfield)
      .def_readonly("goal_tolerance_m", &World::goal_tolerance_m)
      .def_property_readonly("start_m", [](const World& w) { return vec3(w.start_m); })
      .def_property_readonly("goal_m", [](const World& w) { return vec3(w.goal_m); })
      .def_property_readonly("bounds_m",
                             [](const World& w) {
                               return py::make_tuple(w.grid.x_low_m, w.grid.x_high_m, w.grid.z_low_m, w.grid.z_high_m);
                             })
      .def_property_readonly("walls_m",
                             [](const World& w) {
                               py::array_t<double> a({static_cast<py::ssize_t>(w.walls.size()), py::ssize_t{4}});
                               auto v = a.mutable_unchecked<2>();
                               for (std::size_t k = 0; k < w.walls.size(); ++k) {
                                 v(k, 0) = w.walls[k].min_m.x(), v(k, 1) = w.walls[k].min_m.y();
                                 v(k, 2) = w.walls[k].max_m.x(), v(k, 3) = w.walls[k].max_m.y();
                               }
                               return a;
                             })
      .def("ground_height_m", [](const World& w, double x, double z) {
        return ground_height_m(w, {x, z});
      });

  py::class_<RaceResult>(m, "RaceResult")
      .def_property_readonly("summary_json", [](const RaceResult& r) { return summary_json(r); })
      .def_property_readonly("plan_json", [](const RaceResult& r) { return plan_json(r); })
      .def_property_readonly("trajectory", [](const RaceResult& r) { return steps_dict(r.steps); })
      .def_property_readonly("plan",
                             [](const RaceResult& r) {
                               RacePlan p;
                               p.path = r.planned_path;
                               p.racing_line = r.racing_line;
                               p.trajectory = r.trajectory;
                               p.path_length_m = r.path_length_m;
                               p.planning_time_s = r.planning_time_s;
                               return plan_dict(p);
                             })
      .def("write_outputs", [](const RaceResult& r, const std::string& dir) { write_race_outputs(r, dir); })
      .def("snapshot",
           [](const RaceResult& r, const WorldPtr& w, const std::string& png, const std::string& view, int width,
              int height) {
             SnapshotOptions o;
             o.width = width;
             o.height = height;
             if (view != "top" && view != "oblique") throw py::value_error("view: expected 'top' or 'oblique'");
             o.view = view == "top" ? SnapshotView::kTop : SnapshotView::kOblique;
             py::gil_scoped_release nogil;
             write_png(render_snapshot(race_scene(*w, r), o), png);
           })
      .def("video", [](const RaceResult& r, const WorldPtr& w, const std::string& path, const std::string& view,
                       int width, int height, double fps, double speed) {
        const VideoOptions o = video_options(path, view, width, height, fps, speed);
        py::gil_scoped_release nogil;
        write_video({race_video_run(*w, r)}, o, path);
      });

  m.def(
      "replay",
      [](const std::vector<const RaceResult*>& results, const WorldPtr& w, const std::vector<std::string>& labels,
         const std::string& path, const std::string& view, int width, int height, double fps, double speed) {
        const VideoOptions o = video_options(path, view, width, height, fps, speed);
        if (results.size() != labels.size()) throw py::value_error("one label per result");
        std::vector<VideoRun> runs;
        for (std::size_t k = 0; k < results.size(); ++k) {
          if (results[k]->world != w->name)
            throw InputError("(python)", "results[" + std::to_string(k) + "]",
                             "raced on " + results[k]->world + "; the replay's world is " + w->name);
          runs.push_back(race_video_run(*w, *results[k]));
          runs.back().label = labels[k];
        }
        py::gil_scoped_release nogil;
        write_video(runs, o, path);
      },
      py::arg("results"), py::arg("world"), py::arg("labels"), py::arg("path"), py::arg("view"), py::arg("width"),
      py::arg("height"), py::arg("fps"), py::arg("speed"));
  m.def("race", &race, py::arg("world"), py::arg("vehicle") = "drone", py::arg("seed") = 1,
        py::arg("racer") = py::none(), py::arg("controller") = py::none(), py::arg("collision_penalty") = true,
        py::arg("options") = std::map<std::string, double>{});
  m.def(
      "option_specs",
      [](const std::optional<std::string>& racer) {
        py::list out;
        const std::vector<OptionSpec> specs =
            racer ? RacerRegistry::global().get(*racer).params() : race_option_specs();
        for (const OptionSpec& o : specs) {
          const char* kind = o.kind == OptionKind::kFlag ? "flag" : o.kind == OptionKind::kWhole ? "whole" : "number";
          out.append(py::make_tuple(o.name, kind, o.min, o.max, o.default_value, o.help));
        }
        return out;
      },
      py::arg("racer") = py::none());
  m.def("racers", [] {
    py::list out;
    for (const Racer* r : RacerRegistry::global().racers())
      out.append(py::make_tuple(r->name(), to_string(r->vehicle().kind()), r->description()));
    return out;
  });
  m.def("load_plugin", [](const std::string& path) { load_plugin(path, RacerRegistry::global()); });

  // Lap-time baselines (vehsim.regression).
  m.def("read_baseline", [](const std::string& path) {
    const Baseline b = read_baseline(path);
    py::list runs;
    for (const BaselineRun& r : b.runs) runs.append(baseline_run_json(r));  // JSON, read by vehsim.regression
    return py::make_tuple(b.tolerance, runs);
  });
  m.def("write_baseline", [](const std::string& path, const std::vector<RaceResult>& results,
                             const std::optional<std::string>& racer, double tolerance) {
    Baseline b;
    b.tolerance = tolerance;
    for (const RaceResult& r : results) {
      b.runs.push_back(baseline_run(r));
      if (racer) b.runs.back().racer = *racer;
    }
    write_baseline(b, path);
  });
  m.def("compare_run", [](const std::string& path, std::size_t index, const RaceResult& now, double tolerance) {
    const Baseline b = read_baseline(path);
    if (index >= b.runs.size()) throw py::index_error("no such baseline run");
    const Comparison c = compare_run(b.runs[index], baseline_run(now), tolerance);
    return py::make_tuple(c.regression, c.verdict);
  });

  // For benchmarks: n physics steps of one action in C++ alone, the baseline of Env.step's cost.
  m.def("_cpp_step_loop", [](const WorldPtr& w, const std::string& vehicle,
                             const py::array_t<double, py::array::forcecast>& action, long n) {
    const Racer& racer = racer_named(vehicle, std::nullopt);
    const Command c = command_from(racer.vehicle().kind(),
                                   racer.vehicle().kind() == VehicleKind::kDrone && w->has_heightfield, action);
    py::gil_scoped_release nogil;
    const auto t0 = std::chrono::steady_clock::now();
    long done = 0;
    while (done < n) {
      Simulation sim(*w, racer.vehicle());
      while (!sim.done() && done < n) sim.step(c), ++done;
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });

  py::class_<EnvCore>(m, "EnvCore")
      .def(py::init<WorldPtr, const std::string&, std::uint64_t, const std::optional<std::string>&, bool,
                    const std::map<std::string, double>&>(),
           py::arg("world"), py::arg("vehicle") = "drone", py::arg("seed") = 1, py::arg("racer") = py::none(),
           py::arg("collision_penalty") = true, py::arg("options") = std::map<std::string, double>{})
      .def_property_readonly("vehicle", [](const EnvCore& e) { return to_string(e.kind()); })
      .def_property_readonly("flies_3d", &EnvCore::flies_3d)
      .def("reset", &EnvCore::reset, py::arg("seed") = py::none())
      .def("step", &EnvCore::step, py::arg("action"))
      .def("result", &EnvCore::result)
      .def_readonly_static("collision_penalty", &EnvCore::kCollisionPenalty);
}
