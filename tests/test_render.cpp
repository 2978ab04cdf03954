// Snapshots decoded and probed where the scene puts things.
#include "test_util.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/render/chart.hpp"
#include "vehsim/render/race_snapshot.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace vehsim;

namespace {

struct Probe {
  const Image& img;
  const TopViewProjection& proj;
  const std::uint8_t* at(const GroundPoint& p) const {
    double c, r;
    proj.to_pixel(p, &c, &r);
    return img.pixel(static_cast<int>(std::lround(c)), static_cast<int>(std::lround(r)));
  }
};

bool near(const std::uint8_t* px, double r, double g, double b, int tol = 40) {
  return std::abs(px[0] - r * 255) <= tol && std::abs(px[1] - g * 255) <= tol && std::abs(px[2] - b * 255) <= tol;
}

int count_magenta(const Image& img) {
  int n = 0;
  for (int row = 0; row < img.height; ++row)
    for (int col = 0; col < img.width; ++col) {
      const std::uint8_t* p = img.pixel(col, row);
      n += p[0] > 200 && p[1] < 60 && p[2] > 180;
    }
  return n;
}

SnapshotScene scene_for(const World& w, const RaceResult& r) { return race_scene(w, r); }

}  // namespace

class RenderTerrainA : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new World(load_world(test::world_path("A")));
    result_ = new RaceResult(run_race(*world_, *make_drone_racer(), RaceOptions{}));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete world_;
  }
  static World* world_;
  static RaceResult* result_;
};
World* RenderTerrainA::world_ = nullptr;
RaceResult* RenderTerrainA::result_ = nullptr;

TEST_F(RenderTerrainA, TopViewShowsWhatIsWhere) {
  SnapshotOptions opt;
  opt.width = 800;
  opt.height = 600;
  const Image img = render_snapshot(scene_for(*world_, *result_), opt);
  ASSERT_EQ(img.width, 800);
  ASSERT_EQ(img.height, 600);
  const TopViewProjection proj = top_view_projection(*world_, 800, 600);
  const Probe probe{img, proj};
  EXPECT_TRUE(near(probe.at(world_->start_ground()), 0.10, 0.70, 0.20)) << "start marker";
  EXPECT_TRUE(near(probe.at(world_->goal_ground()), 0.85, 0.10, 0.10)) << "goal marker";
  // Centre of wall cell (0, 10) on the border, and of free cell (10, 1).
  EXPECT_TRUE(near(probe.at(world_->grid.cell_centre(0, 10)), 0.30, 0.31, 0.35)) << "wall";
  const std::uint8_t* ground = probe.at(world_->grid.cell_centre(10, 1) + GroundPoint(2.5, 2.5));
  EXPECT_TRUE(near(ground, 0.80, 0.86, 0.72, 30))
      << "ground " << int(ground[0]) << "," << int(ground[1]) << "," << int(ground[2]);
  // A trajectory sample in the middle of the run wears its speed colour.
  const StepRecord& mid = result_->steps[result_->steps.size() / 2];
  double rgb[3];
  double vmax = 1;
  for (const StepRecord& s : result_->steps) vmax = std::max(vmax, std::hypot(s.v_mps.x(), s.v_mps.z()));
  speed_colour(std::hypot(mid.v_mps.x(), mid.v_mps.z()), std::ceil(vmax), rgb);
  EXPECT_TRUE(near(probe.at({mid.p_m.x(), mid.p_m.z()}), rgb[0], rgb[1], rgb[2], 60)) << "trajectory";
  // No collisions, no collision marks.
  EXPECT_EQ(result_->collisions, 0);
  EXPECT_EQ(count_magenta(img), 0);
}

TEST_F(RenderTerrainA, CollisionsAreMarked) {
  SnapshotScene s = scene_for(*world_, *result_);
  s.collisions_m.push_back(world_->grid.cell_centre(10, 1));
  SnapshotOptions opt;
  opt.width = 800;
  opt.height = 600;
  EXPECT_GT(count_magenta(render_snapshot(s, opt)), 50);
}

TEST_F(RenderTerrainA, StableAcrossRunsAndThroughPng) {
  SnapshotOptions opt;
  opt.width = 640;
  opt.height = 480;
  const Image a = render_snapshot(scene_for(*world_, *result_), opt);
  const Image b = render_snapshot(scene_for(*world_, *result_), opt);
  EXPECT_EQ(a.rgb, b.rgb);
  const auto dir = test::scratch_dir("render");
  const std::string path = (dir / "a.png").string();
  write_png(a, path);
  const Image c = read_png(path);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_EQ(c.rgb, a.rgb);
}

TEST_F(RenderTerrainA, ObliqueViewRendersTheScene) {
  SnapshotOptions opt;
  opt.width = 640;
  opt.height = 480;
  opt.view = SnapshotView::kOblique;
  const Image img = render_snapshot(scene_for(*world_, *result_), opt);
  // Walls and ground both visible: many wall-grey and many ground-green pixels.
  int wall = 0, ground = 0;
  for (int row = 0; row < img.height; ++row)
    for (int col = 0; col < img.width; ++col) {
      const std::uint8_t* p = img.pixel(col, row);
      wall += near(p, 0.30, 0.31, 0.35, 25);
      ground += near(p, 0.80, 0.86, 0.72, 25);
    }
  EXPECT_GT(wall, 10000);
  EXPECT_GT(ground, 10000);
}

TEST(Chart, QuartilesInterpolateBetweenOrderStatistics) {
  const Quartiles q = quartiles({4, 1, 3, 2});  // numpy.percentile(.., [25, 50, 75]): 1.75, 2.5, 3.25
  EXPECT_DOUBLE_EQ(q.q1, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 2.5);
  EXPECT_DOUBLE_EQ(q.q3, 3.25);
  EXPECT_EQ(quartiles({7}).q1, 7);
  EXPECT_TRUE(std::isnan(quartiles({}).median));
  EXPECT_TRUE(std::isnan(quartiles({NAN}).median));
}

TEST(Chart, BoxesSitAtTheirValuesOneRowEachWithTheSeriesColour) {
  Chart c;
  c.title = "T";
  c.axis = "S";
  c.series = {"A", "B"};
  c.rows = {{"ONE", 0, {10, 20, 30, 40, 50}}, {"ONE", 1, {60, 70, 80}}, {"TWO", 0, {}}};
  const Image img = render_box_chart(c);
  c.rows.push_back({"THREE", 1, {5}});
  EXPECT_GT(render_box_chart(c).height, img.height) << "a row more, a taller chart";
  // Along the middle of row 0, the series-0 colour spans the box (20 to 40) and not beyond the
  // whiskers; row 1 has series 1's colour.
  auto colour_run = [&](int row_y, const std::uint8_t* rgb) {
    int first = -1, last = -1;
    for (int x = 0; x < img.width; ++x)
      if (std::equal(rgb, rgb + 3, img.pixel(x, row_y))) {
        if (first < 0) first = x;
        last = x;
      }
    return std::pair{first, last};
  };
  const std::uint8_t blue[3] = {31, 119, 180}, red[3] = {214, 39, 40};
  int row0 = -1;  // the first line of blue below the legend's blue square (its 14 rows)
  for (int y = 0, legend_rows = 0; y < img.height && row0 < 0; ++y)
    if (colour_run(y, blue).first >= 0 && ++legend_rows > 20) row0 = y;
  ASSERT_GT(row0, 0);
  const auto [b0, b1] = colour_run(row0, blue);
  const auto [r0, r1] = colour_run(row0 + 24, red);
  ASSERT_GT(b0, 0);
  ASSERT_GT(r0, 0);
  // Box 20-40 and box 65-75 on one axis 0-80: their widths are in the ratio 2:1, the red one right of the blue.
  EXPECT_NEAR(static_cast<double>(b1 - b0) / (r1 - r0), 2.0, 0.15);
  EXPECT_GT(r0, b1);
  EXPECT_THROW(render_box_chart(Chart{}), std::invalid_argument);
  c.rows.assign(kMaxChartRows + 1, ChartRow{"X", 0, {1}});
  EXPECT_THROW(render_bar_chart(c), std::invalid_argument);
}

TEST(Render, RejectsBadSizes) {
  const World w = load_world(test::world_path("C"));
  SnapshotScene s;
  s.world = &w;
  SnapshotOptions opt;
  opt.width = 10;
  EXPECT_THROW(render_snapshot(s, opt), std::invalid_argument);
  EXPECT_THROW(read_png("/nonexistent.png"), std::runtime_error);
}

TEST(Render, ContourLinesFollowTheHeightfield) {
  // A ramp rising 20 m along x over 80 m: 1 m contours (20 levels fit under 25), so a row across
  // the ramp crosses the 19 inner levels, one dark line every 4 m; a flat world has none.
  const std::string ramp =
      R"({"x_low": 0, "x_high": 80, "x_N": 2, "z_low": 0, "z_high": 40, "z_N": 2,
          "traversability": [[0, 0], [0, 0]], "start_pos": {"x": 5, "y": 0, "z": 5},
          "goal_pos": {"x": 75, "y": 0, "z": 35}, "heightfield": {"heights": [[0, 0], [20, 20]]}})";
  const auto dir = test::scratch_dir("render_contours");
  const World hills = load_world(test::write_file(dir, "ramp.json", ramp));
  World flat = hills;
  std::fill(flat.ground.height_m.begin(), flat.ground.height_m.end(), 0.0);
  SnapshotOptions opt;
  opt.width = 800;
  opt.height = 600;
  auto dark_runs = [&](const World& w) {
    SnapshotScene s;
    s.world = &w;
    const Image img = render_snapshot(s, opt);
    const TopViewProjection proj = top_view_projection(w, opt.width, opt.height);
    double c0, c1, row;
    proj.to_pixel({1, 20}, &c0, &row);
    proj.to_pixel({79, 20}, &c1, &row);
    int runs = 0;
    bool in_line = false;
    for (int c = static_cast<int>(c0); c <= static_cast<int>(c1); ++c) {
      const std::uint8_t* p = img.pixel(c, static_cast<int>(row) + 3);  // clear of the 10 m grid at z = 20
      const bool dark = p[0] + p[1] + p[2] < 3 * 175;
      runs += dark && !in_line;
      in_line = dark;
    }
    return runs;
  };
  EXPECT_EQ(dark_runs(hills), 19);
  EXPECT_EQ(dark_runs(flat), 0);
}

TEST(Render, ObliqueViewFliesTheDroneAtItsAltitudeOverAHeightfield) {
  // A drone track at 30 m above a ramp sits higher in the picture than the same track at the
  // ground, and casts a shadow with drop lines onto the ground.
  const std::string ramp =
      R"({"x_low": 0, "x_high": 80, "x_N": 2, "z_low": 0, "z_high": 40, "z_N": 2,
          "traversability": [[0, 0], [0, 0]], "start_pos": {"x": 5, "y": 0, "z": 5},
          "goal_pos": {"x": 75, "y": 0, "z": 35}, "heightfield": {"heights": [[0, 0], [5, 5]]}})";
  const World w = load_world(test::write_file(test::scratch_dir("render_flight"), "ramp.json", ramp));
  SnapshotOptions opt;
  opt.width = 800;
  opt.height = 600;
  opt.view = SnapshotView::kOblique;
  struct Found {
    double mean_row = 0;
    int red = 0, shadow = 0;
  };
  auto render_at = [&](double y_above_ground_m) {
    SnapshotScene s;
    s.world = &w;
    for (int k = 0; k <= 60; ++k) {
      const GroundPoint p(10 + k, 20);
      s.driven.push_back({0.1 * k, p, 15.0, 0.0, ground_height_m(w, p) + y_above_ground_m});
    }
    const Image img = render_snapshot(s, opt);
    Found f;
    for (int row = 0; row < img.height; ++row)
      for (int col = 0; col < img.width; ++col) {
        const std::uint8_t* px = img.pixel(col, row);
        if (near(px, 0.90, 0.10, 0.05, 30)) f.mean_row += row, ++f.red;
        if (near(px, 0.35, 0.38, 0.33, 12)) ++f.shadow;
      }
    f.mean_row /= std::max(1, f.red);
    return f;
  };
  const Found high = render_at(30), low = render_at(3);
  ASSERT_GT(high.red, 100);
  ASSERT_GT(low.red, 100);
  EXPECT_LT(high.mean_row, low.mean_row - 40);
  EXPECT_GT(high.shadow, 200);
}
