#include "vehsim/sweeps/sweep_runner.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/input_file.hpp"
#include "vehsim/core/output_file.hpp"
#include "vehsim/core/parallel.hpp"
#include "vehsim/sim/bound.hpp"
#include "vehsim/sim/race_io.hpp"
#include "vehsim/sweeps/lap_db.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>

namespace vehsim {

using nlohmann::json;

namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// The run's coordinates in the grid, which name it in a results file.
json coordinates(const SweepSpec& spec, const SweepRun& r) {
  json options = json::object();
  for (const auto& [name, value] : r.options) {
    if (spec.is_flag(name))
      options[name] = value != 0;
    else if (std::floor(value) == value && std::abs(value) < 9e15)
      options[name] = static_cast<long long>(value);  // whole numbers as such
    else
      options[name] = value;
  }
  return {{"run", r.index},
          {"world_file", spec.worlds[r.world].name},
          {"racer", r.racer},
          {"seed", r.seed},
          {"options", options}};
}

/// What every results line says of where and when it ran, but the start time.
json provenance(const SweepBuild& build) {
  char host[256] = {};
  return {{"vehsim_version", build.vehsim_version},
          {"git_commit", build.git_commit},
          {"host", gethostname(host, sizeof host - 1) == 0 ? host : "unknown"}};
}

/// `line` with the run's coordinates and where and when it ran, as every results line has them.
json with_run(json line, const SweepSpec& spec, const SweepRun& r, const json& where, const std::string& started) {
  line.update(coordinates(spec, r));
  line.update(where);
  line["started_utc"] = started;
  return line;
}

/// One results line: the race's summary (as `run --json` prints it), its coordinates, and where and
/// when it ran. A world the racer refuses is a result too: `refused` holds the reason.
json race_line(const SweepSpec& spec, const SweepRun& r, const Racer& racer, const World& w, const json& where,
               const std::string& started, BoundCache& bounds) {
  json line;
  try {
    RaceOptions options = sweep_race_options(r);
    options.bounds = &bounds;
    line = json::parse(summary_json(run_race(w, racer, options)));
  } catch (const InputError& e) {
    line = {
        {"world", w.name}, {"vehicle", to_string(racer.vehicle().kind())}, {"finished", false}, {"refused", e.what()}};
  }
  return with_run(std::move(line), spec, r, where, started);
}

/// The line of a run whose race never gave one (`why`: its process crashed, say).
json lost_line(const SweepSpec& spec, const SweepRun& r, const Racer& racer, const World& w, const json& where,
               const std::string& started, const std::string& why) {
  json line = {{"world", w.name},
               {"vehicle", to_string(racer.vehicle().kind())},
               {"finished", false},
               {"refused", "racer '" + racer.name() + "' " + why}};
  return with_run(std::move(line), spec, r, where, started);
}

/// Child processes racing one batch, each writing its line back through a pipe.
///
/// Every child is forked by the calling thread while it is the process's only thread: a fork copies
/// only the thread that calls it, so a lock another thread held at that moment (the allocator's,
/// say) would stay locked in the child for ever.
class ChildBatch {
 public:
  /// Forks one child per k in [0, count), child k running race(k). @throws std::runtime_error when
  /// a pipe or fork fails (children already forked are waited for).
  ChildBatch(std::size_t count, const std::function<std::string(std::size_t)>& race) {
    children_.reserve(count);
    try {
      for (std::size_t k = 0; k < count; ++k) fork_child(k, race);
    } catch (...) {
      end_all();
      throw;
    }
  }
  ~ChildBatch() { end_all(); }
  ChildBatch(const ChildBatch&) = delete;
  ChildBatch& operator=(const ChildBatch&) = delete;

  /// Reads the children's lines as they come and calls done(k, line) as child k ends, in the
  /// order they end; a child that dies first (a signal, an exit without its line) gives
  /// lost(k, why) as its line.
  void collect(const std::function<void(std::size_t, const std::string&)>& done,
               const std::function<std::string(std::size_t, const std::string&)>& lost) {
    for (;;) {
      std::vector<pollfd> open;
      std::vector<std::size_t> which;
      for (std::size_t k = 0; k < children_.size(); ++k)
        if (children_[k].fd >= 0) {
          open.push_back({children_[k].fd, POLLIN, 0});
          which.push_back(k);
        }
      if (open.empty()) return;
      if (::poll(open.data(), open.size(), -1) < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(std::string("sweep --isolate: poll: ") + std::strerror(errno));
      }
      for (std::size_t i = 0; i < open.size(); ++i)
        if (open[i].revents != 0 && !read_some(children_[which[i]])) done(which[i], finish(which[i], lost));
    }
  }

 private:
  struct Child {
    pid_t pid = -1;
    int fd = -1;
    std::string text;
  };

  /// Closes the pipes still open (a child still writing gets SIGPIPE) and waits for their children.
  void end_all() {
    for (Child& c : children_)
      if (c.fd >= 0) {
        ::close(c.fd);
        c.fd = -1;
        wait_for(c.pid);
      }
  }

  void fork_child(std::size_t k, const std::function<std::string(std::size_t)>& race) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error(std::string("sweep --isolate: pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      throw std::runtime_error(std::string("sweep --isolate: fork: ") + std::strerror(errno));
    }
    if (pid == 0) {
      for (const Child& c : children_) ::close(c.fd);  // the siblings' pipes are theirs alone
      run_child(fds, [&] { return race(k); });
    }
    ::close(fds[1]);
    children_.push_back({pid, fds[0], {}});
  }

  [[noreturn]] static void run_child(const int fds[2], const std::function<std::string()>& race) {
    ::close(fds[0]);
    std::string line;
    try {
      line = race();
    } catch (...) {
      ::_exit(3);
    }
    for (std::size_t at = 0; at < line.size();) {
      const ssize_t n = ::write(fds[1], line.data() + at, line.size() - at);
      if (n <= 0) ::_exit(4);
      at += static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }

  /// Appends what the child's pipe holds; false once it is at its end.
  static bool read_some(Child& c) {
    char buf[65536];
    const ssize_t n = ::read(c.fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) return true;
    if (n <= 0) return false;
    c.text.append(buf, static_cast<std::size_t>(n));
    return true;
  }

  static int wait_for(pid_t pid) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return status;
  }

  std::string finish(std::size_t k, const std::function<std::string(std::size_t, const std::string&)>& lost) {
    Child& c = children_[k];
    ::close(c.fd);
    c.fd = -1;
    const int status = wait_for(c.pid);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && !c.text.empty()) return c.text;
    if (WIFSIGNALED(status))
      return lost(k, "crashed: signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")");
    return lost(k, "ended its process with status " + std::to_string(WEXITSTATUS(status)) + " before its result");
  }

  std::vector<Child> children_;
};

/// While a sweep races in this process, a racer that calls exit() ends it with status 2 and a
/// line saying so, instead of status 0 and no results file.
std::atomic<const char*> g_racing_into{nullptr};

void refuse_exit_while_racing() {
  if (const char* partial = g_racing_into.load()) {
    std::fprintf(stderr,
                 "vehsim: error: a racer ended the process in the middle of the sweep; the runs finished "
                 "so far are in %s (race again to go on, or use --isolate)\n",
                 partial);
    std::fflush(stderr);
    ::_exit(2);
  }
}

/// Marks the process as racing into `partial` while it lives.
class RacingInto {
 public:
  explicit RacingInto(const std::string& partial) : partial_(partial) {
    static const bool registered = std::atexit(refuse_exit_while_racing) == 0;
    (void)registered;
    g_racing_into.store(partial_.c_str());
  }
  ~RacingInto() { g_racing_into.store(nullptr); }
  RacingInto(const RacingInto&) = delete;
  RacingInto& operator=(const RacingInto&) = delete;

 private:
  std::string partial_;
};

/// A results file read back: the whole lines that name a run of this shard with its coordinates
/// (by run), and how many lines it has in all; a line cut off by a kill, or of another sweep or
/// shard, is not kept.
struct ResultLines {
  std::map<std::size_t, std::string> kept;
  std::size_t lines = 0;
};

ResultLines read_results(const std::string& path, const SweepSpec& spec,
                         const std::map<std::size_t, SweepRun>& wanted) {
  ResultLines out;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return out;
  LineReader in(path, kMaxResultLineBytes);
  for (std::string text;;) {
    try {
      if (!in.next(text)) break;
    } catch (const InputError&) {  // a line too long to be a result: its run is raced again
      ++out.lines;
      continue;
    }
    ++out.lines;
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("run") || !j["run"].is_number_unsigned()) continue;
    const auto it = wanted.find(j["run"].get<std::size_t>());
    if (it == wanted.end()) continue;
    try {
      parse_result_line(text, out.lines, path);  // a line a merge would refuse is raced again
    } catch (const InputError&) {
      continue;
    }
    const json c = coordinates(spec, it->second);
    bool same = true;
    for (auto f = c.begin(); f != c.end(); ++f) same = same && j.contains(f.key()) && j[f.key()] == *f;
    if (same) out.kept[it->first] = text;
  }
  return out;
}

/// RESULTS.lock, held (flock) while a sweep writes RESULTS and RESULTS.partial, so that a second
/// sweep writing the same results file is refused instead of overwriting the first one's runs.
/// The lock file is removed when the sweep ends.
class ResultsLock {
 public:
  explicit ResultsLock(const std::string& results_path) : path_(results_path + ".lock") {
    for (;;) {
      fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd_ < 0) throw InputError(path_, "results file", "cannot create the lock file");
      if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        ::close(fd_);
        throw InputError(results_path, "results file", "another sweep is writing it (" + path_ + " is locked)");
      }
      // Locked; but if the sweep that held it removed the file meanwhile, lock the file now there.
      struct stat held {
      }, now{};
      if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
          held.st_dev == now.st_dev)
        return;
      ::close(fd_);
    }
  }
  ~ResultsLock() {
    ::unlink(path_.c_str());
    ::close(fd_);
  }
  ResultsLock(const ResultsLock&) = delete;
  ResultsLock& operator=(const ResultsLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

/// The sweep's worlds with each file loaded once (the queries of a set share their map): a run's
/// world is its file's, or a copy with the run's overrides on it.
class LoadedWorlds {
 public:
  /// Loads every file and tries every override: a bad file or query stops the sweep up front.
  explicit LoadedWorlds(const SweepSpec& spec) : spec_(spec) {
    for (const SweepWorld& w : spec.worlds) {
      const std::pair<std::string, double> key{w.file, w.overrides.movingai_cell_size_m};
      auto it = files_.find(key);
      if (it == files_.end()) it = files_.emplace(key, load_world_file(w.file, key.second)).first;
      file_of_.push_back(&it->second);
      check_map_size(w, it->second);
      World scratch;
      world(file_of_.size() - 1, scratch);
    }
  }
  /// The world of run k: the file's own when the run puts nothing on it, else `scratch` with
  /// the run's overrides.
  const World& world(std::size_t k, World& scratch) const {
    const SweepWorld& w = spec_.worlds[k];
    if (!w.overrides.changes_world()) return *file_of_[k];
    scratch = *file_of_[k];
    apply_world_overrides(scratch, w.file, w.overrides);
    return scratch;
  }

 private:
  const SweepSpec& spec_;
  /// A query's line states its map's size: a scenario of another map is refused.
  static void check_map_size(const SweepWorld& w, const World& map) {
    if (!w.is_query() || (map.grid.x_n == w.map_width && map.grid.z_n == w.map_height)) return;
    throw InputError(w.scenario_file, "line " + std::to_string(w.scenario_line),
                     "for a " + std::to_string(w.map_width) + " x " + std::to_string(w.map_height) + " map, " + w.file +
                         " is " + std::to_string(map.grid.x_n) + " x " + std::to_string(map.grid.z_n));
  }

  std::map<std::pair<std::string, double>, World> files_;
  std::vector<const World*> file_of_;
};

/// Puts into `bounds` the lower bounds of the runs' worlds and racers, each computed once (on
/// `jobs` threads) before the races.
void compute_bounds(const std::vector<SweepRun>& runs, const RacerRegistry& registry, const LoadedWorlds& worlds,
                    int jobs, BoundCache& bounds) {
  std::vector<const SweepRun*> firsts;  // one run of each world and vehicle
  std::set<std::pair<std::size_t, const Vehicle*>> seen;
  for (const SweepRun& r : runs)
    if (seen.emplace(r.world, &registry.get(r.racer).vehicle()).second) firsts.push_back(&r);
  parallel_map<bool>(firsts.size(), jobs, [&](std::size_t k) {
    World scratch;
    try {
      bounds.get(worlds.world(firsts[k]->world, scratch), registry.get(firsts[k]->racer).vehicle());
    } catch (...) {  // a vehicle that fails here fails in its own race, which says so on its line
    }
    return true;
  });
}

}  // namespace

std::string sweep_run_json(const SweepSpec& spec, const SweepRun& run) { return coordinates(spec, run).dump(); }

bool race_sweep(const SweepSpec& spec, const std::vector<SweepRun>& runs, const std::string& results_path,
                const RacerRegistry& registry, const SweepRaceOptions& options) {
  check_output_file(results_path, "results file");
  const ResultsLock lock(results_path);
  std::map<std::size_t, SweepRun> wanted;
  for (const SweepRun& r : runs) wanted[r.index] = r;
  if (std::filesystem::exists(results_path)) {
    // A finished shard: done if it holds exactly these runs, refused if anything else.
    const ResultLines finished = read_results(results_path, spec, wanted);
    if (finished.lines == wanted.size() && finished.kept.size() == wanted.size()) {
      if (options.log)
        *options.log << "vehsim: " << results_path << " already holds all " << wanted.size() << " runs of this shard\n";
      return false;
    }
    throw InputError(results_path, "results file", "exists and holds other runs than this sweep's shard");
  }
  const LoadedWorlds worlds(spec);
  const std::string partial = results_path + ".partial";
  std::map<std::size_t, std::string> done = read_results(partial, spec, wanted).kept;
  {
    AtomicFile clean(partial);  // the kept lines only: a cut-off tail would spoil what follows
    for (const auto& [index, text] : done) clean.write(text + "\n");
    clean.commit();
  }
  std::vector<SweepRun> todo;
  for (const SweepRun& r : runs)
    if (!done.count(r.index)) todo.push_back(r);
  if (options.log)
    *options.log << "vehsim: " << runs.size() << " runs in this shard, " << done.size() << " already done\n";
  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  const std::unique_ptr<std::FILE, Close> log(std::fopen(partial.c_str(), "a"));
  if (!log) throw InputError(partial, "file", "cannot append");
  const json where = provenance(options.build);
  const RacingInto racing(partial);
  // Each world's bound once, before the races; isolated races compute their own, since a
  // vehicle's code that crashes must cost only its own runs.
  BoundCache bounds(todo.size());
  if (!options.isolate) compute_bounds(todo, registry, worlds, options.jobs, bounds);
  std::mutex log_mutex;
  // Batches of `jobs` races, each line written to the partial file as its race ends (a crash
  // loses only the races still running).
  const std::size_t batch = static_cast<std::size_t>(std::max(1, options.jobs));
  for (std::size_t first = 0; first < todo.size(); first += batch) {
    const std::size_t count = std::min(batch, todo.size() - first);
    const std::string started = utc_now();
    std::vector<std::string> lines(count);
    auto race = [&](std::size_t k) {
      const SweepRun& r = todo[first + k];
      World scratch;
      return race_line(spec, r, registry.get(r.racer), worlds.world(r.world, scratch), where, started, bounds).dump();
    };
    auto keep = [&](std::size_t k, const std::string& line) {
      const std::lock_guard<std::mutex> hold(log_mutex);
      std::fputs((line + "\n").c_str(), log.get());
      std::fflush(log.get());
      lines[k] = line;
    };
    if (options.isolate) {
      auto lost = [&](std::size_t k, const std::string& why) {
        const SweepRun& r = todo[first + k];
        World scratch;
        return lost_line(spec, r, registry.get(r.racer), worlds.world(r.world, scratch), where, started, why).dump();
      };
      ChildBatch(count, race).collect(keep, lost);
    } else {
      parallel_map<bool>(count, options.jobs, [&](std::size_t k) {
        keep(k, race(k));
        return true;
      });
    }
    for (std::size_t k = 0; k < count; ++k) done[todo[first + k].index] = lines[k];
    if (std::ferror(log.get()) != 0) throw InputError(partial, "file", "cannot write");
  }
  AtomicFile out(results_path);  // the shard whole, in run order, or nothing
  for (const auto& [index, text] : done) out.write(text + "\n");
  out.commit();
  std::filesystem::remove(partial);
  return true;
}

}  // namespace vehsim
