// The extension API a racer of one's own is written against: typed plans, failures by return
// or exception, the race's start pose and goal region, poses on the ground plane.
#include "race_util.hpp"
#include "vehsim/sim/options.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace vehsim;

namespace {

/// A plan of its own type: the ground point to fly at.
struct AimPlan : RacePlan {
  GroundPoint aim_m{0, 0};
};

/// Flies straight at the plan's aim point at the course's acceleration limit.
class AimController final : public Controller {
 public:
  explicit AimController(GroundPoint aim) : aim_(aim) {}
  Command command(const Observation& o) override {
    const GroundPoint to = aim_ - GroundPoint(o.position_m.x(), o.position_m.z());
    return DroneCommand{clip_norm(to, o.max_accel_mps2)};
  }

 private:
  GroundPoint aim_;
};

/// Aims at the goal; "fail-by-status" and "fail-by-throw" refuse every world in the two ways.
class AimRacer final : public TypedRacer<AimPlan> {
 public:
  explicit AimRacer(std::string name) : name_(std::move(name)) {}
  std::string name() const override { return name_; }
  std::string description() const override { return "test: straight at the goal"; }
  const Vehicle& vehicle() const override { return *vehicle_; }

 protected:
  std::unique_ptr<AimPlan> plan_for(const World& w, const RaceOptions&) const override {
    if (name_ == "fail-by-throw") throw PlanningFailed(PlannerStatus::kNoSolution, "nothing to aim at");
    auto plan = std::make_unique<AimPlan>();
    plan->aim_m = race_region(w, vehicle()).goal.centre_m;
    if (name_ == "fail-by-status") {
      plan->status = PlannerStatus::kBudgetSpent;
      plan->failure = "ran out of aim";
    }
    return plan;  // no status set: a plan is good unless it says otherwise
  }
  std::unique_ptr<Controller> controller_for(const World&, const AimPlan& plan) const override {
    return std::make_unique<AimController>(plan.aim_m);
  }

 private:
  std::string name_;
  std::shared_ptr<const Vehicle> vehicle_ = make_drone_vehicle();
};

/// An open 100 m square, start and goal 85 m apart.
World open_world() { return open_ground(0, 100, 0, 100, {20, 20}, {80, 80}); }

}  // namespace

TEST(RacerApi, ATypedRacerGetsItsOwnPlanBackAndRacesIt) {
  const World w = open_world();
  const AimRacer racer("aim");
  const RaceResult r = run_race(w, racer, RaceOptions{});
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.racer, "aim");
}

TEST(RacerApi, ATypedRacerRefusesAnotherRacersPlan) {
  const World w = open_world();
  const AimRacer racer("aim");
  const RacePlan other;
  EXPECT_THROW(racer.controller(w, other), std::invalid_argument);
}

TEST(RacerApi, APlanFailsByItsStatusOrByPlanningFailedWithItsReason) {
  const World w = open_world();
  for (const char* name : {"fail-by-status", "fail-by-throw"}) {
    try {
      make_race_plan(w, AimRacer(name), RaceOptions{});
      FAIL() << name << " was not refused";
    } catch (const InputError& e) {
      const std::string why = e.what();
      EXPECT_EQ(e.file(), w.source_path);
      EXPECT_NE(why.find(std::string(name) == "fail-by-throw" ? "nothing to aim at" : "ran out of aim"),
                std::string::npos)
          << why;
    }
  }
}

TEST(RacerApi, TheRaceRegionIsTheReleasePoseAndTheGoalDiscAtTheVehiclesHeight) {
  const World w = load_world(test::world_path("A"));
  const auto drone = make_drone_vehicle();
  const RaceRegion d = race_region(w, *drone);
  EXPECT_EQ(d.start.x_m, w.start_m.x());
  EXPECT_EQ(d.start.z_m, w.start_m.z());
  EXPECT_DOUBLE_EQ(d.start.heading_rad, M_PI / 2);  // released heading +z
  EXPECT_EQ(d.goal.centre_m, w.goal_ground());
  // The 10 m rule in 3D: the goal disc shrinks by the height between the vehicle and the goal.
  const double dy = w.start_m.y() + drone->ride_height_m() - w.goal_m.y();
  EXPECT_DOUBLE_EQ(d.goal.radius_m, std::sqrt(w.goal_tolerance_m * w.goal_tolerance_m - dy * dy));
  const auto car = make_car_vehicle();
  const RaceRegion c = race_region(w, *car);
  EXPECT_LT(c.goal.radius_m, w.goal_tolerance_m + 1e-12);
}

TEST(RacerApi, APoseIsMadeFromAGroundPointAndMovesAlongItsHeading) {
  const Pose2 p = Pose2::at({3, 4}, M_PI / 2);
  EXPECT_EQ(p.position(), GroundPoint(3, 4));
  const Pose2 q = p.ahead(-1.6);  // the course car's rear axle from its body origin
  EXPECT_NEAR(q.x_m, 3, 1e-12);
  EXPECT_NEAR(q.z_m, 2.4, 1e-12);
  EXPECT_EQ(q.heading_rad, p.heading_rad);
}

TEST(RaceOptionsByName, ARaceOptionAndARacerParameterAreSetByTheirNames) {
  const auto car = make_car_racer();
  RaceOptions o;
  set_option(o, *car, "give_up_s", 60, "f", "x");
  set_option(o, *car, "slow_share", 0.8, "f", "x");
  EXPECT_EQ(o.give_up_s, 60);
  EXPECT_EQ(o.racer_params.at("slow_share"), 0.8);
  set_option_text(o, *car, "collision_penalty=false", "f", "x");
  EXPECT_FALSE(o.collision_penalty);
}

TEST(RaceOptionsByName, AnUnknownNameOrAValueOutOfRangeIsRefusedNamingTheField) {
  const auto drone = make_drone_racer();
  RaceOptions o;
  for (const auto& [name, value] : std::vector<std::pair<std::string, double>>{
           {"slow_share", 0.8}, {"give_up_s", -1}, {"planner_iterations", 2.5}, {"plan_margin_m", NAN}}) {
    try {
      set_option(o, *drone, name, value, "spec.json", "options");
      FAIL() << name << " = " << value << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "spec.json");
      EXPECT_EQ(e.field(), "options");
      EXPECT_NE(std::string(e.what()).find(name == "slow_share" ? "no option or parameter" : name), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(set_option_text(o, *drone, "plan_margin_m", "f", "x"), InputError);  // no '='
  RaceOptions direct;
  direct.racer_params["nope_m"] = 1;  // set without the schema: refused before planning
  EXPECT_THROW(make_race_plan(load_world(test::world_path("C")), *drone, direct), InputError);
}

TEST(RaceOptionsByName, EveryParameterSpecHoldsItsStructsDefaultWithinItsRange) {
  for (const auto& specs : {drone_racer_param_specs(), car_racer_param_specs(), race_option_specs()})
    for (const OptionSpec& s : specs) {
      EXPECT_LE(s.min, s.default_value) << s.name;
      EXPECT_GE(s.max, s.default_value) << s.name;
      EXPECT_FALSE(s.help.empty()) << s.name;
    }
  EXPECT_EQ(car_racer_param_specs().size(), 27u);
  EXPECT_EQ(with_params(CarRacerParams{}, {{"brake_mps2", 5}}).forward_limits.max_brake_decel_mps2, 5);
}

TEST(RaceOptionsByName, ARacerParameterChangesTheRaceAndItsDefaultChangesNothing) {
  const World w = load_world(test::world_path("C"));
  const auto car = make_car_racer();
  const RaceResult plain = run_race(w, *car, RaceOptions{});
  RaceOptions same;
  same.racer_params["slow_share"] = CarRacerParams{}.slow_share;
  EXPECT_EQ(run_race(w, *car, same).trajectory_hash, plain.trajectory_hash);
  RaceOptions slow;
  slow.racer_params["max_speed_mps"] = 12;
  const RaceResult capped = run_race(w, *car, slow);
  EXPECT_TRUE(capped.finished);
  EXPECT_GT(capped.race_time_s, plain.race_time_s);
  EXPECT_LE(capped.max_speed_mps, 12 * 1.1);
}
