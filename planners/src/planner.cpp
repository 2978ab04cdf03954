#include "vehsim/planners/planner.hpp"

#include "vehsim/worlds/region.hpp"

#include <cmath>

namespace vehsim {

Path2 PlannedPath::points() const {
  Path2 p;
  p.reserve(poses.size());
  for (const Pose2& q : poses) p.push_back({q.x_m, q.z_m});
  return p;
}

namespace {

constexpr double kStartNudgeM = 1e-3;  // a moved start ends this far inside the free space

class RrtStarPlanner final : public PathPlanner {
 public:
  RrtStarPlanner(double radius_m, double margin_m, RrtStarParams p) : radius_m_(radius_m), margin_m_(margin_m), p_(p) {}
  std::string name() const override { return "rrt_star"; }

  PlannedPath solve(const PathRequest& req) const override {
    const World& w = *req.world;
    const double r = radius_m_ + margin_m_;
    const WallClearance walls(w, r);
    const GroundPoint start{req.start.x_m, req.start.z_m};
    DiscPlanningProblem pb;
    pb.clearance = &walls;
    pb.start_m = start;
    pb.goal = req.goal;
    pb.sample_bounds = race_region(w);
    if (!walls.point_free(pb.start_m)) {
      GroundPoint away;
      const double d = walls.distance(pb.start_m, r + 1.0, &away);
      pb.start_m += (r - d + kStartNudgeM) * away;
    }
    RrtStarParams rp = p_;
    rp.seed = req.seed;
    const PlannerResult res = InformedRrtStar(rp).solve(pb, req.budget);
    PlannedPath out;
    out.status = res.status;
    out.iterations = res.iterations;
    out.solve_time_s = res.solve_time_s;
    out.length_m = res.path_length_m;
    if (res.status != PlannerStatus::kExactSolution) return out;
    Path2 path = res.path;
    if (pb.start_m != start) path.insert(path.begin(), start);
    for (std::size_t k = 0; k < path.size(); ++k) {
      const GroundPoint d = path_tangent(path, k);
      out.poses.push_back({path[k].x(), path[k].y(), std::atan2(d.y(), d.x())});
      out.directions.push_back(1);
    }
    return out;
  }

 private:
  double radius_m_, margin_m_;
  RrtStarParams p_;
};

class HybridAStarPlanner final : public PathPlanner {
 public:
  HybridAStarPlanner(const CarShape& car, HybridAStarParams p) : car_(car), p_(p) {}
  std::string name() const override { return "hybrid_a_star"; }

  PlannedPath solve(const PathRequest& req) const override {
    HybridAStar planner(*req.world, car_, p_);
    const HybridAStarResult res = planner.solve(req.start, req.goal);
    PlannedPath out;
    out.status = res.status;
    out.iterations = res.expansions;
    out.solve_time_s = res.solve_time_s;
    out.length_m = res.length_m;
    for (const CarPathPoint& p : res.path) {
      out.poses.push_back(p.pose);
      out.directions.push_back(p.direction);
    }
    return out;
  }

 private:
  CarShape car_;
  HybridAStarParams p_;
};

}  // namespace

std::unique_ptr<PathPlanner> make_rrt_star_planner(double radius_m, double margin_m, RrtStarParams params) {
  return std::make_unique<RrtStarPlanner>(radius_m, margin_m, params);
}

std::unique_ptr<PathPlanner> make_hybrid_a_star_planner(const CarShape& car, HybridAStarParams params) {
  return std::make_unique<HybridAStarPlanner>(car, params);
}

}  // namespace vehsim
