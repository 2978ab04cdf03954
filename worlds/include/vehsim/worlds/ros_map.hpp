// ROS map_server maps (Nav2, f1tenth, slam_toolbox): a YAML file that names an occupancy image
// (8-bit PGM or PNG) and says how its pixels read, as map_server defines it.
#pragma once

#include "vehsim/worlds/world.hpp"

#include <optional>
#include <string>

namespace vehsim {

/// How map_server turns a pixel into occupancy.
enum class RosMapMode {
  kTrinary,  ///< occupied, free or unknown, by the two thresholds
  kScale,    ///< as trinary, with the pixels between the thresholds partly occupied
  kRaw,      ///< the pixel's value is the occupancy (0 free)
};

/// A map_server YAML file's keys.
struct RosMapYaml {
  std::string image;  ///< as written, relative to the YAML file's folder unless absolute
  double resolution_m = 0;
  GroundPoint origin_m{0, 0};  ///< map frame position of the lower-left pixel's outer corner
  double origin_yaw_rad = 0;
  bool negate = false;
  double occupied_thresh = 0, free_thresh = 0;
  RosMapMode mode = RosMapMode::kTrinary;
};

/// Parses a map_server YAML file's text; `path` labels errors. `image`, `resolution`, `origin`,
/// `negate`, `occupied_thresh` and `free_thresh` are required, `mode` is optional (trinary).
/// @throws InputError naming the key for a missing or unknown key, a value out of range, a
/// rotated origin (vehsim's grids are axis-aligned) or text that is not YAML.
RosMapYaml parse_ros_map_yaml(const std::string& text, const std::string& path);

/// Whether a pixel of grey value `grey` (0-255; a colour pixel's mean) is free, as map_server
/// reads it: the occupancy p is (255 - grey) / 255, or grey / 255 when negated; free when
/// p < free_thresh (raw mode: when grey is 0). Every other pixel (occupied, unknown, partly
/// occupied) is a wall in vehsim: a race goes only where the map says it is free.
bool ros_pixel_free(const RosMapYaml& map, int grey);

/// The world of a map_server map: one cell per pixel, the image's bottom row at
/// y = origin y (the map frame's y is vehsim's z). `resolution_m`, when given, replaces the
/// YAML's (f1tenth's maps are drawn at 0.05 m a pixel for small robots) and scales the origin
/// with it, so the same pixel stays at the same cell. No start or goal: give both, as for a
/// MovingAI map. @throws InputError naming the YAML or the image and what is wrong.
World load_ros_map(const std::string& yaml_path, std::optional<double> resolution_m = std::nullopt);

}  // namespace vehsim
