// Heightfield worlds: the format and its errors, the ground between samples, walls and the start
// and goal on the ground, and Bullet's heightfield against the samples.
#include "test_util.hpp"
#include "vehsim/sim/physics_world.hpp"
#include "vehsim/worlds/ground.hpp"
#include "vehsim/worlds/race_checks.hpp"

#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <limits>
#include <random>

using namespace vehsim;

namespace {

/// A 4 x 4-cell course terrain over [0, 40] x [0, 60] with the given "heightfield" JSON.
std::string terrain_json(const std::string& heightfield) {
  return R"({"x_low": 0, "x_high": 40, "x_N": 4, "z_low": 0, "z_high": 60, "z_N": 4,
    "traversability": [[0,0,0,0],[0,1,0,0],[0,0,0,0],[0,0,0,0]],
    "start_pos": {"x": 5, "y": 0, "z": 5}, "goal_pos": {"x": 35, "y": 0, "z": 55})" +
         (heightfield.empty() ? std::string() : ", \"heightfield\": " + heightfield) + "}";
}

World load(const std::string& name, const std::string& heightfield) {
  const auto dir = test::scratch_dir("heightfield");
  return load_world(test::write_file(dir, name, terrain_json(heightfield)));
}

/// The error a bad heightfield gives, naming the file and the field.
std::string error_of(const std::string& heightfield) {
  const auto e = test::refusal([&] { load("bad.json", heightfield); });
  return e ? e->what() : "(accepted)";
}

/// Writes a PNG of `width` x `height` samples: grey at `depth` bits, or RGB when `rgb`.
std::string write_png(const std::string& name, int width, int height, int depth, bool rgb,
                      const std::vector<int>& samples) {
  const auto path = (test::scratch_dir("heightfield") / name).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, depth, rgb ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const int channels = rgb ? 3 : 1, bytes = depth / 8;
  std::vector<png_byte> row(static_cast<std::size_t>(width) * channels * bytes);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c)
      for (int ch = 0; ch < channels; ++ch) {
        const int v = samples[static_cast<std::size_t>(r) * width + c];
        png_byte* p = &row[(static_cast<std::size_t>(c) * channels + ch) * bytes];
        if (bytes == 2)
          p[0] = static_cast<png_byte>(v >> 8), p[1] = static_cast<png_byte>(v & 0xff);
        else
          p[0] = static_cast<png_byte>(v);
      }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
  return path;
}

}  // namespace

TEST(Heightfield, WithoutOneTheGroundIsFlatAsBefore) {
  const World w = load("flat.json", "");
  EXPECT_FALSE(w.has_heightfield);
  EXPECT_TRUE(w.ground.flat());
  EXPECT_DOUBLE_EQ(w.wall_spans.at(0).bottom_m, -7.5);
  EXPECT_DOUBLE_EQ(w.wall_spans.at(0).top_m, 7.5);
}

TEST(Heightfield, InlineSamplesSpanTheMapCornerToCorner) {
  // heights[i][j], i along x (0, 40), j along z (0, 60).
  const World w = load("inline.json", R"({"heights": [[0, 2], [4, 6]], "height_scale": 0.5})");
  EXPECT_EQ(w.ground.x_nodes, 2);
  EXPECT_DOUBLE_EQ(ground_height_m(w, {0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(ground_height_m(w, {0, 60}), 1.0);
  EXPECT_DOUBLE_EQ(ground_height_m(w, {40, 0}), 2.0);
  EXPECT_DOUBLE_EQ(ground_height_m(w, {40, 60}), 3.0);
  // A plane through the four samples: the triangles agree with it everywhere.
  EXPECT_NEAR(ground_height_m(w, {10, 45}), 2.0 * 10 / 40 + 1.0 * 45 / 60, 1e-12);
  // Start and goal stand on the ground.
  EXPECT_NEAR(w.start_m.y(), ground_height_m(w, {5, 5}), 1e-12);
  EXPECT_NEAR(w.goal_m.y(), ground_height_m(w, {35, 55}), 1e-12);
}

TEST(Heightfield, BetweenSamplesTheGroundIsBulletsTwoTriangles) {
  // One cell with a single raised corner (i, j) = (1, 1): on the triangle (0,0) (0,1) (1,0) the
  // ground stays at 0; past the diagonal u + v = 1 it rises toward that corner.
  const World w = load("corner.json", R"({"heights": [[0, 0], [0, 8]]})");
  EXPECT_DOUBLE_EQ(ground_height_m(w, {10, 15}), 0.0);        // u = 0.25, v = 0.25
  EXPECT_NEAR(ground_height_m(w, {30, 45}), 8 * 0.5, 1e-12);  // u = v = 0.75: 8 (u + v - 1)
}

TEST(Heightfield, TextGridRowsRunAlongZ) {
  // Row r is j (z), column c is i (x); commas, spaces and trailing separators all work.
  const auto dir = test::scratch_dir("heightfield");
  test::write_file(dir, "ground.txt", "0, 1, 2,\n\n3 4\t5 \n");
  const World w = load("text.json", R"({"file": "ground.txt", "height_scale": 2})");
  EXPECT_EQ(w.ground.x_nodes, 3);
  EXPECT_EQ(w.ground.z_nodes, 2);
  EXPECT_DOUBLE_EQ(ground_height_m(w, {40, 0}), 4.0);  // i = 2, j = 0: 2 * 2
  EXPECT_DOUBLE_EQ(ground_height_m(w, {0, 60}), 6.0);  // i = 0, j = 1: 3 * 2
}

TEST(Heightfield, PngGreyMapsOntoTheRange) {
  // 16-bit: 0 -> low, 65535 -> high. Column c is i (x), row r is j (z).
  write_png("g16.png", 2, 3, 16, false, {0, 65535, 0, 0, 32768, 0});
  const World w = load("png16.json", R"({"file": "g16.png", "height_range_m": [-2, 22]})");
  EXPECT_EQ(w.ground.x_nodes, 2);
  EXPECT_EQ(w.ground.z_nodes, 3);
  EXPECT_DOUBLE_EQ(ground_height_m(w, {0, 0}), -2.0);
  EXPECT_DOUBLE_EQ(ground_height_m(w, {40, 0}), 22.0);
  EXPECT_NEAR(ground_height_m(w, {0, 60}), -2 + 24 * 32768.0 / 65535, 1e-12);
  write_png("g8.png", 2, 2, 8, false, {0, 255, 51, 0});
  const World w8 = load("png8.json", R"({"file": "g8.png", "height_range_m": [0, 10]})");
  EXPECT_DOUBLE_EQ(ground_height_m(w8, {40, 0}), 10.0);
  EXPECT_DOUBLE_EQ(ground_height_m(w8, {0, 60}), 2.0);
}

TEST(Heightfield, BadHeightfieldsAreRefusedNamingTheField) {
  write_png("rgb.png", 2, 2, 8, true, {0, 1, 2, 3});
  const auto dir = test::scratch_dir("heightfield");
  test::write_file(dir, "ragged.txt", "0 1 2\n3 4\n");
  test::write_file(dir, "nan.txt", "0 1\nnan 4\n");
  test::write_file(dir, "one.txt", "0 1 2\n");
  // A 143-byte PNG whose header promises 8193 x 8193 samples (each side within the limit, their
  // product over it): refused before any row is allocated (it once took 134 MB and 1.3 s).
  std::filesystem::copy_file(std::string(VEHSIM_TEST_WORLDS) +
                                 "/../../tests/fuzz/regressions/heightfield_png/"
                                 "oversized_header.png",
                             dir / "oversized.png", std::filesystem::copy_options::overwrite_existing);
  const struct {
    const char* spec;
    const char* says;
  } cases[] = {
      {R"({"file": "missing.png", "height_range_m": [0, 1]})", "missing.png: field 'heightfield.file': cannot open"},
      {R"({"file": "ragged.txt"})", "ragged.txt: field 'line 2': has 2 values, the first row has 3"},
      {R"({"file": "nan.txt"})", "nan.txt: field 'line 2': 'nan' is not a finite number"},
      {R"({"file": "one.txt"})", "field 'heightfield.file': needs at least 2 samples per side"},
      {R"({"heights": [[1], [2]]})", "field 'heightfield.heights': needs at least 2 samples per side"},
      {R"({"heights": [[1, 2], [3]]})", "field 'heightfield.heights[1]': has 1 values"},
      {R"({"heights": [[1, 2], [3, "x"]]})", "field 'heightfield.heights[1][1]': expected a number"},
      {R"({"file": "rgb.png", "height_range_m": [0, 1]})", "field 'heightfield.file': the PNG is not greyscale"},
      {R"({"file": "oversized.png", "height_range_m": [0, 1]})",
       "field 'heightfield.file': 8193 x 8193 samples is more than the 8193 per side and 16777216 in all"},
      {R"({"file": "rgb.png", "height_range_m": [5, 5]})",
       "field 'heightfield.height_range_m': expected finite low < high"},
      {R"({"file": "rgb.png"})", "field 'heightfield.height_range_m': missing"},
      {R"({"heights": [[0, 0], [0, 0]], "scale": 2})", "field 'heightfield.scale': unknown key"},
      {R"({"heights": [[0, 0], [0, 0]], "file": "x.txt"})", "field 'heightfield': give exactly one"},
      {R"({"heights": [[0, 0], [0, 0]], "height_scale": -1})", "field 'heightfield.height_scale': expected a positive"},
      {R"([1, 2])", "field 'heightfield': expected an object"},
      {R"({"heights": [[0, 0], [0, 0]], "smoothing_m": -1})", "field 'heightfield.smoothing_m': expected a number"},
      {R"({"heights": [[0, 0], [0, 0]], "smoothing_m": "2"})", "field 'heightfield.smoothing_m': expected a number"},
      {R"({"heights": [[0, 0], [0, 0]], "smoothing_m": 1000})", "field 'heightfield.smoothing_m': expected a number"},
  };
  for (const auto& c : cases)
    EXPECT_NE(error_of(c.spec).find(c.says), std::string::npos) << c.spec << " -> " << error_of(c.spec);
}

TEST(Heightfield, SmoothingFlattensASpikeAndKeepsARamp) {
  // 9 x 9 samples 5 m apart along x (40 m) and 7.5 m along z (60 m): a 10 m spike at the centre,
  // then a ramp rising 1 m per sample along x.
  std::string spike = "[", ramp = "[";
  for (int i = 0; i < 9; ++i) {
    spike += std::string(i ? "," : "") + "[";
    ramp += std::string(i ? "," : "") + "[";
    for (int j = 0; j < 9; ++j) {
      spike += std::string(j ? "," : "") + (i == 4 && j == 4 ? "10" : "0");
      ramp += std::string(j ? "," : "") + std::to_string(i);
    }
    spike += "]";
    ramp += "]";
  }
  spike += "]";
  ramp += "]";
  const World sharp = load("spike.json", R"({"heights": )" + spike + "}");
  const World soft = load("spike_s.json", R"({"heights": )" + spike + R"(, "smoothing_m": 5})");
  EXPECT_EQ(sharp.ground.max_height_m(), 10.0);
  EXPECT_LT(soft.ground.max_height_m(), 3.0);
  EXPECT_GT(soft.ground.max_height_m(), 0.5);
  double total = 0;
  for (double h : soft.ground.height_m) total += h;
  EXPECT_NEAR(total, 10.0, 0.5);  // the kernel keeps the volume, but for what leaves at the edges
  const World ramp_s = load("ramp_s.json", R"({"heights": )" + ramp + R"(, "smoothing_m": 5})");
  EXPECT_NEAR(ground_height_m(ramp_s, {20, 30}), 4.0, 1e-9);  // a plane is its own average inside
}

TEST(Heightfield, WallsStandOnTheGround) {
  // Ground rising 0 -> 12 m along x; the wall cell (1, 1) covers x 10..20.
  const World w = load("walls.json", R"({"heights": [[0, 0], [12, 12]]})");
  ASSERT_EQ(w.walls.size(), 1u);
  EXPECT_NEAR(w.wall_spans[0].bottom_m, 3.0 - 1.0, 1e-9);  // lowest ground under it, less the footing
  EXPECT_NEAR(w.wall_spans[0].top_m, 6.0 + 15.0, 1e-9);    // 15 m above the highest
}

TEST(Heightfield, GroundDistanceIsTheNearestPointOfTheTriangles) {
  // A sawtooth ground; the distance from points above it against a dense sampling of the surface.
  const World w = load("saw.json", R"({"heights": [[0, 6, 0, 6], [6, 0, 6, 0], [0, 6, 0, 6], [6, 0, 6, 0]]})");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(5, 35), z(5, 55), up(0.5, 8);
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector3d p(x(rng), 0, z(rng));
    const Eigen::Vector3d q(p.x(), ground_height_m(w, {p.x(), p.z()}) + up(rng), p.z());
    double brute = std::numeric_limits<double>::infinity();
    for (double gx = q.x() - 9; gx <= q.x() + 9; gx += 0.1)
      for (double gz = q.z() - 9; gz <= q.z() + 9; gz += 0.1)
        brute = std::min(brute, (q - Eigen::Vector3d(gx, ground_height_m(w, {gx, gz}), gz)).norm());
    const double d = ground_distance_m(w, q, 20);
    EXPECT_LE(d, brute + 1e-9) << q.transpose();
    EXPECT_GT(d, brute - 0.1) << q.transpose();  // the sampling's resolution
    EXPECT_LE(d, q.y() - ground_height_m(w, {q.x(), q.z()}) + 1e-12);
  }
}

TEST(Heightfield, HighestGroundInADiscBoundsEveryPointOfIt) {
  const World w = load("saw.json", R"({"heights": [[0, 6, 0, 6], [6, 0, 6, 0], [0, 9, 0, 6], [6, 0, 6, 0]]})");
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> x(0, 40), z(0, 60), ang(0, 2 * M_PI), rad(0, 1);
  for (int k = 0; k < 200; ++k) {
    const GroundPoint c(x(rng), z(rng));
    const double r = 3.2, bound = max_ground_in_disc_m(w, c, r);
    for (int s = 0; s < 50; ++s) {
      const double a = ang(rng), l = r * std::sqrt(rad(rng));
      EXPECT_LE(ground_height_m(w, c + l * GroundPoint(std::cos(a), std::sin(a))), bound + 1e-12);
    }
  }
}

TEST(Heightfield, GroundNormalIsThatOfTheTriangleUnderThePoint) {
  // A plane rising 12 m over the 40 m along x: normal (-12, 40, 0) normalised, everywhere.
  const World w = load("ramp.json", R"({"heights": [[0, 0, 0], [6, 6, 6], [12, 12, 12]]})");
  const Eigen::Vector3d expected = Eigen::Vector3d(-12, 40, 0).normalized();
  for (const GroundPoint& p : {GroundPoint(3, 4), GroundPoint(33, 50), GroundPoint(19.9, 29.9)})
    EXPECT_LT((ground_normal(w, p) - expected).norm(), 1e-12) << p.transpose();
  EXPECT_EQ(ground_normal(load("flat.json", ""), {3, 4}), Eigen::Vector3d::UnitY());
}

TEST(Heightfield, BulletsGroundIsTheSampledGround) {
  // The shipped real heightmap: 512 x 512 samples 0.5 m apart, 0-24 m. A ray straight down at 200
  // random points meets Bullet's heightfield at ground_height_m within 2 cm.
  const World w = load_world(std::string(VEHSIM_TEST_WORLDS) + "/../heightfield/wm_hills.json");
  ASSERT_TRUE(w.has_heightfield);
  EXPECT_GT(w.ground.max_height_m() - w.ground.min_height_m(), 10.0);
  PhysicsWorld physics(w);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(w.grid.x_low_m + 0.01, w.grid.x_high_m - 0.01);
  std::uniform_real_distribution<double> z(w.grid.z_low_m + 0.01, w.grid.z_high_m - 0.01);
  int hits = 0;
  for (int k = 0; k < 200; ++k) {
    const GroundPoint p(x(rng), z(rng));
    bool inside_wall = false;
    for (const Box2& b : w.walls)
      inside_wall =
          inside_wall || (p.x() >= b.min_m.x() && p.x() <= b.max_m.x() && p.y() >= b.min_m.y() && p.y() <= b.max_m.y());
    if (inside_wall) continue;  // the ray would stop on the wall's top
    const btVector3 from(p.x(), 100, p.y()), to(p.x(), -100, p.y());
    btCollisionWorld::ClosestRayResultCallback ray(from, to);
    physics.dynamics().rayTest(from, to, ray);
    ASSERT_TRUE(ray.hasHit()) << p.transpose();
    EXPECT_NEAR(ray.m_hitPointWorld.y(), ground_height_m(w, p), 0.02) << p.transpose();
    ++hits;
  }
  EXPECT_GT(hits, 150);
  EXPECT_NEAR(w.start_m.y(), ground_height_m(w, w.start_ground()), 1e-12);
}
