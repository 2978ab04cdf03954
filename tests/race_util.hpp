// Helpers for the tests that race.
#pragma once

#include "test_util.hpp"
#include "vehsim/racers/builtin.hpp"

#include <functional>

namespace vehsim::test {

/// Races every third-party course-format terrain: each race finishes without touching a wall and
/// no faster than its certified lower bound, or the input is refused with an InputError naming
/// the file (start in a wall, not strict JSON, ...).
inline void expect_corpus_races_clean(const std::function<RaceResult(const World&)>& race) {
  const std::filesystem::path dir = std::filesystem::path(VEHSIM_TEST_CORPUS) / "dd2438";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no corpus at " << dir;
  int raced = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    try {
      const RaceResult r = race(load_world(e.path().string()));
      EXPECT_TRUE(r.finished) << e.path();
      EXPECT_EQ(r.collisions, 0) << e.path();
      if (r.finished) {
        EXPECT_TRUE(r.lower_bound_s) << e.path();
        if (r.lower_bound_s) {
          EXPECT_GE(r.race_time_s + 1e-9, *r.lower_bound_s) << e.path();  // a race may be at its bound
        }
      }
      ++raced;
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(e.path().filename().string()), std::string::npos) << err.what();
    }
  }
  EXPECT_GE(raced, 20);
}

}  // namespace vehsim::test
