#include "test_util.hpp"
#include "vehsim/worlds/race_checks.hpp"
#include "vehsim/worlds/world.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace vehsim;
using nlohmann::json;

namespace {

json terrain_json(const std::string& letter) { return json::parse(test::read_file(test::world_path(letter))); }

/// Parses `doc` as a terrain and returns the error message (empty if it loaded).
std::string load_error(const std::string& text) {
  const auto dir = test::scratch_dir("worlds");
  const std::string path = test::write_file(dir, "bad.json", text);
  const auto e = test::refusal([&] { load_world(path); });
  return e ? e->what() : "";
}

}  // namespace

TEST(CourseTerrain, IndexingMatchesCourseFormulas) {
  for (const char* letter : {"A", "B", "C", "D", "E"}) {
    const json doc = terrain_json(letter);
    const World w = load_world(test::world_path(letter));
    const TerrainGrid& g = w.grid;
    ASSERT_EQ(g.x_n, doc["x_N"].get<int>());
    ASSERT_EQ(g.z_n, doc["z_N"].get<int>());
    const double x_low = doc["x_low"], x_high = doc["x_high"], z_low = doc["z_low"], z_high = doc["z_high"];
    const double dx = (x_high - x_low) / g.x_n, dz = (z_high - z_low) / g.z_n;
    for (int i = 0; i < g.x_n; ++i)
      for (int j = 0; j < g.z_n; ++j) {
        EXPECT_EQ(g.is_wall(i, j), doc["traversability"][i][j].get<double>() > 0.5);
        const GroundPoint c = g.cell_centre(i, j);
        EXPECT_DOUBLE_EQ(c.x(), x_low + dx / 2 + dx * i);
        EXPECT_DOUBLE_EQ(c.y(), z_low + dz / 2 + dz * j);
        EXPECT_EQ(g.index_x(c.x()), i);
        EXPECT_EQ(g.index_z(c.y()), j);
      }
    // Clamping at and beyond the edges.
    EXPECT_EQ(g.index_x(x_high), g.x_n - 1);
    EXPECT_EQ(g.index_x(x_low - 100), 0);
    EXPECT_EQ(w.start_m.x(), doc["start_pos"]["x"].get<double>());
    EXPECT_EQ(w.goal_m.z(), doc["goal_pos"]["z"].get<double>());
  }
}

TEST(CourseTerrain, MergedWallsCoverExactlyTheWallCells) {
  for (const char* letter : {"A", "B", "C", "D", "E"}) {
    const World w = load_world(test::world_path(letter));
    const TerrainGrid& g = w.grid;
    int wall_cells = 0;
    for (int i = 0; i < g.x_n; ++i)
      for (int j = 0; j < g.z_n; ++j) {
        const GroundPoint c = g.cell_centre(i, j);
        int covering = 0;
        for (const Box2& b : w.walls)
          covering += c.x() > b.min_m.x() && c.x() < b.max_m.x() && c.y() > b.min_m.y() && c.y() < b.max_m.y();
        EXPECT_EQ(covering, g.is_wall(i, j) ? 1 : 0) << letter << " cell " << i << "," << j;
        wall_cells += g.is_wall(i, j);
      }
    EXPECT_LT(w.walls.size(), static_cast<std::size_t>(wall_cells));  // merging did merge
  }
}

TEST(CourseTerrain, NonSquareCells) {
  const World w = load_world(test::world_path("B"));
  EXPECT_NEAR(w.grid.dx_m(), 200.0 / 45, 1e-12);
  EXPECT_NEAR(w.grid.dz_m(), 200.0 / 7, 1e-12);
}

TEST(CourseTerrain, CorpusTerrainsLoadOrFailCleanly) {
  // Third-party course-format files, some not strict JSON: each loads or gives an InputError.
  const std::filesystem::path dir = std::filesystem::path(VEHSIM_TEST_CORPUS) / "dd2438";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no corpus at " << dir;
  int loaded = 0, rejected = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    try {
      load_course_terrain(e.path().string());
      ++loaded;
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(e.path().filename().string()), std::string::npos);
      ++rejected;
    }
  }
  EXPECT_GE(loaded, 25);
  EXPECT_GE(rejected, 1);  // the trailing-comma files
}

TEST(BadInput, EachDefectNamesItsField) {
  const json good = terrain_json("A");
  struct Case {
    std::string field;
    std::function<void(json&)> spoil;
  };
  const std::vector<Case> cases = {
      {"x_low", [](json& d) { d.erase("x_low"); }},
      {"z_N", [](json& d) { d["z_N"] = "twenty"; }},
      {"x_N", [](json& d) { d["x_N"] = 0; }},
      {"traversability", [](json& d) { d["traversability"].erase(0); }},
      {"traversability[3]", [](json& d) { d["traversability"][3].erase(0); }},
      {"traversability[2][5]", [](json& d) { d["traversability"][2][5] = "x"; }},
      {"traversability", [](json& d) { d["traversability"] = json::array(); }},
      {"x_high", [](json& d) { d["x_high"] = d["x_low"]; }},
      {"z_high", [](json& d) { d["z_high"] = -1000; }},
      {"start_pos", [](json& d) { d["start_pos"]["x"] = 9999; }},
      {"goal_pos", [](json& d) { d["goal_pos"]["z"] = -5; }},
      {"start_pos.y", [](json& d) { d["start_pos"].erase("y"); }},
  };
  for (const Case& c : cases) {
    json doc = good;
    c.spoil(doc);
    const std::string err = load_error(doc.dump());
    EXPECT_NE(err.find("field '" + c.field + "'"), std::string::npos) << c.field << ": " << err;
    EXPECT_NE(err.find("bad.json"), std::string::npos) << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  }
}

TEST(BadInput, NonFiniteAndBrokenJson) {
  std::string text = terrain_json("C").dump();
  const std::string big = text;
  // 1e999 overflows a double: refused while parsing, with the offending literal named.
  const std::string inf_text =
      big.substr(0, big.find("\"x_low\":") + 8) + "1e999" + big.substr(big.find(',', big.find("\"x_low\":")));
  EXPECT_NE(load_error(inf_text).find("field '(document)'"), std::string::npos) << load_error(inf_text);
  EXPECT_NE(load_error(inf_text).find("1e999"), std::string::npos) << load_error(inf_text);
  EXPECT_NE(load_error("{\"x_low\": 1,").find("not valid JSON"), std::string::npos);
  EXPECT_NE(load_error("[]").find("expected a JSON object"), std::string::npos);
  EXPECT_NE(load_error("").find("not valid JSON"), std::string::npos);
}

TEST(BadInput, MissingFile) {
  EXPECT_TRUE(test::refused_saying(test::refusal([] { load_world("/nonexistent/terrain.json"); }),
                                   {"/nonexistent/terrain.json"}));
}

TEST(BadInput, StartInWallAndUnreachableGoal) {
  const auto dir = test::scratch_dir("race_input");
  json doc = terrain_json("A");
  // Start at the centre of border wall cell (0, 10).
  doc["start_pos"] = {{"x", 55.0}, {"y", 0.0}, {"z", 155.0}};
  World w = load_world(test::write_file(dir, "in_wall.json", doc.dump()));
  EXPECT_TRUE(test::refused_saying(test::refusal([&] { check_race_input(w, 2.7, 3.0, "drone"); }),
                                   {"field 'start_pos'", "inside wall cell (0, 10)"}));
  // Start touching a wall: free cell, but the 2.7 m disc overlaps the border.
  doc = terrain_json("A");
  doc["start_pos"] = {{"x", 61.0}, {"y", 0.0}, {"z", 155.0}};
  w = load_world(test::write_file(dir, "near_wall.json", doc.dump()));
  EXPECT_THROW(check_race_input(w, 2.7, 3.0, "drone"), InputError);
  // Goal sealed off: wall ring around the goal cell of terrain A (goal cell i=4, j=14).
  doc = terrain_json("A");
  for (int i = 3; i <= 5; ++i)
    for (int j = 13; j <= 15; ++j)
      if (i != 4 || j != 14) doc["traversability"][i][j] = 1;
  w = load_world(test::write_file(dir, "sealed.json", doc.dump()));
  EXPECT_TRUE(test::refused_saying(test::refusal([&] { check_race_input(w, 2.7, 3.0, "drone"); }),
                                   {"field 'goal_pos'", "no collision-free way"}));
}

TEST(MovingAi, ColumnsAreXRowsAreZ) {
  const auto dir = test::scratch_dir("movingai");
  // 4 wide, 3 high; '@' at column 3, row 1; 'T' at column 0, row 2. CRLF line ends.
  const std::string path =
      test::write_file(dir, "tiny.map", "type octile\r\nheight 3\r\nwidth 4\r\nmap\r\n....\r\n...@\r\nT..G\r\n");
  const World w = load_movingai_map(path, 2.5);
  EXPECT_EQ(w.grid.x_n, 4);
  EXPECT_EQ(w.grid.z_n, 3);
  EXPECT_DOUBLE_EQ(w.grid.x_high_m, 10.0);
  EXPECT_DOUBLE_EQ(w.grid.z_high_m, 7.5);
  EXPECT_TRUE(w.grid.is_wall(3, 1));
  EXPECT_TRUE(w.grid.is_wall(0, 2));
  EXPECT_FALSE(w.grid.is_wall(3, 2));
  int walls = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) walls += w.grid.is_wall(i, j);
  EXPECT_EQ(walls, 2);
  // Cell (3, 1) covers [7.5, 10] x [2.5, 5].
  ASSERT_EQ(w.walls.size(), 2u);
  bool found = false;
  for (const Box2& b : w.walls) found |= b.min_m == GroundPoint(7.5, 2.5) && b.max_m == GroundPoint(10, 5);
  EXPECT_TRUE(found);
}

TEST(MovingAi, ScenarioFilesAreReadStrictlyNamingTheLine) {
  const auto qs = parse_movingai_scenarios("version 1\n3\tm.map\t10\t8\t1\t2\t9\t7\t12.5\n\n", "s.scen");
  ASSERT_EQ(qs.size(), 1u);
  EXPECT_EQ(qs[0].line, 2u);
  EXPECT_EQ(qs[0].bucket, 3);
  EXPECT_EQ(qs[0].map, "m.map");
  EXPECT_EQ(qs[0].start_m(2.0), GroundPoint(3, 5));
  EXPECT_EQ(qs[0].goal_m(2.0), GroundPoint(19, 15));
  EXPECT_EQ(qs[0].optimal_length_cells, 12.5);
  const std::pair<std::string, std::string> bad[] = {
      {"version 2\n", "line 1"},
      {"version 1\n0 m.map 10 8 1 2 9 7\n", "line 2"},      // eight columns
      {"version 1\n0 m.map 10 8 1 2 9 7 5 6\n", "line 2"},  // ten
      {"version 1\n0 m.map 10 8 1 2 9 7 5\n0 m.map 10 8 -1 2 9 7 5\n", "line 3"},
      {"version 1\n0 m.map 10 8 10 2 9 7 5\n", "line 2"},  // start off the map
      {"version 1\n0 m.map 10 8 1 2 9 7 nan\n", "line 2"},
  };
  for (const auto& [text, field] : bad) {
    try {
      parse_movingai_scenarios(text, "s.scen");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << text << " -> " << e.what();
    }
  }
}

TEST(MovingAi, BadMaps) {
  const auto dir = test::scratch_dir("movingai_bad");
  auto err = [&](const std::string& text) {
    try {
      load_movingai_map(test::write_file(dir, "bad.map", text), 1.0);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("type octile\nheight 2\nwidth 3\nmap\n...\n..\n").find("field 'map row 1'"), std::string::npos);
  EXPECT_NE(err("type octile\nheight 3\nwidth 3\nmap\n...\n...\n").find("field 'map'"), std::string::npos);
  EXPECT_NE(err("type octile\nwidth 3\nmap\n...\n").find("field 'height'"), std::string::npos);
  EXPECT_NE(err("type octile\nheight 1\nwidth 3\nmap\n.x.\n").find("unknown cell character 'x'"), std::string::npos);
  EXPECT_NE(err("type octile\nheight -2\nwidth 3\nmap\n").find("field 'height'"), std::string::npos);
}

TEST(MovingAi, CorpusMapsLoad) {
  const std::filesystem::path dir = std::filesystem::path(VEHSIM_TEST_CORPUS) / "movingai";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no corpus at " << dir;
  int maps = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".map") continue;
    const World w = load_movingai_map(e.path().string(), 1.0);
    EXPECT_GT(w.walls.size(), 0u);
    ++maps;
  }
  EXPECT_EQ(maps, 8);
}
