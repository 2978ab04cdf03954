// Greyscale PNG heightfields (8 or 16 bit), as a course terrain's "heightfield": {"file": ...}.
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vehsim::fuzz::heightfield_file(data, size, "ground.png");
}
