// Racers from plugins: loaded, listed and raced like the built-ins; bad plugins refused clearly.
#include "race_util.hpp"
#include "vehsim/sim/plugin.hpp"

#include <gtest/gtest.h>

using namespace vehsim;

namespace {
std::string plugin(const char* name) { return std::string(VEHSIM_TEST_PLUGIN_DIR) + "/lib" + name + ".so"; }

std::string load_error(const std::string& path) {
  RacerRegistry registry;
  try {
    load_plugin(path, registry);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "plugin");
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Plugins, ARegisteredRacerRacesLikeABuiltIn) {
  RacerRegistry registry;
  load_plugin(plugin("vehsim_test_good_plugin"), registry);
  const Racer* r = registry.find("test-soft-drone");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->vehicle().kind(), VehicleKind::kDrone);
  const World w = load_world(test::world_path("C"));
  const RaceResult res = run_race(w, *r, RaceOptions{});
  EXPECT_TRUE(res.finished);
  EXPECT_EQ(res.collisions, 0);
  EXPECT_EQ(res.racer, "test-soft-drone");
  EXPECT_EQ(res.vehicle, VehicleKind::kDrone);
  EXPECT_EQ(run_race(w, *r, RaceOptions{}).trajectory_hash, res.trajectory_hash);
}

TEST(Plugins, AMissingFileIsRefused) {
  EXPECT_NE(load_error("/nonexistent/libnothing.so").find("no such file"), std::string::npos);
}

TEST(Plugins, ALibraryWithoutTheEntryPointIsRefused) {
  EXPECT_NE(load_error(plugin("vehsim_test_no_entry_plugin")).find("not a vehsim plugin"), std::string::npos);
}

TEST(Plugins, AnAbiMismatchIsRefused) {
  const std::string e = load_error(plugin("vehsim_test_old_abi_plugin"));
  EXPECT_NE(e.find("built for plugin ABI 999"), std::string::npos) << e;
}

TEST(Plugins, AFileThatIsNoLibraryIsRefused) {
  const auto dir = test::scratch_dir("plugins");
  const std::string junk = test::write_file(dir, "libjunk.so", "not an ELF file\n");
  EXPECT_NE(load_error(junk).find("cannot load"), std::string::npos);
}

TEST(Plugins, ATakenRacerNameIsRefused) {
  RacerRegistry registry;
  registry.add(make_drone_racer());
  try {
    load_plugin(plugin("vehsim_test_clash_plugin"), registry);
    FAIL() << "a second 'drone' was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("already registered"), std::string::npos) << e.what();
  }
}

TEST(Registry, UnknownNamesListTheKnownOnes) {
  try {
    register_builtin_racers();
    RacerRegistry::global().get("boat");
    FAIL();
  } catch (const UnknownRacer& e) {
    EXPECT_NE(std::string(e.what()).find("known: drone, car"), std::string::npos) << e.what();
  }
}

TEST(Registry, MalformedNamesAreRefused) {
  class Named final : public Racer {
   public:
    std::string name() const override { return "has space"; }
    std::string description() const override { return ""; }
    const Vehicle& vehicle() const override { return make_drone_racer()->vehicle(); }
    std::unique_ptr<RacePlan> plan(const World&, const RaceOptions&) const override { return nullptr; }
    std::unique_ptr<Controller> controller(const World&, const RacePlan&) const override { return nullptr; }
  };
  RacerRegistry registry;
  EXPECT_THROW(registry.add(std::make_shared<Named>()), std::invalid_argument);
}
