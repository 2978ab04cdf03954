#include "vehsim/worlds/ros_map.hpp"

#include "grid_map.hpp"
#include "png_reader.hpp"
#include "vehsim/core/error.hpp"
#include "vehsim/core/input_file.hpp"

#include <yaml-cpp/yaml.h>

extern "C" {
#include <netpbm/pam.h>
}

#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <vector>

namespace vehsim {

namespace {

/// An 8-bit image, grey per pixel (the mean of its colour channels), rows top first.
struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> grey;
};

double yaml_number(const YAML::Node& node, const std::string& path, const std::string& key) {
  double v = 0;
  try {
    if (!node.IsScalar()) throw YAML::BadConversion(node.Mark());
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(path, key, "expected a number");
  }
  if (!std::isfinite(v)) throw InputError(path, key, "not a finite number");
  return v;
}

double threshold(const YAML::Node& node, const std::string& path, const std::string& key) {
  const double v = yaml_number(node, path, key);
  if (v < 0 || v > 1) throw InputError(path, key, "expected a number from 0 to 1, got " + std::to_string(v));
  return v;
}

bool negate_flag(const YAML::Node& node, const std::string& path) {
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  if (text == "0" || text == "false") return false;
  if (text == "1" || text == "true") return true;
  throw InputError(path, "negate", "expected 0 or 1");
}

RosMapMode mode_of(const YAML::Node& node, const std::string& path) {
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  if (text == "trinary") return RosMapMode::kTrinary;
  if (text == "scale") return RosMapMode::kScale;
  if (text == "raw") return RosMapMode::kRaw;
  throw InputError(path, "mode", "expected trinary, scale or raw, got '" + text.substr(0, 40) + "'");
}

void read_origin(const YAML::Node& node, const std::string& path, RosMapYaml& map) {
  if (!node.IsSequence() || node.size() != 3) throw InputError(path, "origin", "expected [x, y, yaw]");
  map.origin_m = {yaml_number(node[0], path, "origin[0]"), yaml_number(node[1], path, "origin[1]")};
  map.origin_yaw_rad = yaml_number(node[2], path, "origin[2]");
  if (map.origin_yaw_rad != 0)
    throw InputError(
        path, "origin[2]",
        "a rotated map (yaw " + std::to_string(map.origin_yaw_rad) + ") is not taken: vehsim's grids are axis-aligned");
}

// ---- images -------------------------------------------------------------------------------

/// netpbm reports errors by a message and a longjmp to one process-wide buffer: one reader at
/// a time, its message caught here.
std::mutex g_netpbm_mutex;
char g_netpbm_message[256];
void catch_netpbm_message(const char* msg) { std::snprintf(g_netpbm_message, sizeof g_netpbm_message, "%s", msg); }

/// The header (false: netpbm's error, in g_netpbm_message). Nothing here owns memory across the
/// longjmp.
bool read_pgm_header(std::FILE* f, struct pam* pam) {
  jmp_buf jump;
  pm_setjmpbuf(&jump);
  if (setjmp(jump)) {
    pm_setjmpbuf(nullptr);
    return false;
  }
  pnm_readpaminit(f, pam, sizeof(struct pam));  // the whole struct: PAM_STRUCT_SIZE trips UBSan
  pm_setjmpbuf(nullptr);
  return true;
}

/// The rows into `grey` (width * height), scaled from maxval to 255, through netpbm's row
/// buffer `*row` (the caller frees it, also after an error).
bool read_pgm_rows(const struct pam* pam, tuple** row, std::uint8_t* grey) {
  jmp_buf jump;
  pm_setjmpbuf(&jump);
  if (setjmp(jump)) {
    pm_setjmpbuf(nullptr);
    return false;
  }
  *row = pnm_allocpamrow(pam);
  for (int r = 0; r < pam->height; ++r) {
    pnm_readpamrow(pam, *row);
    for (int c = 0; c < pam->width; ++c)
      grey[static_cast<std::size_t>(r) * pam->width + c] =
          static_cast<std::uint8_t>(std::lround((*row)[c][0] * 255.0 / static_cast<double>(pam->maxval)));
  }
  pm_setjmpbuf(nullptr);
  return true;
}

GreyImage read_pgm(const std::string& path) {
  const std::lock_guard<std::mutex> one(g_netpbm_mutex);
  static const bool started = [] {
    pm_init("vehsim", 0);
    pm_setusererrormsgfn(catch_netpbm_message);
    return true;
  }();
  (void)started;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "image", "cannot open for reading");
  // Only PGM's magic numbers reach netpbm: its other formats' headers (PAM's) leak on an error.
  char magic[2] = {0, 0};
  if (std::fread(magic, 1, 2, f) != 2 || magic[0] != 'P' || (magic[1] != '2' && magic[1] != '5')) {
    std::fclose(f);
    throw InputError(path, "image", "not an 8-bit greyscale PGM (P2 or P5, maxval at most 255)");
  }
  std::rewind(f);
  struct pam pam {};
  g_netpbm_message[0] = '\0';
  if (!read_pgm_header(f, &pam)) {
    std::fclose(f);
    throw InputError(path, "image", std::string("not a readable PGM (") + g_netpbm_message + ")");
  }
  if (PAM_FORMAT_TYPE(pam.format) != PGM_TYPE || pam.maxval > 255 || pam.maxval < 1) {
    std::fclose(f);
    throw InputError(path, "image", "not an 8-bit greyscale PGM (P2 or P5, maxval at most 255)");
  }
  try {
    check_grid_cells(pam.width, pam.height, path, "image", "width * height");
  } catch (...) {
    std::fclose(f);
    throw;
  }
  GreyImage img{pam.width, pam.height, std::vector<std::uint8_t>(static_cast<std::size_t>(pam.width) * pam.height)};
  tuple* row = nullptr;
  const bool ok = read_pgm_rows(&pam, &row, img.grey.data());
  if (row) pnm_freepamrow(row);
  std::fclose(f);
  if (!ok) throw InputError(path, "image", std::string("not a readable PGM (") + g_netpbm_message + ")");
  return img;
}

/// libpng's header, with the transforms to 8 bits a channel; false with `why`. Nothing here
/// owns memory across the longjmp.
bool read_png_header(PngReader& r, std::FILE* f, png_uint_32* w, png_uint_32* h, int* depth, int* channels,
                     std::string& why) {
  if (setjmp(png_jmpbuf(r.png))) {
    why = r.message[0] ? r.message : "not a readable PNG";
    return false;
  }
  png_init_io(r.png, f);
  png_read_info(r.png, r.info);
  *w = png_get_image_width(r.png, r.info);
  *h = png_get_image_height(r.png, r.info);
  *depth = png_get_bit_depth(r.png, r.info);
  const int colour = png_get_color_type(r.png, r.info);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(r.png);
  if (colour == PNG_COLOR_TYPE_GRAY && *depth < 8) png_set_expand_gray_1_2_4_to_8(r.png);
  if (png_get_valid(r.png, r.info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(r.png);
  png_read_update_info(r.png, r.info);
  *channels = png_get_channels(r.png, r.info);
  return true;
}

bool read_png_pixels(PngReader& r, std::vector<png_bytep>& rows, std::string& why) {
  if (setjmp(png_jmpbuf(r.png))) {
    why = r.message[0] ? r.message : "not a readable PNG";
    return false;
  }
  png_read_image(r.png, rows.data());
  png_read_end(r.png, nullptr);
  return true;
}

GreyImage read_png(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "image", "cannot open for reading");
  PngReader r;
  if (!r.create()) {
    std::fclose(f);
    throw InputError(path, "image", "cannot set up the PNG reader");
  }
  png_uint_32 w = 0, h = 0;
  int depth = 0, channels = 0;
  std::string why;
  if (!read_png_header(r, f, &w, &h, &depth, &channels, why)) {
    std::fclose(f);
    throw InputError(path, "image", "not a readable PNG (" + why + ")");
  }
  auto refuse = [&](const std::string& what) {
    std::fclose(f);
    throw InputError(path, "image", what);
  };
  if (depth == 16) refuse("the PNG has 16-bit samples; a map's image is 8-bit");
  if (w > 100000 || h > 100000) refuse("the PNG is larger than 100000 pixels a side");
  try {
    check_grid_cells(static_cast<int>(w), static_cast<int>(h), path, "image", "width * height");
  } catch (...) {
    std::fclose(f);
    throw;
  }
  std::vector<png_byte> bytes(static_cast<std::size_t>(w) * h * channels);
  std::vector<png_bytep> rows(h);
  for (png_uint_32 k = 0; k < h; ++k) rows[k] = bytes.data() + static_cast<std::size_t>(k) * w * channels;
  const bool ok = read_png_pixels(r, rows, why);
  std::fclose(f);
  if (!ok) throw InputError(path, "image", "not a readable PNG (" + why + ")");
  GreyImage img{static_cast<int>(w), static_cast<int>(h), std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h)};
  const int colours = channels >= 3 ? 3 : 1;  // grey (and alpha), or RGB (and alpha): alpha left out
  for (std::size_t k = 0; k < img.grey.size(); ++k) {
    int sum = 0;
    for (int c = 0; c < colours; ++c) sum += bytes[k * channels + c];
    img.grey[k] = static_cast<std::uint8_t>((sum + colours / 2) / colours);
  }
  return img;
}

GreyImage read_map_image(const std::string& image_path, const std::string& yaml_path) {
  const std::string ext = std::filesystem::path(image_path).extension().string();
  if (ext == ".pgm") return read_pgm(image_path);
  if (ext == ".png") return read_png(image_path);
  throw InputError(yaml_path, "image", "expected a .pgm or .png file, got '" + image_path + "'");
}

}  // namespace

RosMapYaml parse_ros_map_yaml(const std::string& text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "yaml", "not YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
  if (!root.IsMap()) throw InputError(path, "yaml", "expected a mapping of keys (image, resolution, origin, ...)");
  static const std::set<std::string> kKeys = {"image",           "resolution",  "origin", "negate",
                                              "occupied_thresh", "free_thresh", "mode"};
  std::set<std::string> seen;
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (!kKeys.count(key)) throw InputError(path, key.substr(0, 40), "unknown key");
    if (!seen.insert(key).second) throw InputError(path, key, "given twice");
  }
  for (const char* key : {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"})
    if (!seen.count(key)) throw InputError(path, key, "missing");
  RosMapYaml map;
  map.image = root["image"].IsScalar() ? root["image"].Scalar() : "";
  if (map.image.empty()) throw InputError(path, "image", "expected the image's file name");
  map.resolution_m = yaml_number(root["resolution"], path, "resolution");
  if (!(map.resolution_m > 0)) throw InputError(path, "resolution", "must be a positive number of metres per pixel");
  read_origin(root["origin"], path, map);
  map.negate = negate_flag(root["negate"], path);
  map.occupied_thresh = threshold(root["occupied_thresh"], path, "occupied_thresh");
  map.free_thresh = threshold(root["free_thresh"], path, "free_thresh");
  if (!(map.free_thresh < map.occupied_thresh)) throw InputError(path, "free_thresh", "must be below occupied_thresh");
  if (seen.count("mode")) map.mode = mode_of(root["mode"], path);
  return map;
}

bool ros_pixel_free(const RosMapYaml& map, int grey) {
  if (map.mode == RosMapMode::kRaw) return grey == 0;
  const double occupancy = map.negate ? grey / 255.0 : (255 - grey) / 255.0;
  return occupancy < map.free_thresh;
}

World load_ros_map(const std::string& yaml_path, std::optional<double> resolution_m) {
  const RosMapYaml map = parse_ros_map_yaml(read_input_file(yaml_path), yaml_path);
  if (resolution_m && !(*resolution_m > 0 && std::isfinite(*resolution_m)))
    throw InputError(yaml_path, "cell_size_m", "must be a positive number of metres");
  std::filesystem::path image = map.image;
  if (image.is_relative()) image = std::filesystem::path(yaml_path).parent_path() / image;
  const GreyImage img = read_map_image(image.string(), yaml_path);
  const int w = img.width, h = img.height;
  std::vector<std::uint8_t> wall(static_cast<std::size_t>(w) * h, 0);
  for (int row = 0; row < h; ++row)  // the image's top row first; the map's bottom row at its origin
    for (int c = 0; c < w; ++c)
      wall[static_cast<std::size_t>(c) * h + (h - 1 - row)] =
          ros_pixel_free(map, img.grey[static_cast<std::size_t>(row) * w + c]) ? 0 : 1;
  const double cell_m = resolution_m.value_or(map.resolution_m);
  const GroundPoint origin_m = map.origin_m * (cell_m / map.resolution_m);
  if (!origin_m.allFinite())
    throw InputError(yaml_path, "origin", "scaled by the cell size over the resolution, it is not a finite number");
  return grid_map_world(yaml_path, w, h, origin_m, cell_m, std::move(wall),
                        resolution_m ? "cell_size_m" : "resolution");
}

}  // namespace vehsim
