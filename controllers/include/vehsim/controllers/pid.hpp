// A scalar PID controller with output and integral limits.
#pragma once

#include <algorithm>
#include <limits>

namespace vehsim {

struct PidGains {
  double kp = 0, ki = 0, kd = 0;
  double integral_limit = std::numeric_limits<double>::infinity();  ///< |integral term| cap
  double output_limit = std::numeric_limits<double>::infinity();    ///< |output| cap
};

class Pid {
 public:
  explicit Pid(PidGains gains = {}) : g_(gains) {}
  const PidGains& gains() const { return g_; }
  void reset() { integral_ = 0; }
  /// `error_rate` is the time derivative of the error, supplied by the caller (usually from a
  /// measured velocity, which is cleaner than differencing the error).
  double update(double error, double error_rate, double dt_s) {
    integral_ = std::clamp(integral_ + g_.ki * error * dt_s, -g_.integral_limit, g_.integral_limit);
    return std::clamp(g_.kp * error + integral_ + g_.kd * error_rate, -g_.output_limit, g_.output_limit);
  }

 private:
  PidGains g_;
  double integral_ = 0;
};

}  // namespace vehsim
