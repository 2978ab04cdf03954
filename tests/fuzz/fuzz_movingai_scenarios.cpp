// MovingAI scenario files (.scen), as sweep specs' query sets read them.
#include "fuzz_input.hpp"
#include "vehsim/worlds/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vehsim::fuzz::accept_or_refuse(
      data, size, [](const std::string& text) { vehsim::parse_movingai_scenarios(text, "fuzz.scen"); });
}
