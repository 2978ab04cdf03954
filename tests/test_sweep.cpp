// Sweep specs: their grid in its fixed order, shards that split it, and refusals naming the field.
#include "test_util.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/sweeps/sweep.hpp"

#include <gtest/gtest.h>

#include <set>

namespace vehsim {
namespace {

/// A spec in a scratch directory beside copies of terrain C: maps/a.json, maps/b.json, more/c.json.
std::string spec_file(const std::string& name, const std::string& body) {
  const auto dir = test::scratch_dir("sweep_" + name);
  const std::string terrain = test::read_file(test::world_path("C"));
  for (const char* sub : {"maps", "more"}) std::filesystem::create_directories(dir / sub);
  test::write_file(dir / "maps", "a.json", terrain);
  test::write_file(dir / "maps", "b.json", terrain);
  test::write_file(dir / "more", "c.json", terrain);
  // A 6 x 4 open map and six queries on it in buckets 0, 1, 1, 2, 2, 3 (file lines 2 to 7).
  test::write_file(dir / "maps", "q.map", "type octile\nheight 4\nwidth 6\nmap\n......\n......\n......\n......\n");
  std::string scen = "version 1\n";
  for (int k = 0; k < 6; ++k)
    scen += std::to_string((k + 1) / 2) + "\tq.map\t6\t4\t" + std::to_string(k % 6) + "\t0\t5\t3\t5.0\n";
  test::write_file(dir / "maps", "q.map.scen", scen);
  return test::write_file(dir, "spec.json", body);
}

SweepSpec parse(const std::string& path) {
  register_builtin_racers();
  return parse_sweep_spec(test::read_file(path), path, RacerRegistry::global());
}

TEST(Sweep, ExpandsWorldsRacersSeedsAndOptionsInItsDocumentedOrder) {
  const std::string path =
      spec_file("order", R"({"worlds": ["maps/*.json", "more"], "racers": ["drone", "car"], "seeds": [7, "1-2"],
                   "options": {"planner_iterations_after_solution": [500, 1000], "collision_penalty": [true, false]}})");
  const SweepSpec spec = parse(path);
  std::vector<std::string> names;
  for (const SweepWorld& w : spec.worlds) names.push_back(w.name);
  EXPECT_EQ(names, (std::vector<std::string>{"maps/a.json", "maps/b.json", "more/c.json"}));
  const std::vector<SweepRun> runs = expand_sweep(spec);
  ASSERT_EQ(runs.size(), 3u * 2 * 3 * 2 * 2);
  // Options sorted by name (collision_penalty, planner_...), the last fastest; then seeds, racers, worlds.
  EXPECT_EQ(runs[0].options[0], (std::pair<std::string, double>{"collision_penalty", 1}));
  EXPECT_EQ(runs[1].options[1].second, 1000);
  EXPECT_EQ(runs[2].options[0].second, 0);
  EXPECT_EQ(runs[4].seed, 1u);
  EXPECT_EQ(runs[0].seed, 7u);
  EXPECT_EQ(runs[12].racer, "car");
  EXPECT_EQ(runs[24].world, 1u);
  for (std::size_t k = 0; k < runs.size(); ++k) EXPECT_EQ(runs[k].index, k);
  const RaceOptions o = sweep_race_options(runs[3]);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_FALSE(o.collision_penalty);
  EXPECT_EQ(o.planner_iterations_after_solution, 1000);
}

TEST(Sweep, ARacersParametersAreSweptByNameBesideTheRaceOptions) {
  const std::string path = spec_file("params", R"({"worlds": ["maps/a.json"], "racers": ["car"], "seeds": [1],
                   "options": {"slow_share": [0.8, 0.9], "give_up_s": [60]}})");
  const SweepSpec spec = parse(path);
  const std::vector<SweepRun> runs = expand_sweep(spec);
  ASSERT_EQ(runs.size(), 2u);
  const RaceOptions o = sweep_race_options(runs[0]);
  EXPECT_EQ(o.give_up_s, 60);
  EXPECT_EQ(o.racer_params.at("slow_share"), 0.8);
  EXPECT_FALSE(spec.is_flag("slow_share"));
}

TEST(Sweep, MovingAiQueriesBecomeWorldsAfterTheFilesSpreadEvenlyOverTheirBuckets) {
  const SweepSpec spec = parse(spec_file("movingai", R"({"worlds": ["more/c.json"], "racers": ["drone"], "seeds": [1],
      "movingai": [{"map": "maps/q.map", "buckets": "1-2", "count": 2, "cell_size_m": 8, "goal_tolerance_m": 4}]})"));
  ASSERT_EQ(spec.worlds.size(), 3u);
  EXPECT_EQ(spec.worlds[0].name, "more/c.json");
  EXPECT_FALSE(spec.worlds[0].overrides.start_m);
  // Buckets 1-2 are file lines 3 to 6; two of the four, evenly: the first and the third.
  EXPECT_EQ(spec.worlds[1].name, "maps/q.map#q.map.scen:3");
  EXPECT_EQ(spec.worlds[2].name, "maps/q.map#q.map.scen:5");
  EXPECT_EQ(spec.worlds[2].scenario_line, 5u);
  EXPECT_EQ(spec.worlds[2].map_width, 6);
  const WorldOverrides& o = spec.worlds[2].overrides;
  EXPECT_EQ(*o.start_m, GroundPoint(3 * 8 + 4, 4));  // x = 3 (the file's fourth query), y = 0, cell centre
  EXPECT_EQ(*o.goal_m, GroundPoint(5 * 8 + 4, 3 * 8 + 4));
  EXPECT_EQ(*o.goal_tolerance_m, 4);
  EXPECT_EQ(o.movingai_cell_size_m, 8);
  EXPECT_EQ(expand_sweep(spec).size(), 3u);
}

TEST(Sweep, ShardsSplitTheRunsRoundRobinWithoutOverlap) {
  const SweepSpec spec =
      parse(spec_file("shards", R"({"worlds": ["maps/a.json"], "racers": ["drone"], "seeds": ["1-10"]})"));
  const std::vector<SweepRun> runs = expand_sweep(spec);
  std::set<std::size_t> seen;
  for (int k = 1; k <= 4; ++k)
    for (const SweepRun& r : sweep_shard(runs, k, 4)) {
      EXPECT_EQ(r.index % 4, static_cast<std::size_t>(k - 1));
      EXPECT_TRUE(seen.insert(r.index).second);
    }
  EXPECT_EQ(seen.size(), runs.size());
  EXPECT_THROW(sweep_shard(runs, 5, 4), std::invalid_argument);
}

TEST(Sweep, BadSpecsAreRefusedNamingTheField) {
  struct Case {
    std::string body, field;
  };
  const Case cases[] = {
      {R"({"worlds": ["maps/a.json"], "racers": ["drone"], "seeds": ["3-1"]})", "seeds[0]"},
      {R"({"worlds": ["maps/a.json"], "racers": ["drone"], "seeds": [1, "0-1"]})", "seeds[1]"},  // 1 twice
      {R"({"worlds": ["maps/a.json"], "racers": ["drone"], "seeds": [-1]})", "seeds[0]"},
      {R"({"worlds": ["maps/a.json"], "racers": ["plane"], "seeds": [1]})", "racers[0]"},
      {R"({"worlds": ["maps/a.json"], "racers": ["drone"], "vehicles": ["car"], "seeds": [1]})", "racers"},
      {R"({"worlds": ["maps/nothing*.json"], "racers": ["drone"], "seeds": [1]})", "worlds[0]"},
      {R"({"worlds": ["missing.json"], "racers": ["drone"], "seeds": [1]})", "worlds[0]"},
      {R"({"worlds": ["maps/a.json", "maps/a.json"], "racers": ["drone"], "seeds": [1]})", "worlds"},
      {R"({"worlds": ["maps/a.json"], "racers": ["drone"], "seeds": [1], "options": {"speed": [1]}})", "options.speed"},
      // A parameter of the car only, swept for both racers.
      {R"({"worlds": ["maps/a.json"], "racers": ["drone", "car"], "seeds": [1], "options": {"slow_share": [0.8]}})",
       "options.slow_share"},
      {R"({"worlds": ["maps/a.json"], "racers": ["car"], "seeds": [1], "options": {"slow_share": [1.5]}})",
       "options.slow_share[0]"},
      {R"({"worlds": ["maps/a.json"], "racers": ["drone"], "seeds": [1], "options": {"planner_iterations": [0]}})",
       "options.planner_iterations[0]"},
      {R"({"worlds": ["maps/a.json"], "racers": ["drone"], "seeds": [1], "options": {"give_up_s": ["x"]}})",
       "options.give_up_s[0]"},
      {R"({"worlds": ["maps/a.json"], "racers": ["drone"], "seeds": ["0-99999999"]})", "seeds[0]"},
      {R"({"worlds": ["maps/a.json"], "racers": ["drone"], "seeds": [1], "extra": 1})", "extra"},
      {R"({"racers": ["drone"], "seeds": [1]})", "worlds"},
      {R"({"movingai": [{"map": "maps/q.map"}], "racers": ["drone"], "seeds": [1]})", "movingai[0].cell_size_m"},
      {R"({"movingai": [{"map": "maps/q.map", "cell_size_m": 8, "count": 7}], "racers": ["drone"], "seeds": [1]})",
       "movingai[0].count"},
      {R"({"movingai": [{"map": "maps/q.map", "cell_size_m": 8, "buckets": "2-1"}], "racers": ["drone"],
           "seeds": [1]})",
       "movingai[0].buckets"},
      {R"({"movingai": [{"map": "maps/q.map", "cell_size_m": 8, "buckets": 9}], "racers": ["drone"], "seeds": [1]})",
       "movingai[0].buckets"},
      {R"({"movingai": [{"map": "maps/none.map", "cell_size_m": 8}], "racers": ["drone"], "seeds": [1]})",
       "movingai[0].map"},
      {R"({"movingai": [{"map": "maps/q.map", "cell_size_m": -8}], "racers": ["drone"], "seeds": [1]})",
       "movingai[0].cell_size_m"},
      {R"({"movingai": [{"map": "maps/q.map", "cell_size_m": 8, "size": 1}], "racers": ["drone"], "seeds": [1]})",
       "movingai[0].size"},
      {R"({"movingai": [{"map": "maps/q.map", "cell_size_m": 8}, {"map": "maps/q.map", "cell_size_m": 8}],
           "racers": ["drone"], "seeds": [1]})",
       "movingai"},
  };
  for (const Case& c : cases) {
    const std::string path = spec_file("bad", c.body);
    try {
      parse(path);
      ADD_FAILURE() << "accepted: " << c.body;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << c.body << " -> " << e.what();
      EXPECT_EQ(e.file(), path);
    }
  }
}

}  // namespace
}  // namespace vehsim
