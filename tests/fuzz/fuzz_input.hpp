// Shared by the fuzz targets: what a reader may do with arbitrary bytes. It may refuse them with
// an InputError (the one-line message the command line prints); any other exception, a crash, a
// sanitizer report, a leak, a hang or an allocation over the fuzzer's limits is a defect.
#pragma once

#include "vehsim/core/error.hpp"

#include "vehsim/worlds/world.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace vehsim::fuzz {

template <class Read>
int accept_or_refuse(const std::uint8_t* data, std::size_t size, Read&& read) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    read(text);
  } catch (const InputError&) {
  }
  return 0;
}

/// A scratch directory of this fuzzing process.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("vehsim_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Heightfield files: the input becomes `file_name` in a scratch directory, read through a 2 x 2
/// course terrain that names it (as a user's world would).
inline int heightfield_file(const std::uint8_t* data, std::size_t size, const std::string& file_name) {
  const std::filesystem::path& dir = scratch_dir();
  std::ofstream(dir / file_name, std::ios::binary).write(reinterpret_cast<const char*>(data), size);
  const std::string world = R"({"x_low": 0, "x_high": 20, "x_N": 2, "z_low": 0, "z_high": 20, "z_N": 2,
      "traversability": [[0, 0], [0, 0]], "start_pos": {"x": 5, "y": 0, "z": 5},
      "goal_pos": {"x": 15, "y": 0, "z": 15}, "heightfield": {"file": ")" +
                            file_name + R"(", "height_range_m": [0, 10]}})";
  return accept_or_refuse(data, size,
                          [&](const std::string&) { parse_course_terrain(world, (dir / "world.json").string()); });
}

/// ROS map images: the input becomes `file_name` in a scratch directory, loaded through a
/// map_server YAML file that names it.
inline int ros_map_image(const std::uint8_t* data, std::size_t size, const std::string& file_name) {
  const std::filesystem::path& dir = scratch_dir();
  std::ofstream(dir / file_name, std::ios::binary).write(reinterpret_cast<const char*>(data), size);
  const std::string yaml = (dir / (file_name + ".yaml")).string();
  std::ofstream(yaml) << "image: " << file_name
                      << "\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return accept_or_refuse(data, size, [&](const std::string&) { load_world_file(yaml, 1.0); });
}

}  // namespace vehsim::fuzz
