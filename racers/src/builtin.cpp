#include "vehsim/racers/builtin.hpp"

namespace vehsim {

void register_builtin_racers(RacerRegistry& registry) {
  if (!registry.find("drone")) registry.add(make_drone_racer());
  if (!registry.find("car")) registry.add(make_car_racer());
}

}  // namespace vehsim
