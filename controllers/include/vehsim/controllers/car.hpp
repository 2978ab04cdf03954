// Path tracking for the course's car.
#pragma once

#include "vehsim/controllers/pid.hpp"
#include "vehsim/core/car.hpp"
#include "vehsim/core/control.hpp"

#include <vector>

namespace vehsim {

/// One point of a car's reference: rear-axle pose, driving direction and planned speed.
struct CarReference {
  Pose2 pose;
  int direction = 1;      ///< +1 forward, -1 reverse
  double speed_mps = 0;   ///< planned speed magnitude here
  double accel_mps2 = 0;  ///< planned rate of change of the speed magnitude
  double grade = 0;       ///< ground's rise over run in the direction of travel (0 on flat worlds)
};

struct CarTrackingParams {
  double lookahead_base_m = 3.0;   ///< look-ahead at standstill
  double lookahead_per_mps = 0.3;  ///< growth with speed (s)
  double lookahead_max_m = 14.0;
  double drive_accel_mps2 = 6.0;            ///< full throttle, for the feed-forward
  double brake_decel_mps2 = 9.0;            ///< full footbrake
  PidGains speed{0.4, 0.1, 0.0, 0.3, 1.0};  ///< on speed error (m/s) -> pedal fraction
  std::size_t progress_window = 80;         ///< reference points searched ahead for the nearest
  double cusp_stop_mps = 0.5;               ///< below this speed near a cusp, take the next segment
  double cusp_reach_m = 1.5;                ///< "near a cusp"
  std::size_t speed_lead_points = 2;        ///< speed reference taken this far ahead (pedal lag)
};

/// Pure pursuit with a speed-dependent look-ahead ld = clamp(base + k |v|, base, max) for the
/// steering, delta = atan(2 L sin(alpha) / max(l, 1 m)) toward the point ld ahead on the
/// reference; a PID on the speed error with feed-forward of the planned acceleration plus the
/// gravity along the ground (g sin(atan(grade))) for throttle and brakes.
/// Stops at every cusp before driving on in the other direction. The reference is not owned, must
/// outlive the controller and must not change once driven (the controller keeps its segment
/// lengths and cusps). One controller per race; not thread-safe.
///
/// The default look-ahead is tuned for the built-in car racer's lines, which it verifies with this
/// tracker.
class CarTrackingController final : public Controller {
 public:
  CarTrackingController(const std::vector<CarReference>* path, const CarParams& car, CarTrackingParams params = {});
  /// Command (course ranges) for the car at rear-axle pose `p` moving at signed forward speed `v_mps`.
  CarCommand track(const Pose2& p, double v_mps, double dt_s);
  /// track() at the observation's rear-axle pose and forward speed.
  Command command(const Observation& observation) override;
  /// Index of the reference point the car is at.
  std::size_t progress() const { return index_; }

 private:
  void index_reference();
  std::size_t segment_end() const { return run_end_[index_]; }
  void update_progress(const Pose2& p, std::size_t seg_end);
  double pursuit_steering(const Pose2& p, double v_mps, std::size_t seg_end) const;
  void speed_pedals(double v_mps, std::size_t seg_end, double dt_s, CarCommand& cmd);

  const std::vector<CarReference>* path_;
  CarParams car_;
  CarTrackingParams prm_;
  Pid speed_pid_;
  std::size_t index_ = 0;
  std::vector<std::size_t> run_end_;  ///< per reference point: the last point of its drive direction
  std::vector<double> step_m_;        ///< per reference point but the last: the distance to the next
};

}  // namespace vehsim
