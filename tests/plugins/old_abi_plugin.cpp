// A plugin built for another plugin ABI version.
#include "vehsim/sim/racer.hpp"

extern "C" __attribute__((visibility("default"))) int vehsim_plugin_abi_version() { return 999; }
extern "C" __attribute__((visibility("default"))) void vehsim_plugin_register(vehsim::RacerRegistry&) {}
