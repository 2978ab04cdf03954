#include "vehsim/controllers/car.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vehsim/core/rules.hpp"

namespace vehsim {

namespace {
constexpr double kMinPursuitDistanceM = 1.0;  // pure pursuit's chord is never taken shorter
constexpr double kSegmentEndM = 0.5;          // this close to a segment's end, hold its heading
constexpr double kTieShare = 1e-12;           // squared distances this close to the least are ranked by hypot
}  // namespace

CarTrackingController::CarTrackingController(const std::vector<CarReference>* path, const CarParams& car,
                                             CarTrackingParams params)
    : path_(path), car_(car), prm_(params), speed_pid_(params.speed) {}

Command CarTrackingController::command(const Observation& o) {
  return track(car_.rear_axle_pose(o.position_m, o.heading_rad), o.forward_speed_mps, o.dt_s);
}

void CarTrackingController::index_reference() {
  const std::vector<CarReference>& ref = *path_;
  run_end_.resize(ref.size());
  step_m_.resize(ref.size() - 1);
  for (std::size_t k = ref.size(); k-- > 0;) {
    const bool run_goes_on = k + 1 < ref.size() && ref[k + 1].direction == ref[k].direction;
    run_end_[k] = run_goes_on ? run_end_[k + 1] : k;
    if (k + 1 < ref.size())
      step_m_[k] = std::hypot(ref[k + 1].pose.x_m - ref[k].pose.x_m, ref[k + 1].pose.z_m - ref[k].pose.z_m);
  }
}

/// Progress: nearest point ahead within a short window, never past a cusp.
void CarTrackingController::update_progress(const Pose2& p, std::size_t seg_end) {
  // The first reference point of least distance within the window. Squared distances rank the
  // points; the few within rounding of the least are ranked again by their correctly rounded
  // distance, so ties resolve exactly as they would on distances alone.
  const std::vector<CarReference>& ref = *path_;
  auto dist_sq = [&](std::size_t k) {
    const double dx = ref[k].pose.x_m - p.x_m, dz = ref[k].pose.z_m - p.z_m;
    return dx * dx + dz * dz;
  };
  const std::size_t window = std::min(seg_end, index_ + prm_.progress_window);
  double least_sq = dist_sq(index_);
  for (std::size_t k = index_ + 1; k <= window; ++k) least_sq = std::min(least_sq, dist_sq(k));
  const double near_sq = least_sq * (1 + kTieShare) + std::numeric_limits<double>::min();
  std::size_t best = index_;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t k = index_; k <= window; ++k) {
    if (dist_sq(k) > near_sq) continue;
    const double d = std::hypot(ref[k].pose.x_m - p.x_m, ref[k].pose.z_m - p.z_m);
    if (d < best_d) {
      best = k;
      best_d = d;
    }
  }
  index_ = best;
}

/// Pure pursuit toward the point one look-ahead along the path (or the cusp, if nearer), as a
/// steering fraction in the course's sign (+1 right).
double CarTrackingController::pursuit_steering(const Pose2& p, double v, std::size_t seg_end) const {
  const std::vector<CarReference>& ref = *path_;
  const int dir = ref[index_].direction;
  const double ld = std::clamp(prm_.lookahead_base_m + prm_.lookahead_per_mps * std::abs(v), prm_.lookahead_base_m,
                               prm_.lookahead_max_m);
  std::size_t t = index_;
  double along = 0;
  while (t < seg_end && along < ld) along += step_m_[t++];
  double dx = ref[t].pose.x_m - p.x_m, dz = ref[t].pose.z_m - p.z_m;
  double l = std::hypot(dx, dz);
  if (l < kSegmentEndM && t + 1 < ref.size()) {  // at the end of a segment: keep the path's heading
    dx = std::cos(ref[t].pose.heading_rad) * dir;
    dz = std::sin(ref[t].pose.heading_rad) * dir;
    l = 1.0;
  }
  const double travel = p.heading_rad + (dir < 0 ? M_PI : 0.0);
  const double alpha = wrap_angle(std::atan2(dz, dx) - travel);
  const double delta = std::atan2(2 * car_.wheelbase_m() * std::sin(alpha), std::max(l, kMinPursuitDistanceM));
  // delta > 0 turns the heading up (left); backing up, the same wheel angle turns the direction
  // of travel the other way. The course's steering is +1 to the right.
  return -std::clamp(dir * delta / car_.max_steer_rad, -1.0, 1.0);
}

/// Speed along the direction of travel, the reference taken a little ahead to cover pedal lag.
void CarTrackingController::speed_pedals(double v, std::size_t seg_end, double dt, CarCommand& cmd) {
  const std::vector<CarReference>& ref = *path_;
  const int dir = ref[index_].direction;
  const std::size_t ahead = std::min(seg_end, index_ + prm_.speed_lead_points);
  const double v_ref = ref[ahead].speed_mps, grade = ref[ahead].grade;
  // What the pedals must add: the planned acceleration, and hold against gravity on a grade.
  const double a_ref = ref[ahead].accel_mps2 + rules::kGravityMps2 * grade / std::sqrt(1 + grade * grade);
  const double v_travel = dir * v;
  const double ff = a_ref >= 0 ? a_ref / prm_.drive_accel_mps2 : a_ref / prm_.brake_decel_mps2;
  const double u = std::clamp(ff + speed_pid_.update(v_ref - v_travel, 0.0, dt), -1.0, 1.0);
  if (dir > 0) {
    cmd.accel = std::max(0.0, u);
    cmd.footbrake = -std::max(0.0, -u);
  } else {
    // Reverse: the footbrake drives backward, the throttle slows a backward roll.
    cmd.footbrake = -std::max(0.0, u);
    cmd.accel = std::max(0.0, -u);
  }
}

CarCommand CarTrackingController::track(const Pose2& p, double v, double dt) {
  const std::vector<CarReference>& ref = *path_;
  CarCommand cmd;
  if (ref.empty()) return cmd;
  if (run_end_.size() != ref.size()) index_reference();
  const std::size_t seg_end = segment_end();
  update_progress(p, seg_end);
  if (seg_end + 1 < ref.size() && std::abs(v) < prm_.cusp_stop_mps &&
      std::hypot(ref[seg_end].pose.x_m - p.x_m, ref[seg_end].pose.z_m - p.z_m) < prm_.cusp_reach_m) {
    index_ = seg_end + 1;  // stopped at the cusp: take the next segment
    speed_pid_.reset();
    return track(p, v, dt);
  }
  cmd.steering = pursuit_steering(p, v, seg_end);
  speed_pedals(v, seg_end, dt, cmd);
  return cmd;
}

}  // namespace vehsim
