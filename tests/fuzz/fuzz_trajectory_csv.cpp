// trajectory.csv of a saved run, as `vehsim render` reads it.
#include "fuzz_input.hpp"
#include "vehsim/render/replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vehsim::fuzz::accept_or_refuse(data, size, [](const std::string& text) {
    vehsim::SnapshotScene scene;
    vehsim::parse_trajectory_csv(text, "trajectory.csv", scene);
  });
}
