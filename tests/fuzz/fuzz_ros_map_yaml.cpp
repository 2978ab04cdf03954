// ROS map_server YAML files (vehsim/worlds/ros_map.hpp), their keys and values.
#include "fuzz_input.hpp"
#include "vehsim/worlds/ros_map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vehsim::fuzz::accept_or_refuse(data, size,
                                        [](const std::string& text) { vehsim::parse_ros_map_yaml(text, "map.yaml"); });
}
