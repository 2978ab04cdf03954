// A ROS map's PNG image, named by a map_server YAML file.
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vehsim::fuzz::ros_map_image(data, size, "map.png");
}
