// A plugin that tries to register a racer under a built-in's name.
#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/plugin.hpp"

VEHSIM_PLUGIN(registry) { registry.add(vehsim::make_drone_racer()); }
