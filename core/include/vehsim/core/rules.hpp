// The race's rules (KTH DD2438, Assignment 1), each stated once.
#pragma once

namespace vehsim::rules {

constexpr int kStepHz = 50;               ///< fixed physics rate
constexpr double kStepS = 1.0 / kStepHz;  ///< 0.02 s
/// Time after k steps, k / 50 rounded once (k * 0.02 would accumulate the error of 0.02).
constexpr double time_after(long k) { return static_cast<double>(k) / kStepHz; }

constexpr double kReleaseHeightM = 3.0;   ///< vehicles are released this far above start_pos
constexpr double kGoalToleranceM = 10.0;  ///< 3D distance to goal_pos that ends the race
constexpr double kGiveUpS = 150.0;        ///< a race this long counts as did-not-finish
/// The longest race a simulation runs: an hour of 0.02 s steps keeps a race's record of its
/// steps under 20 MB (180 000 steps); a longer give-up time is refused.
constexpr double kMaxGiveUpS = 3600.0;
constexpr double kWallHeightM = 15.0;  ///< wall boxes are centred on the ground
constexpr double kGravityMps2 = 9.81;  ///< downward along -y
/// The drone's collision penalty: each new wall contact multiplies its acceleration limit by this
/// and stops it.
constexpr double kCollisionAccelFactor = 0.5;

}  // namespace vehsim::rules
