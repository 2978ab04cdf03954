// The course car's limits measured in Bullet on a flat world without walls: drive and braking
// acceleration by speed from straight runs, lateral acceleration by speed from skidpads driven by
// the car racer's own tracker. Part of vehsim_car_reference.
#pragma once

#include "vehsim/core/car.hpp"
#include "vehsim/sim/simulation.hpp"
#include "vehsim/vehicles/vehicle.hpp"
#include "vehsim/worlds/world.hpp"

#include <algorithm>
#include <vector>

namespace vehsim::bench {

constexpr double kBinMps = 1.0;  // speed bins of the measured tables

/// A table by speed bin, made from samples: each bin's median (drive, braking: robust to the
/// single steps where the wheels catch or lock) or greatest (lateral).
struct BySpeed {
  std::vector<std::vector<double>> samples;
  std::vector<double> value;
  void add(double speed_mps, double v) {
    const auto k = static_cast<std::size_t>(std::max(0.0, speed_mps) / kBinMps);
    if (k >= samples.size()) samples.resize(k + 1);
    samples[k].push_back(v);
  }
  void finish(bool peak) {
    value.assign(samples.size(), 0.0);
    for (std::size_t k = 0; k < samples.size(); ++k) {
      std::vector<double>& s = samples[k];
      if (s.empty()) continue;
      std::sort(s.begin(), s.end());
      value[k] = peak ? s.back() : s[s.size() / 2];
    }
    fill_gaps();
  }
  /// A bin without samples: linear between its measured neighbours, the nearest beyond the ends.
  void fill_gaps() {
    int last = -1;
    for (int k = 0; k < static_cast<int>(value.size()); ++k) {
      if (samples[k].empty()) continue;
      if (last < 0)
        for (int j = 0; j < k; ++j) value[j] = value[k];
      else
        for (int j = last + 1; j < k; ++j) value[j] = value[last] + (value[k] - value[last]) * (j - last) / (k - last);
      last = k;
    }
    for (int j = last + 1; last >= 0 && j < static_cast<int>(value.size()); ++j) value[j] = value[last];
  }
  /// Linear between bin centres; the end bins beyond the table.
  double at(double speed_mps) const {
    if (value.empty()) return 0;
    const double x = std::max(0.0, speed_mps / kBinMps - 0.5);
    const auto k = std::min(static_cast<std::size_t>(x), value.size() - 1);
    if (k + 1 >= value.size()) return value.back();
    return value[k] + (x - k) * (value[k + 1] - value[k]);
  }
};

/// One skidpad's outcome: the fastest speed before the car left the circle, the radius it held
/// then, and whether it left at all (a car that reaches the top of the ramp has not shown a limit).
struct Skidpad {
  double radius_m = 0, held_m = 0, speed_mps = 0;
  bool left = false;
};

/// What the measurements found.
struct Limits {
  BySpeed drive_mps2, brake_mps2, lateral_mps2;
  double release_s = 0;  ///< from the release until the car moves
  double top_mps = 0;
  double brake_level = 0;  ///< the footbrake that measured the braking
  std::vector<Skidpad> skidpads;
};

/// Measures the car's limits (a minute or so of simulated driving).
Limits measure_limits(const Vehicle& car, const CarParams& params);
/// Prints the limits as Markdown tables.
void print_limits(const Limits& l);

}  // namespace vehsim::bench
