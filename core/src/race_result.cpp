#include "vehsim/core/race_result.hpp"

namespace vehsim {

std::optional<double> RaceResult::metric(std::string_view name) const {
  for (const Metric& m : metrics)
    if (m.name == name) return m.value;
  return std::nullopt;
}

}  // namespace vehsim
