#include "vehsim/core/trajectory.hpp"

#include <algorithm>

namespace vehsim {

TrajectorySample TimedTrajectory::sample(double t) const {
  if (knots_.empty()) return {};
  if (t <= knots_.front().t_s) return knots_.front();
  if (t >= knots_.back().t_s) {
    TrajectorySample s = knots_.back();
    s.p_m += s.v_mps * (t - s.t_s);
    s.y_m += s.vy_mps * (t - s.t_s);
    s.a_mps2.setZero();
    s.ay_mps2 = 0;
    s.t_s = t;
    return s;
  }
  const auto it =
      std::upper_bound(knots_.begin(), knots_.end(), t, [](double v, const TrajectorySample& k) { return v < k.t_s; });
  const TrajectorySample& b = *it;
  const TrajectorySample& a = *(it - 1);
  const double tau = t - a.t_s, T = b.t_s - a.t_s;
  const double va = a.v_mps.norm(), vb = b.v_mps.norm();
  const double len = (b.p_m - a.p_m).norm();
  // Constant tangential acceleration over the segment: s = va tau + (vb - va) tau^2 / (2T).
  const double s = va * tau + (vb - va) * tau * tau / (2 * T);
  const double u = len > 0 ? std::clamp(s / len, 0.0, 1.0) : tau / T;
  TrajectorySample out;
  out.t_s = t;
  out.p_m = a.p_m + u * (b.p_m - a.p_m);
  out.v_mps = a.v_mps + u * (b.v_mps - a.v_mps);
  out.a_mps2 = a.a_mps2 + u * (b.a_mps2 - a.a_mps2);
  out.y_m = a.y_m + u * (b.y_m - a.y_m);
  out.vy_mps = a.vy_mps + u * (b.vy_mps - a.vy_mps);
  out.ay_mps2 = a.ay_mps2 + u * (b.ay_mps2 - a.ay_mps2);
  return out;
}

}  // namespace vehsim
