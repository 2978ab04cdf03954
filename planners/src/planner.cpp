#include "vehsim/planners/planner.hpp"

#include "vehsim/planners/any_angle.hpp"
#include "vehsim/planners/rrt_star.hpp"
#include "vehsim/worlds/free_space_grid.hpp"
#include "vehsim/worlds/region.hpp"

#include <chrono>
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

constexpr double kGuideCellM = 2.0;          // the any-angle guide's raster...
constexpr int kGuideMaxCellsPerSide = 2048;  // ...coarser on race regions over 2 km across

/// An any-angle raster path first (the way round; sampling alone finds the right one slowly on
/// large maps), then RRT* with that path as its first solution; plain RRT* where the raster
/// finds no way.
PlannerResult guided(const InformedRrtStar& rrt, DiscPlanningProblem pb, const Termination& budget, const World& w) {
  const auto t0 = std::chrono::steady_clock::now();
  const Box2 region = pb.sample_bounds;
  const FreeSpaceGrid grid(w, *pb.clearance, raster_cell_m(region, kGuideCellM, kGuideMaxCellsPerSide), region);
  const AnyAnglePath guide = any_angle_path(*pb.clearance, grid, pb.start_m, pb.goal);
  const double guide_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (guide.found) pb.guide = guide.path;
  PlannerResult res = rrt.solve(pb, budget);
  res.solve_time_s += guide_s;
  return res;
}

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
    const PlannerResult res = guided(InformedRrtStar(rp), pb, req.budget, w);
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
