// plan.json of a saved run, as `vehsim render --plan` reads it.
#include "fuzz_input.hpp"
#include "vehsim/render/replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vehsim::fuzz::accept_or_refuse(data, size, [](const std::string& text) {
    vehsim::SnapshotScene scene;
    vehsim::parse_plan_json(text, "plan.json", scene);
  });
}
