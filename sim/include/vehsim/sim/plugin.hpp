// Plugins: shared libraries that add racers to a registry, loaded by `--plugin PATH`.
//
// A plugin defines its entry point with VEHSIM_PLUGIN, which also records the plugin ABI version
// it was built against; vehsim refuses a plugin built for another version.
//
//   #include <vehsim/sim/plugin.hpp>
//   VEHSIM_PLUGIN(registry) {
//     registry.add(std::make_shared<MyRacer>());
//   }
//
// Link the plugin with vehsim::vehsim (find_package(vehsim)); see examples/.
#pragma once

#include "vehsim/sim/racer.hpp"

#include <string>

/// The ABI of Racer, Vehicle, Controller, RacePlan, Observation and the commands; bumped when
/// they change (2: DroneCommand and DroneState carry the vertical, VehicleBody the ground;
/// 3: Observation without the plan, RaceResult in core).
#define VEHSIM_PLUGIN_ABI_VERSION 3

#define VEHSIM_PLUGIN_ABI_SYMBOL "vehsim_plugin_abi_version"
#define VEHSIM_PLUGIN_REGISTER_SYMBOL "vehsim_plugin_register"

/// Defines the plugin's two entry points; the body registers racers with `registry`.
#define VEHSIM_PLUGIN(registry)                                                       \
  extern "C" __attribute__((visibility("default"))) int vehsim_plugin_abi_version() { \
    return VEHSIM_PLUGIN_ABI_VERSION;                                                 \
  }                                                                                   \
  extern "C" __attribute__((visibility("default"))) void vehsim_plugin_register(::vehsim::RacerRegistry& registry)

namespace vehsim {

/// Loads the shared library at `path` and lets it register its racers with `registry`. The
/// library stays loaded until the process ends. Not thread-safe.
/// @throws InputError(path, "plugin", ...) when the file cannot be loaded, lacks the entry
/// points, was built for another ABI version, or registers a racer badly (a taken name, say).
void load_plugin(const std::string& path, RacerRegistry& registry);

}  // namespace vehsim
