// Path tracking for the course's car: pure pursuit with a speed-dependent look-ahead for the
// steering, and a PID on speed error with acceleration feed-forward for throttle and brakes.
#pragma once

#include "vehsim/controllers/pid.hpp"
#include "vehsim/planners/reeds_shepp.hpp"

#include <vector>

namespace vehsim {

/// One point of a car's reference: rear-axle pose, driving direction and planned speed.
struct CarReference {
  Pose2 pose;
  int direction = 1;      ///< +1 forward, -1 reverse
  double speed_mps = 0;   ///< planned speed magnitude here
  double accel_mps2 = 0;  ///< planned rate of change of the speed magnitude
};

/// Actuator command in the course's Move() ranges (see CarInput in vehicles/).
struct CarCommand {
  double steering = 0, accel = 0, footbrake = 0;
};

struct CarTrackingParams {
  double wheelbase_m = 2.87;
  double max_steer_rad = 25.0 * M_PI / 180.0;
  double lookahead_base_m = 3.0;   ///< look-ahead at standstill
  double lookahead_per_mps = 0.3;  ///< growth with speed (s)
  double lookahead_max_m = 14.0;
  double drive_accel_mps2 = 6.0;            ///< full throttle, for the feed-forward
  double brake_decel_mps2 = 9.0;            ///< full footbrake
  PidGains speed{0.4, 0.1, 0.0, 0.3, 1.0};  ///< on speed error (m/s) -> pedal fraction
};

class CarTrackingController {
 public:
  CarTrackingController(const std::vector<CarReference>* path, CarTrackingParams params = {});
  /// Command for the car at rear-axle pose `p` moving at signed forward speed `v_mps`.
  CarCommand command(const Pose2& p, double v_mps, double dt_s);
  /// Index of the reference point the car is at.
  std::size_t progress() const { return index_; }

 private:
  const std::vector<CarReference>* path_;
  CarTrackingParams prm_;
  Pid speed_pid_;
  std::size_t index_ = 0;
};

}  // namespace vehsim
