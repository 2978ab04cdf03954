// Helpers shared by the tests.
#pragma once

#include "vehsim/core/error.hpp"
#include "vehsim/worlds/world.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>

namespace vehsim::test {

inline std::string world_path(const std::string& letter) {
  std::string path = VEHSIM_TEST_WORLDS;  // appended, not added: GCC 12 warns wrongly on string&& + literal
  path += "/terrain";
  path += letter;
  path += ".json";
  return path;
}

/// A file of the shipped circuits, worlds/circuits/NAME ("Monza.csv").
inline std::string circuit_path(const std::string& name) {
  return (std::filesystem::path(VEHSIM_TEST_WORLDS).parent_path() / "circuits" / name).string();
}

/// `program args`, as one shell command line.
inline std::string command_line(const char* program, const std::string& args) {
  std::string line = program;
  line += ' ';
  line += args;
  return line;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A fresh directory under the system temp dir, unique per test.
/// A directory of this process's own for `name`: emptied the first time the process asks for it
/// (an earlier run whose process had the same id may have left files there), the same directory
/// on later calls.
inline std::filesystem::path scratch_dir(const std::string& name) {
  static std::mutex mutex;
  static std::set<std::string> made;
  auto dir = std::filesystem::temp_directory_path() / ("vehsim_test_" + name + "_" + std::to_string(::getpid()));
  const std::lock_guard<std::mutex> hold(mutex);
  if (made.insert(name).second) std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string write_file(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

/// The InputError `f` throws, or nothing when it returns (other exceptions pass through).
template <class F>
std::optional<InputError> refusal(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

/// Does the one-line message `what` contain each of `parts`? A failure names the first missing.
inline ::testing::AssertionResult says(const std::string& what, std::initializer_list<std::string> parts) {
  if (what.find('\n') != std::string::npos) return ::testing::AssertionFailure() << "more than one line: " << what;
  for (const std::string& part : parts)
    if (what.find(part) == std::string::npos)
      return ::testing::AssertionFailure() << "no \"" << part << "\" in: " << what;
  return ::testing::AssertionSuccess();
}

/// Is `e` a refusal whose message contains each of `parts`?
inline ::testing::AssertionResult refused_saying(const std::optional<InputError>& e,
                                                 std::initializer_list<std::string> parts) {
  if (!e) return ::testing::AssertionFailure() << "accepted";
  return says(e->what(), parts);
}

/// A 400 m open square without walls, the start at (50, 50) and the goal at (50, goal_z_m).
inline World open_square(double goal_z_m) {
  const std::string text = R"({"x_low": 0, "x_high": 400, "x_N": 2, "z_low": 0, "z_high": 400, "z_N": 2,
      "traversability": [[0, 0], [0, 0]], "start_pos": {"x": 50, "y": 0, "z": 50},
      "goal_pos": {"x": 50, "y": 0, "z": )" +
                           std::to_string(goal_z_m) + "}}";
  return parse_course_terrain(text, "open.json");
}

/// A finished shell command: exit status (-1 when killed), stdout and stderr.
struct CommandRun {
  int status = -1;
  std::string out, err;
};

/// Runs `command` with /bin/sh, capturing stdout, and stderr through a scratch file.
inline CommandRun run_command(const std::string& command) {
  const std::string err_path = (scratch_dir("command") / "stderr.txt").string();
  CommandRun r;
  FILE* p = popen((command + " 2>" + err_path).c_str(), "r");
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = read_file(err_path);
  return r;
}

/// Runs `command` with /bin/sh, its output discarded; returns its exit status (-1 when killed)
/// and the largest resident set it (or any process it waited for) reached, in MB.
inline std::pair<int, double> peak_memory_mb(const std::string& command) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string quiet = command + " >/dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", quiet.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int st = 0;
  rusage u{};
  wait4(pid, &st, 0, &u);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, u.ru_maxrss / 1024.0};
}

}  // namespace vehsim::test
