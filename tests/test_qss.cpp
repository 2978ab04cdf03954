// Quasi-steady-state speed profiles (vehsim/planners/qss.hpp): the closed form on a circle, a
// flying lap no slower than a standing one, and the same speed each time round a loop.
#include "vehsim/planners/qss.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using vehsim::GroundPoint;
using vehsim::QssLimits;

QssLimits constant_limits(double drive, double brake, double lateral, double top) {
  return {[=](double) { return drive; }, [=](double) { return brake; }, [=](double) { return lateral; }, top};
}

std::vector<GroundPoint> circle(double r, int n) {
  std::vector<GroundPoint> p;
  for (int k = 0; k < n; ++k) p.emplace_back(r * std::cos(2 * M_PI * k / n), r * std::sin(2 * M_PI * k / n));
  return p;
}

TEST(Qss, ACircleIsDrivenAtTheSpeedItsLateralLimitAllows) {
  const double r = 64, lateral = 10;
  const std::vector<GroundPoint> p = circle(r, 2000);
  const QssLimits limits = constant_limits(5, 8, lateral, 80);
  const std::vector<double> v =
      vehsim::qss_speeds(p, vehsim::circle_curvature(p, 2, true), limits, std::vector<bool>(p.size(), false), true);
  // sqrt(a r) = 25.30 m/s, taken in the corner speed's steps of 0.25 m/s.
  const double expected = 0.25 * std::floor(std::sqrt(lateral * r) / 0.25);
  for (const double s : v) EXPECT_DOUBLE_EQ(s, expected);
  double length = 0;
  for (std::size_t k = 0; k < p.size(); ++k) length += (p[(k + 1) % p.size()] - p[k]).norm();
  EXPECT_NEAR(vehsim::qss_times(p, v, true).back(), length / expected, 1e-9);
  EXPECT_NEAR(length / expected, 2 * M_PI * r / expected, 1e-4);  // the polygon is the circle
}

TEST(Qss, AFlyingLapRepeatsItsSpeedsAndIsNoSlowerThanAStandingOne) {
  // An oval: two 200 m straights joined by half circles of 40 m.
  std::vector<GroundPoint> p;
  for (double s = 0; s < 200; s += 0.5) p.emplace_back(s, -40);
  for (double a = 0; a < M_PI; a += 0.5 / 40) p.emplace_back(200 + 40 * std::sin(a), -40 * std::cos(a));
  for (double s = 0; s < 200; s += 0.5) p.emplace_back(200 - s, 40);
  for (double a = 0; a < M_PI; a += 0.5 / 40) p.emplace_back(-40 * std::sin(a), 40 * std::cos(a));
  const QssLimits limits = constant_limits(4, 9, 9, 60);
  const std::vector<bool> none(p.size(), false);
  const std::vector<double> flying = vehsim::qss_speeds(p, vehsim::circle_curvature(p, 4, true), limits, none, true);
  const std::vector<double> standing =
      vehsim::qss_speeds(p, vehsim::circle_curvature(p, 4, false), limits, none, false);
  EXPECT_GE(flying.front(), 18.75);  // it crosses the line at the corner's speed, 0.25 * floor(4 sqrt(9 * 40))
  EXPECT_EQ(standing.front(), 0.0);
  EXPECT_LT(vehsim::qss_times(p, flying, true).back(), vehsim::qss_times(p, standing, true).back());
  // Every step between neighbours, the wrap included, keeps to the drive and brake limits.
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::size_t j = (k + 1) % p.size();
    const double ds = (p[j] - p[k]).norm(), dv2 = flying[j] * flying[j] - flying[k] * flying[k];
    EXPECT_LE(dv2, 2 * 4 * ds + 1e-9) << k;
    EXPECT_GE(dv2, -2 * 9 * ds - 1e-9) << k;
  }
}

}  // namespace
