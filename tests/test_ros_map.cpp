// ROS map_server maps: the YAML's keys as map_server defines them, 8-bit PGM and PNG images, the
// same world as the same map written as a MovingAI file, and every bad input refused in one line.
#include "test_util.hpp"
#include "vehsim/core/error.hpp"
#include "vehsim/worlds/ros_map.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <string>
#include <vector>

namespace {

using vehsim::InputError;
using vehsim::RosMapMode;
using vehsim::RosMapYaml;
using vehsim::World;

// A 9 x 6 map, top row first as an image shows it: '#' occupied (black), '.' free (white),
// '?' unknown (map_server's grey, 205).
const std::vector<std::string> kRows = {
    "#########",  //
    "#...#...#",  //
    "#.?.#.#.#",  //
    "#...#.#.#",  //
    "#.....#.#",  //
    "#########",
};

int grey_of(char c) { return c == '#' ? 0 : c == '.' ? 254 : 205; }

std::string pgm_text(const std::vector<std::string>& rows, bool binary = true, int maxval = 255) {
  std::string out = std::string(binary ? "P5" : "P2") + "\n# made by test_ros_map\n" + std::to_string(rows[0].size()) +
                    " " + std::to_string(rows.size()) + "\n" + std::to_string(maxval) + "\n";
  for (const std::string& row : rows)
    for (const char c : row) {
      const int v = grey_of(c) * maxval / 255;
      if (binary && maxval > 255) {
        out += static_cast<char>(v >> 8);
        out += static_cast<char>(v & 0xff);
      } else if (binary) {
        out += static_cast<char>(v);
      } else {
        out += std::to_string(v) + " ";
      }
    }
  return out;
}

/// An RGB PNG of the rows (each grey as an RGB triple).
void write_png_rgb(const std::string& path, const std::vector<std::string>& rows) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  const int w = static_cast<int>(rows[0].size()), h = static_cast<int>(rows.size());
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<png_byte> line(static_cast<std::size_t>(w) * 3);
  for (const std::string& row : rows) {
    for (int c = 0; c < w; ++c)
      line[3 * c] = line[3 * c + 1] = line[3 * c + 2] = static_cast<png_byte>(grey_of(row[c]));
    png_write_row(png, line.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

std::string yaml(const std::string& image, const std::string& extra = "", double resolution = 1.0,
                 const std::string& origin = "[0.0, 0.0, 0.0]") {
  return "image: " + image + "\nresolution: " + std::to_string(resolution) + "\norigin: " + origin +
         "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra;
}

/// The same map as a MovingAI file: its row r at z = r, so the image's bottom row comes first.
std::string movingai_text(const std::vector<std::string>& rows) {
  std::string out =
      "type octile\nheight " + std::to_string(rows.size()) + "\nwidth " + std::to_string(rows[0].size()) + "\nmap\n";
  for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
    std::string line = *it;
    for (char& c : line) c = c == '.' ? '.' : '@';  // unknown is not free: a wall
    out += line + "\n";
  }
  return out;
}

void expect_same_world(const World& a, const World& b) {
  EXPECT_EQ(a.grid.x_n, b.grid.x_n);
  EXPECT_EQ(a.grid.z_n, b.grid.z_n);
  EXPECT_EQ(a.grid.x_low_m, b.grid.x_low_m);
  EXPECT_EQ(a.grid.z_high_m, b.grid.z_high_m);
  EXPECT_EQ(a.grid.wall, b.grid.wall);
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t k = 0; k < a.walls.size(); ++k) {
    EXPECT_EQ(a.walls[k].min_m, b.walls[k].min_m) << k;
    EXPECT_EQ(a.walls[k].max_m, b.walls[k].max_m) << k;
  }
}

TEST(RosMap, APgmMapIsTheSameWorldAsTheSameMapWrittenForMovingAi) {
  const auto dir = vehsim::test::scratch_dir("ros_map_same");
  vehsim::test::write_file(dir, "m.pgm", pgm_text(kRows));
  const World ros = vehsim::load_world_file(vehsim::test::write_file(dir, "m.yaml", yaml("m.pgm")), 1.0);
  const World movingai = vehsim::load_world_file(vehsim::test::write_file(dir, "m.map", movingai_text(kRows)), 1.0);
  expect_same_world(ros, movingai);
  EXPECT_EQ(ros.name, "m");
  EXPECT_TRUE(ros.grid.is_wall(2, 3));   // the unknown pixel: image row 2, three rows from the bottom
  EXPECT_FALSE(ros.grid.is_wall(1, 1));  // image row 4, column 1
}

TEST(RosMap, PngAndAsciiPgmImagesReadAsTheBinaryPgm) {
  const auto dir = vehsim::test::scratch_dir("ros_map_formats");
  vehsim::test::write_file(dir, "m.pgm", pgm_text(kRows));
  vehsim::test::write_file(dir, "ascii.pgm", pgm_text(kRows, false));
  vehsim::test::write_file(dir, "low.pgm", pgm_text(kRows, true, 100));  // maxval 100, scaled to 255
  write_png_rgb((dir / "m.png").string(), kRows);
  const World pgm = vehsim::load_world_file(vehsim::test::write_file(dir, "m.yaml", yaml("m.pgm")), 1.0);
  for (const char* image : {"ascii.pgm", "low.pgm", "m.png"})
    expect_same_world(
        vehsim::load_world_file(vehsim::test::write_file(dir, std::string(image) + ".yaml", yaml(image)), 1.0), pgm);
}

TEST(RosMap, PixelsReadByMapServersThresholdsNegateAndMode) {
  RosMapYaml map;
  map.occupied_thresh = 0.65, map.free_thresh = 0.196;
  EXPECT_TRUE(vehsim::ros_pixel_free(map, 254));   // p = 0.004
  EXPECT_TRUE(vehsim::ros_pixel_free(map, 206));   // p = 0.192
  EXPECT_FALSE(vehsim::ros_pixel_free(map, 205));  // p = 0.196: unknown, not free
  EXPECT_FALSE(vehsim::ros_pixel_free(map, 0));
  map.negate = true;  // black is free
  EXPECT_TRUE(vehsim::ros_pixel_free(map, 0));
  EXPECT_FALSE(vehsim::ros_pixel_free(map, 254));
  map.negate = false, map.mode = RosMapMode::kScale;  // partly occupied is not free either
  EXPECT_FALSE(vehsim::ros_pixel_free(map, 128));
  map.mode = RosMapMode::kRaw;  // the value is the occupancy
  EXPECT_TRUE(vehsim::ros_pixel_free(map, 0));
  EXPECT_FALSE(vehsim::ros_pixel_free(map, 1));
}

TEST(RosMap, TheOriginPlacesTheLowerLeftPixelAndACellSizeScalesItWithTheResolution) {
  const auto dir = vehsim::test::scratch_dir("ros_map_origin");
  vehsim::test::write_file(dir, "m.pgm", pgm_text(kRows));
  const std::string path =
      vehsim::test::write_file(dir, "m.yaml", yaml("m.pgm", "mode: trinary\n", 0.05, "[-0.2, -0.1, 0.0]"));
  const World small = vehsim::load_world_file(path, 1.0);
  EXPECT_NEAR(small.grid.x_low_m, -0.2, 1e-12);
  EXPECT_NEAR(small.grid.z_low_m, -0.1, 1e-12);
  EXPECT_NEAR(small.grid.x_high_m, -0.2 + 9 * 0.05, 1e-12);
  std::string tiny_text = yaml("m.pgm", "", 1.0, "[1.0, 0.0, 0.0]");
  tiny_text.replace(tiny_text.find("resolution: 1.000000"), 20, "resolution: 1e-300");
  const std::string tiny = vehsim::test::write_file(dir, "tiny.yaml", tiny_text);
  // --cell-size 1e9 over 1e-300: the origin scaled past any number.
  EXPECT_TRUE(vehsim::test::refused_saying(vehsim::test::refusal([&] { vehsim::load_world_file(tiny, 1.0, 1e9); }),
                                           {"origin"}));
  const World scaled = vehsim::load_world_file(path, 1.0, 8.0);  // --cell-size 8: 160 times larger
  EXPECT_NEAR(scaled.grid.x_low_m, -32, 1e-9);
  EXPECT_NEAR(scaled.grid.z_low_m, -16, 1e-9);
  EXPECT_NEAR(scaled.grid.z_high_m, -16 + 6 * 8, 1e-9);
  EXPECT_EQ(scaled.grid.wall, small.grid.wall);
}

/// The InputError that loading `yaml_text` (beside the good image m.pgm) throws.
std::string refusal(const std::string& name, const std::string& yaml_text) {
  const auto dir = vehsim::test::scratch_dir("ros_map_bad");
  vehsim::test::write_file(dir, "m.pgm", pgm_text(kRows));
  const std::string path = vehsim::test::write_file(dir, name, yaml_text);
  const auto e = vehsim::test::refusal([&] { vehsim::load_world_file(path, 1.0); });
  if (!e) {
    ADD_FAILURE() << name << " was taken";
    return "";
  }
  EXPECT_TRUE(vehsim::test::says(e->what(), {}));  // one line
  return e->what();
}

TEST(RosMap, BadYamlIsRefusedInOneLineNamingTheFileAndTheKey) {
  const std::string good = yaml("m.pgm");
  for (const char* key : {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    std::string text;
    for (std::size_t at = 0, next; at < good.size(); at = next + 1) {
      next = good.find('\n', at);
      const std::string line = good.substr(at, next - at);
      if (line.rfind(std::string(key) + ":", 0) != 0) text += line + "\n";
    }
    const std::string why = refusal("missing.yaml", text);
    EXPECT_NE(why.find("missing.yaml"), std::string::npos) << why;
    EXPECT_NE(why.find(key), std::string::npos) << why;
    EXPECT_NE(why.find("missing"), std::string::npos) << why;
  }
  const std::pair<std::string, std::string> bad[] = {
      {yaml("m.pgm", "colour: 3\n"), "colour"},
      {yaml("m.pgm", "mode: fancy\n"), "mode"},
      {yaml("m.pgm", "", 0.0), "resolution"},
      {yaml("m.pgm", "", 1.0, "[0, 0, 0.5]"), "origin[2]"},
      {yaml("m.pgm", "", 1.0, "[0, 0]"), "origin"},
      {yaml("m.pgm", "", 1.0, "[0, x, 0]"), "origin[1]"},
      {yaml("m.pgm") + "free_thresh: 0.1\n", "free_thresh"},
      {"image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 2\noccupied_thresh: 0.6\nfree_thresh: 0.2\n", "negate"},
      {"image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.1\nfree_thresh: 0.2\n",
       "free_thresh"},
      {"image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 1.5\nfree_thresh: 0.2\n",
       "occupied_thresh"},
      {"image: [m.pgm\n", "yaml"},
      {"- a list\n", "yaml"},
      {yaml("m.jpg"), "image"},
      {yaml("gone.pgm"), "image"},
  };
  for (const auto& [text, key] : bad) {
    const std::string why = refusal("bad.yaml", text);
    EXPECT_NE(why.find(key), std::string::npos) << key << ": " << why;
  }
}

TEST(RosMap, AnImageThatIsNotWhatItsNameSaysOrNotEightBitIsRefused) {
  const auto dir = vehsim::test::scratch_dir("ros_map_images");
  vehsim::test::write_file(dir, "m.pgm", pgm_text(kRows));
  vehsim::test::write_file(dir, "fake.png", pgm_text(kRows));  // a PGM named .png
  vehsim::test::write_file(dir, "fake.pgm", "not an image at all");
  vehsim::test::write_file(dir, "deep.pgm", pgm_text(kRows, true, 65535));
  vehsim::test::write_file(dir, "cut.pgm", pgm_text(kRows).substr(0, 30));
  for (const char* image : {"fake.png", "fake.pgm", "deep.pgm", "cut.pgm"}) {
    const std::string path = vehsim::test::write_file(dir, std::string(image) + ".yaml", yaml(image));
    EXPECT_TRUE(vehsim::test::refused_saying(vehsim::test::refusal([&] { vehsim::load_world_file(path, 1.0); }),
                                             {image, "image"}));
  }
}

TEST(RosMap, ARosMapIsRacedWithAStartAndAGoalAndRefusedWithoutThem) {
  const auto dir = vehsim::test::scratch_dir("ros_map_race");
  // A 40 x 30 room at 2 m a pixel, one wall across half of it.
  std::vector<std::string> rows(30, std::string(40, '.'));
  for (int c = 0; c < 40; ++c) rows[0][c] = rows[29][c] = '#';
  for (int r = 0; r < 30; ++r) rows[r][0] = rows[r][39] = '#';
  for (int r = 0; r < 18; ++r) rows[r][20] = '#';
  vehsim::test::write_file(dir, "room.pgm", pgm_text(rows));
  const std::string path = vehsim::test::write_file(dir, "room.yaml", yaml("room.pgm", "", 2.0, "[-40, -30, 0]"));
  const vehsim::test::CommandRun r = vehsim::test::run_command(vehsim::test::command_line(
      VEHSIM_BIN, "run --world " + path + " --start -30,-20 --goal 30,20 --goal-tolerance 4 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["finished"].get<bool>());
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_EQ(j["world"], "room");
  EXPECT_TRUE(j["lower_bound_s"].is_number());
  const vehsim::test::CommandRun no_goal =
      vehsim::test::run_command(vehsim::test::command_line(VEHSIM_BIN, "run --world " + path + " --start -30,-20"));
  EXPECT_EQ(no_goal.status, 2);
  EXPECT_NE(no_goal.err.find("a ROS map has no start or goal of its own"), std::string::npos) << no_goal.err;
}

}  // namespace
