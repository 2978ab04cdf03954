#include "vehsim/controllers/car.hpp"

#include <algorithm>
#include <cmath>

namespace vehsim {

CarTrackingController::CarTrackingController(const std::vector<CarReference>* path, CarTrackingParams params)
    : path_(path), prm_(params), speed_pid_(params.speed) {}

CarCommand CarTrackingController::command(const Pose2& p, double v, double dt) {
  const std::vector<CarReference>& ref = *path_;
  CarCommand cmd;
  if (ref.empty()) return cmd;
  auto dist = [&](std::size_t k) { return std::hypot(ref[k].pose.x_m - p.x_m, ref[k].pose.z_m - p.z_m); };
  // Progress: nearest point ahead within a short window, never past a cusp until stopped there.
  std::size_t seg_end = index_;
  while (seg_end + 1 < ref.size() && ref[seg_end + 1].direction == ref[index_].direction) ++seg_end;
  const std::size_t window = std::min(seg_end, index_ + 80);
  std::size_t best = index_;
  for (std::size_t k = index_; k <= window; ++k)
    if (dist(k) < dist(best)) best = k;
  index_ = best;
  if (seg_end + 1 < ref.size() && std::abs(v) < 0.5 && dist(seg_end) < 1.5) {
    index_ = seg_end;
    ++index_;  // stopped at the cusp: take the next segment
    speed_pid_.reset();
    return command(p, v, dt);
  }
  const CarReference& here = ref[index_];
  const int dir = here.direction;

  // Pure pursuit toward the point one look-ahead along the path (or the cusp, if nearer).
  const double ld = std::clamp(prm_.lookahead_base_m + prm_.lookahead_per_mps * std::abs(v), prm_.lookahead_base_m,
                               prm_.lookahead_max_m);
  std::size_t t = index_;
  double along = 0;
  while (t < seg_end && along < ld) {
    along += std::hypot(ref[t + 1].pose.x_m - ref[t].pose.x_m, ref[t + 1].pose.z_m - ref[t].pose.z_m);
    ++t;
  }
  double dx = ref[t].pose.x_m - p.x_m, dz = ref[t].pose.z_m - p.z_m;
  double l = std::hypot(dx, dz);
  if (l < 0.5 && t + 1 < ref.size()) {  // at the end of a segment: keep the path's heading
    dx = std::cos(ref[t].pose.heading_rad) * dir;
    dz = std::sin(ref[t].pose.heading_rad) * dir;
    l = 1.0;
  }
  const double travel = p.heading_rad + (dir < 0 ? M_PI : 0.0);
  const double alpha = wrap_angle(std::atan2(dz, dx) - travel);
  const double delta = std::atan2(2 * prm_.wheelbase_m * std::sin(alpha), std::max(l, 1.0));
  // Backing up, the same steering angle turns the direction of travel the other way.
  cmd.steering = std::clamp(dir * delta / prm_.max_steer_rad, -1.0, 1.0);

  // Speed along the direction of travel, reference taken a little ahead to cover pedal lag.
  const std::size_t ahead = std::min(seg_end, index_ + 2);
  const double v_ref = ref[ahead].speed_mps, a_ref = ref[ahead].accel_mps2;
  const double v_travel = dir * v;
  const double ff = a_ref >= 0 ? a_ref / prm_.drive_accel_mps2 : a_ref / prm_.brake_decel_mps2;
  const double u = std::clamp(ff + speed_pid_.update(v_ref - v_travel, 0.0, dt), -1.0, 1.0);
  if (dir > 0) {
    cmd.accel = std::max(0.0, u);
    cmd.footbrake = std::max(0.0, -u);
  } else {
    // Reverse: the footbrake drives backward, the throttle slows a backward roll.
    cmd.footbrake = std::max(0.0, u);
    cmd.accel = std::max(0.0, -u);
  }
  return cmd;
}

}  // namespace vehsim
