// Our informed RRT* beside OMPL's RRTstar, InformedRRTstar and BITstar on the course terrains:
// the same exact clearance checker (wrapped as an OMPL StateValidityChecker and MotionValidator),
// the same start and goal region. Prints a Markdown table with, per planner and terrain (median
// over seeds): the time until its path is within 5% of the exact shortest path (course.md), and
// the lengths it reaches with 25, 50, 100 and 200 ms budgets. Lengths run to where a path enters the goal region.
#include "vehsim/planners/hybrid_a_star.hpp"
#include "vehsim/planners/rrt_star.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/worlds/course_reference.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace vehsim;

namespace {

constexpr double kBudgetToFiveS = 2.0;                   // stop looking for the 5% mark after this long
constexpr double kBudgetsS[] = {0.025, 0.05, 0.1, 0.2};  // lengths are reported after these
constexpr int kSeeds = 3;

GroundPoint point(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

class DiscValidity : public ob::StateValidityChecker {
 public:
  DiscValidity(const ob::SpaceInformationPtr& si, const WallClearance& cc) : ob::StateValidityChecker(si), cc_(cc) {}
  bool isValid(const ob::State* s) const override { return cc_.point_free(point(s)); }

 private:
  const WallClearance& cc_;
};

class DiscMotion : public ob::MotionValidator {
 public:
  DiscMotion(const ob::SpaceInformationPtr& si, const WallClearance& cc) : ob::MotionValidator(si), cc_(cc) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = cc_.segment_free(point(a), point(b));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last) const override {
    if (checkMotion(a, b)) return true;
    double lo = 0, hi = 1;  // bisect for the last free point
    for (int k = 0; k < 20; ++k) {
      const double mid = 0.5 * (lo + hi);
      (cc_.segment_free(point(a), point(a) + mid * (point(b) - point(a))) ? lo : hi) = mid;
    }
    if (last.first) si_->getStateSpace()->interpolate(a, b, lo, last.first);
    last.second = lo;
    return false;
  }

 private:
  const WallClearance& cc_;
};

/// The goal disc for OMPL. GoalRegion tests distance < threshold, so the threshold is a hair
/// above zero to mean "inside". Goal samples lie on the boundary, where shortest paths enter;
/// OMPL's informed sampler builds its informed set from a finite number of them.
class DiscGoal : public ob::GoalSampleableRegion {
 public:
  DiscGoal(const ob::SpaceInformationPtr& si, const GoalDisc& g, const WallClearance& cc)
      : ob::GoalSampleableRegion(si), g_(g), cc_(cc) {
    setThreshold(1e-9);
  }
  double distanceGoal(const ob::State* s) const override {
    return std::max(0.0, (point(s) - g_.centre_m).norm() - g_.radius_m);
  }
  void sampleGoal(ob::State* s) const override {
    auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    for (int k = 0; k < 1000; ++k) {
      const double a = rng_.uniformReal(0, 2 * M_PI), r = g_.radius_m * (1 - 1e-6);
      v->values[0] = g_.centre_m.x() + r * std::cos(a);
      v->values[1] = g_.centre_m.y() + r * std::sin(a);
      if (cc_.point_free(point(s))) return;
    }
  }
  unsigned int maxSampleCount() const override { return 32; }

 private:
  GoalDisc g_;
  const WallClearance& cc_;
  mutable ompl::RNG rng_;
};

struct Problem {
  World world;
  WallClearance cc;
  GoalDisc goal;
  double shortest_m;
  explicit Problem(const std::string& path)
      : world(load_world(path)),
        cc(world, 3.0),
        goal{world.goal_ground(), goal_radius_in_plane_m(world, world.start_m.y() + 3.0) - 0.05},
        shortest_m(course_reference(world.name)->drone_shortest_path_m) {}
};

double entry_length(const std::vector<GroundPoint>& pts, const GoalDisc& goal) {
  return path_length_m(truncate_at_goal(pts, goal));
}

/// A lower bound on the length of a solution OMPL reports as it improves. RRTstar (and
/// InformedRRTstar) leave out the start and the goal state, BITstar sends them all (goal first):
/// the start is put back in front, and a path that does not reach the disc is counted to its
/// boundary, the shortest its last leg can be.
double intermediate_length(const std::vector<const ob::State*>& goal_first, const GroundPoint& start,
                           const GoalDisc& goal) {
  std::vector<GroundPoint> pts{start};
  for (auto it = goal_first.rbegin(); it != goal_first.rend(); ++it) pts.push_back(point(*it));
  const Path2 to_goal = truncate_at_goal(pts, goal);
  const double length_m = path_length_m(to_goal);
  if (to_goal.size() < pts.size() || goal.contains(pts.back())) return length_m;
  return length_m + std::max(0.0, (pts.back() - goal.centre_m).norm() - goal.radius_m);
}

struct Outcome {
  double time_to_5pct_s = INFINITY;
  double length_m[4] = {INFINITY, INFINITY, INFINITY, INFINITY};  // after each of kBudgetsS
};

template <class PlannerT>
Outcome run_ompl(const Problem& pb, unsigned seed) {
  Outcome out;
  for (int pass = 0; pass < 5; ++pass) {
    ompl::RNG::setSeed(seed);
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, pb.cc.bounds().min_m.x());
    bounds.setHigh(0, pb.cc.bounds().max_m.x());
    bounds.setLow(1, pb.cc.bounds().min_m.y());
    bounds.setHigh(1, pb.cc.bounds().max_m.y());
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<DiscValidity>(si, pb.cc));
    si->setMotionValidator(std::make_shared<DiscMotion>(si, pb.cc));
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::RealVectorStateSpace> start(space);
    start[0] = pb.world.start_m.x();
    start[1] = pb.world.start_m.z();
    pdef->addStartState(start);
    pdef->setGoal(std::make_shared<DiscGoal>(si, pb.goal, pb.cc));
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    double hit = INFINITY;
    if (pass == 0)
      pdef->setIntermediateSolutionCallback(
          [&](const ob::Planner*, const std::vector<const ob::State*>& states, const ob::Cost&) {
            if (!std::isfinite(hit) &&
                intermediate_length(states, pb.world.start_ground(), pb.goal) <= 1.05 * pb.shortest_m)
              hit = elapsed();
          });
    auto planner = std::make_shared<PlannerT>(si);
    planner->setProblemDefinition(pdef);
    planner->setup();
    if (pass == 0) {
      planner->solve(ob::PlannerTerminationCondition([&] { return std::isfinite(hit) || elapsed() > kBudgetToFiveS; }));
      out.time_to_5pct_s = hit;
    } else {
      planner->solve(ob::timedPlannerTerminationCondition(kBudgetsS[pass - 1]));
      if (pdef->hasExactSolution()) {
        std::vector<GroundPoint> pts;
        for (const ob::State* s : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates())
          pts.push_back(point(s));
        out.length_m[pass - 1] = entry_length(pts, pb.goal);
      }
    }
  }
  return out;
}

Outcome run_ours(const Problem& pb, unsigned seed) {
  DiscPlanningProblem p;
  p.clearance = &pb.cc;
  p.start_m = pb.world.start_ground();
  p.goal = pb.goal;
  p.sample_bounds = pb.cc.bounds();
  RrtStarParams prm;
  prm.seed = seed;
  const InformedRrtStar planner(prm);
  Outcome out;
  // Our planner returns its path shortened, so the 5% mark is found by growing the budget.
  for (double budget_s : {0.00005, 0.0001, 0.0002, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.03, 0.05, 0.075, 0.1,
                          0.15, 0.2, 0.3, 0.5, 1.0, 2.0}) {
    const PlannerResult r = planner.solve(p, {0, budget_s, 0});
    if (r.status == PlannerStatus::kExactSolution && r.path_length_m <= 1.05 * pb.shortest_m) {
      out.time_to_5pct_s = r.solve_time_s;
      break;
    }
  }
  for (int k = 0; k < 4; ++k) {
    const PlannerResult r = planner.solve(p, {0, kBudgetsS[k], 0});
    if (r.status == PlannerStatus::kExactSolution) out.length_m[k] = r.path_length_m;
  }
  return out;
}

double median(std::vector<double> v);
std::string ms(double s, double cap_s = kBudgetToFiveS);
std::string metres(double m);

// ---- Car: OMPL's Reeds-Shepp space with RRTstar and BITstar against our Hybrid A* ----

constexpr double kCarBudgetS = 1.0;

Pose2 pose(const ob::State* s) {
  const auto* v = s->as<ob::SE2StateSpace::StateType>();
  return {v->getX(), v->getY(), v->getYaw()};
}

/// Body centre inside the goal disc; goal samples are poses with the centre on its boundary.
class CarGoal : public ob::GoalSampleableRegion {
 public:
  CarGoal(const ob::SpaceInformationPtr& si, const GoalDisc& g, const HybridAStar& car)
      : ob::GoalSampleableRegion(si), g_(g), car_(car) {
    setThreshold(1e-9);
  }
  double distanceGoal(const ob::State* s) const override {
    return std::max(0.0, (car_.centre_of(pose(s)) - g_.centre_m).norm() - g_.radius_m);
  }
  void sampleGoal(ob::State* s) const override {
    auto* v = s->as<ob::SE2StateSpace::StateType>();
    for (int k = 0; k < 1000; ++k) {
      const double a = rng_.uniformReal(0, 2 * M_PI), h = rng_.uniformReal(-M_PI, M_PI);
      const GroundPoint c = g_.centre_m + g_.radius_m * (1 - 1e-6) * GroundPoint(std::cos(a), std::sin(a));
      const double back = car_.car().rear_axle_to_centre_m;
      v->setXY(c.x() - back * std::cos(h), c.y() - back * std::sin(h));
      v->setYaw(h);
      if (car_.pose_free(pose(s))) return;
    }
  }
  unsigned int maxSampleCount() const override { return 32; }

 private:
  GoalDisc g_;
  const HybridAStar& car_;
  mutable ompl::RNG rng_;
};

struct CarOutcome {
  double first_s = INFINITY, length_m = INFINITY;
};

template <class PlannerT>
CarOutcome run_ompl_car(const World& w, const HybridAStar& car, const Pose2& start, const GoalDisc& goal,
                        unsigned seed) {
  ompl::RNG::setSeed(seed);
  auto space = std::make_shared<ob::ReedsSheppStateSpace>(car.car().min_turn_radius_m());
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, w.grid.x_low_m);
  bounds.setHigh(0, w.grid.x_high_m);
  bounds.setLow(1, w.grid.z_low_m);
  bounds.setHigh(1, w.grid.z_high_m);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&](const ob::State* s) { return car.pose_free(pose(s)); });
  si->setStateValidityCheckingResolution(0.25 / space->getMaximumExtent());  // every 0.25 m, like ours
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::SE2StateSpace> st(space);
  st->setXY(start.x_m, start.z_m);
  st->setYaw(start.heading_rad);
  pdef->addStartState(st);
  pdef->setGoal(std::make_shared<CarGoal>(si, goal, car));
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  const auto t0 = std::chrono::steady_clock::now();
  CarOutcome out;
  pdef->setIntermediateSolutionCallback([&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost&) {
    if (!std::isfinite(out.first_s))
      out.first_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  auto planner = std::make_shared<PlannerT>(si);
  planner->setProblemDefinition(pdef);
  planner->setup();
  planner->solve(ob::timedPlannerTerminationCondition(kCarBudgetS));
  if (pdef->hasExactSolution()) out.length_m = pdef->getSolutionPath()->as<og::PathGeometric>()->length();
  return out;
}

void car_table() {
  std::printf("\n| terrain | planner | time to first solution (ms) | path length after %.0f s (m) |\n", kCarBudgetS);
  std::printf("|---|---|---|---|\n");
  for (const char* letter : {"A", "B", "C", "D", "E"}) {
    const World w = load_world(std::string(VEHSIM_WORLDS_DIR) + "/terrain" + letter + ".json");
    const CarShape shape = CarParams{}.shape();
    HybridAStar car(w, shape);
    const Pose2 start{w.start_m.x(), w.start_m.z() - shape.rear_axle_to_centre_m, M_PI / 2};
    const GoalDisc goal{w.goal_ground(), 9.9};
    {
      HybridAStar fresh(w, shape);
      const HybridAStarResult r = fresh.solve(start, goal);
      std::printf("| %s | vehsim Hybrid A* | %.1f | %s |\n", letter, r.solve_time_s * 1000, metres(r.length_m).c_str());
    }
    struct Row {
      const char* name;
      CarOutcome (*run)(const World&, const HybridAStar&, const Pose2&, const GoalDisc&, unsigned);
    };
    for (const Row& row : {Row{"OMPL Reeds-Shepp RRTstar", run_ompl_car<og::RRTstar>},
                           Row{"OMPL Reeds-Shepp BITstar", run_ompl_car<og::BITstar>}}) {
      std::vector<double> t, len;
      for (unsigned seed = 1; seed <= kSeeds; ++seed) {
        const CarOutcome o = row.run(w, car, start, goal, seed);
        t.push_back(o.first_s);
        len.push_back(o.length_m);
      }
      std::printf("| %s | %s | %s | %s |\n", letter, row.name, ms(median(t), kCarBudgetS).c_str(),
                  metres(median(len)).c_str());
      std::fflush(stdout);
    }
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::string ms(double s, double cap_s) {
  char buf[32];
  if (!std::isfinite(s))
    std::snprintf(buf, sizeof buf, "> %.0f", cap_s * 1000);
  else
    std::snprintf(buf, sizeof buf, "%.1f", s * 1000);
  return buf;
}

std::string metres(double m) {
  if (!std::isfinite(m)) return "none";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", m);
  return buf;
}

}  // namespace

int main() {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  std::printf(
      "| terrain | shortest m | planner | time to within 5%% (ms) | length after 25 / 50 / 100 / 200 ms (m) |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const char* letter : {"A", "B", "C", "D", "E"}) {
    const Problem pb(std::string(VEHSIM_WORLDS_DIR) + "/terrain" + letter + ".json");
    struct Row {
      const char* name;
      Outcome (*run)(const Problem&, unsigned);
    };
    const Row rows[] = {{"vehsim InformedRrtStar", run_ours},
                        {"OMPL RRTstar", run_ompl<og::RRTstar>},
                        {"OMPL InformedRRTstar", run_ompl<og::InformedRRTstar>},
                        {"OMPL BITstar", run_ompl<og::BITstar>}};
    for (const Row& row : rows) {
      std::vector<double> t, len[4];
      for (unsigned seed = 1; seed <= kSeeds; ++seed) {
        const Outcome o = row.run(pb, seed);
        t.push_back(o.time_to_5pct_s);
        for (int k = 0; k < 4; ++k) len[k].push_back(o.length_m[k]);
      }
      std::string lengths;
      for (int k = 0; k < 4; ++k) lengths += (k ? " / " : "") + metres(median(len[k]));
      std::printf("| %s | %.1f | %s | %s | %s |\n", letter, pb.shortest_m, row.name, ms(median(t)).c_str(),
                  lengths.c_str());
      std::fflush(stdout);
    }
  }
  car_table();
}
