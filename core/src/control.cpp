#include "vehsim/core/control.hpp"

namespace vehsim {

const char* to_string(VehicleKind kind) { return kind == VehicleKind::kCar ? "car" : "drone"; }

std::optional<VehicleKind> vehicle_kind(std::string_view name) {
  if (name == "drone") return VehicleKind::kDrone;
  if (name == "car") return VehicleKind::kCar;
  return std::nullopt;
}

}  // namespace vehsim
