#include "vehsim/sim/plugin.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

namespace vehsim {

namespace {
using AbiFn = int (*)();
using RegisterFn = void (*)(RacerRegistry&);

std::string last_dl_error() {
  const char* e = dlerror();
  return e ? e : "unknown error";
}
}  // namespace

void load_plugin(const std::string& path, RacerRegistry& registry) {
  const char* field = "plugin";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, field, "no such file");
  // dlopen searches the library path for a bare name; a path with a slash is taken as it is.
  const std::string where = path.find('/') == std::string::npos ? "./" + path : path;
  void* lib = dlopen(where.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib) throw InputError(path, field, "cannot load: " + last_dl_error());
  dlerror();
  auto abi = reinterpret_cast<AbiFn>(dlsym(lib, VEHSIM_PLUGIN_ABI_SYMBOL));
  auto reg = reinterpret_cast<RegisterFn>(dlsym(lib, VEHSIM_PLUGIN_REGISTER_SYMBOL));
  if (!abi || !reg) {
    dlclose(lib);
    throw InputError(path, field,
                     std::string("not a vehsim plugin: no ") +
                         (abi ? VEHSIM_PLUGIN_REGISTER_SYMBOL : VEHSIM_PLUGIN_ABI_SYMBOL) +
                         " entry point (define it with VEHSIM_PLUGIN)");
  }
  const int version = abi();
  if (version != VEHSIM_PLUGIN_ABI_VERSION) {
    dlclose(lib);
    throw InputError(path, field,
                     "built for plugin ABI " + std::to_string(version) + ", this vehsim has ABI " +
                         std::to_string(VEHSIM_PLUGIN_ABI_VERSION) + ": rebuild it against this vehsim");
  }
  try {
    reg(registry);
  } catch (const std::exception& e) {
    throw InputError(path, field, std::string("registering its racers failed: ") + e.what());
  }
}

}  // namespace vehsim
