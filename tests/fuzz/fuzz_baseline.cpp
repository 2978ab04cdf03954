// Lap-time baselines, as `vehsim race --check` reads them.
#include "fuzz_input.hpp"
#include "vehsim/sim/baseline.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vehsim::fuzz::accept_or_refuse(data, size,
                                        [](const std::string& text) { vehsim::parse_baseline(text, "baseline.json"); });
}
