// Course terrain JSON, heightfields inline or in files beside it included.
#include "fuzz_input.hpp"
#include "vehsim/worlds/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vehsim::fuzz::accept_or_refuse(
      data, size, [](const std::string& text) { vehsim::parse_course_terrain(text, VEHSIM_FUZZ_WORLD_PATH); });
}
