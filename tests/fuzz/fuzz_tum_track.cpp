// Circuits in the TUM racetrack database's format (vehsim/worlds/track.hpp).
#include "fuzz_input.hpp"
#include "vehsim/worlds/track.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vehsim::fuzz::accept_or_refuse(data, size,
                                        [](const std::string& text) { vehsim::parse_tum_track(text, "track.csv"); });
}
