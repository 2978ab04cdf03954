// What a race records: one plain struct per physics step, and named result figures.
#pragma once

#include <Eigen/Core>

#include <string>

namespace vehsim {

/// One physics step of the race as recorded; world frame (y up), metres, seconds.
struct StepRecord {
  double t_s = 0;
  Eigen::Vector3d p_m{0, 0, 0}, v_mps{0, 0, 0}, a_mps2{0, 0, 0};
  int collisions = 0;     ///< collisions so far
  double ground_y_m = 0;  ///< ground height under p_m (not part of the trajectory hash)
};

/// A named figure of a race result that only some vehicles have, e.g. a car's "reversing_s".
/// The name carries the unit, as every field of a result does.
struct Metric {
  std::string name;
  double value = 0;
};

}  // namespace vehsim
