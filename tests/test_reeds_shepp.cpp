#include "vehsim/planners/reeds_shepp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#ifdef VEHSIM_HAVE_OMPL
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#endif

using namespace vehsim;

namespace {
constexpr double kRadiusM = 6.2;  // the course car's minimum turning radius
}

TEST(ReedsShepp, ClosedFormCases) {
  EXPECT_NEAR(reeds_shepp_distance({0, 0, 0}, {10, 0, 0}, kRadiusM), 10.0, 1e-9);
  EXPECT_NEAR(reeds_shepp_distance({0, 0, 0}, {-10, 0, 0}, kRadiusM), 10.0, 1e-9);  // straight back
  // Quarter circle to the left: heading +x to +z, centre at (0, R).
  EXPECT_NEAR(reeds_shepp_distance({0, 0, 0}, {kRadiusM, kRadiusM, M_PI / 2}, kRadiusM), kRadiusM * M_PI / 2, 1e-9);
  // Same quarter circle driven backward.
  EXPECT_NEAR(reeds_shepp_distance({kRadiusM, kRadiusM, M_PI / 2}, {0, 0, 0}, kRadiusM), kRadiusM * M_PI / 2, 1e-9);
  // Invariant under a common rigid motion of both poses.
  const double a = reeds_shepp_distance({1, 2, 0.3}, {8, -4, 2.0}, kRadiusM);
  const double c = std::cos(1.1), s = std::sin(1.1);
  auto move = [&](Pose2 p) { return Pose2{c * p.x_m - s * p.z_m + 5, s * p.x_m + c * p.z_m - 3, p.heading_rad + 1.1}; };
  EXPECT_NEAR(reeds_shepp_distance(move({1, 2, 0.3}), move({8, -4, 2.0}), kRadiusM), a, 1e-9);
}

TEST(ReedsShepp, PathsEndAtTheGoalAndCoverAllWords) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-30, 30), ang(-M_PI, M_PI);
  std::set<std::string> words, signed_types;
  for (int k = 0; k < 20000; ++k) {
    const Pose2 a{pos(rng), pos(rng), ang(rng)}, b{pos(rng), pos(rng), ang(rng)};
    const ReedsSheppPath p = reeds_shepp_shortest(a, b, kRadiusM);
    const Pose2 end = reeds_shepp_pose_at(a, p, p.length_m());
    ASSERT_NEAR(end.x_m, b.x_m, 1e-6) << k;
    ASSERT_NEAR(end.z_m, b.z_m, 1e-6) << k;
    ASSERT_NEAR(wrap_angle(end.heading_rad - b.heading_rad), 0.0, 1e-6) << k;
    std::string w, st;
    for (int m = 0; m < 5; ++m) {
      if (p.types[m] == ReedsSheppPath::Segment::kNone) break;
      const char letter = "LSR"[static_cast<int>(p.types[m])];
      w += letter;
      st += letter;
      st += p.lengths[m] < 0 ? '-' : '+';
    }
    words.insert(w);
    signed_types.insert(st);
    // Samples follow the path without jumps.
    if (k % 100 == 0) {
      const auto samples = reeds_shepp_sample(a, p, 0.5);
      for (std::size_t m = 1; m < samples.size(); ++m)
        ASSERT_LE(std::hypot(samples[m].x_m - samples[m - 1].x_m, samples[m].z_m - samples[m - 1].z_m), 0.5 + 1e-9);
    }
  }
  EXPECT_EQ(words.size(), 18u);         // every word of the paper's table is the shortest somewhere
  EXPECT_GE(signed_types.size(), 40u);  // and most of the 48 sign patterns
}

#ifdef VEHSIM_HAVE_OMPL
TEST(ReedsShepp, LengthsAgreeWithOmpl) {
  namespace ob = ompl::base;
  auto space = std::make_shared<ob::ReedsSheppStateSpace>(kRadiusM);
  ob::ScopedState<ob::SE2StateSpace> s1(space), s2(space);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-40, 40), near(-8, 8), ang(-M_PI, M_PI);
  for (int k = 0; k < 10000; ++k) {
    // Half far apart, half close (where the CCC and CCCC families win).
    const bool close = k % 2;
    const Pose2 a{pos(rng), pos(rng), ang(rng)};
    const Pose2 b{close ? a.x_m + near(rng) : pos(rng), close ? a.z_m + near(rng) : pos(rng), ang(rng)};
    s1->setXY(a.x_m, a.z_m);
    s1->setYaw(a.heading_rad);
    s2->setXY(b.x_m, b.z_m);
    s2->setYaw(b.heading_rad);
    const double theirs = space->distance(s1.get(), s2.get());
    ASSERT_NEAR(reeds_shepp_distance(a, b, kRadiusM), theirs, 1e-6) << k;
  }
}
#endif
