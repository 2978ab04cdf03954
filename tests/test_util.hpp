// Helpers shared by the tests.
#pragma once

#include "vehsim/sim/race.hpp"
#include "vehsim/worlds/world.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace vehsim::test {

inline std::string world_path(const std::string& letter) {
  return std::string(VEHSIM_TEST_WORLDS) + "/terrain" + letter + ".json";
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A fresh directory under the system temp dir, unique per test.
inline std::filesystem::path scratch_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("vehsim_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string write_file(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

/// Races every third-party course-format terrain: each race finishes without touching a wall, or
/// the input is refused with an InputError naming the file (start in a wall, not strict JSON, ...).
inline void expect_corpus_races_clean(const std::function<RaceResult(const World&)>& race) {
  const std::filesystem::path dir = std::filesystem::path(VEHSIM_TEST_CORPUS) / "dd2438";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no corpus at " << dir;
  int raced = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    try {
      const RaceResult r = race(load_world(e.path().string()));
      EXPECT_TRUE(r.finished) << e.path();
      EXPECT_EQ(r.collisions, 0) << e.path();
      ++raced;
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(e.path().filename().string()), std::string::npos) << err.what();
    }
  }
  EXPECT_GE(raced, 20);
}

}  // namespace vehsim::test
