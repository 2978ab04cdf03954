#include "vehsim/planners/hybrid_a_star.hpp"

#include "vehsim/worlds/chassis.hpp"
#include "vehsim/worlds/free_space_grid.hpp"
#include "vehsim/worlds/ground.hpp"
#include "vehsim/worlds/region.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <queue>
#include <unordered_map>
#include <utility>

namespace vehsim {

namespace {

constexpr double kSubstepM = 0.25;  // footprint checks along arcs and shots
constexpr double kSteerFractions[] = {-1.0, -0.5, 0.0, 0.5, 1.0};
constexpr int kRsTableHeadings = 36;         // goal headings tried for the Reeds–Shepp part of h
constexpr double kRsTableCellM = 0.5;        // its cells
constexpr double kRsTableRadii = 4.0;        // its half extent in turning radii; beyond, the straight distance
constexpr double kStraightCurvature = 1e-9;  // below this an arc is driven as a straight line
constexpr double kShotSpacingM = 10.0;       // one Reeds–Shepp shot every h / this expansions...
constexpr long kMaxShotEvery = 20;           // ...but at least every this many
constexpr double kCostTie = 1e-9;            // a bin's node is replaced only by a cheaper one
constexpr std::size_t kInitialNodes = 1 << 16;
constexpr int kMaxGridCellsPerSide = 2048;         // heuristic raster: coarser on race regions over 1 km (0.5 m)
constexpr std::int64_t kKeyRowStride = 1LL << 31;  // more bins than any region has per side
constexpr int kStartSteer = 2;                     // index of the zero steer in kSteerFractions
constexpr int kSteers = static_cast<int>(std::size(kSteerFractions));
constexpr std::size_t kRsTablesKept = 16;  // turning radii whose tables the process keeps
constexpr double kRoomySlackM = 1e-6;      // rounding room in the roomy raster's radius
// Over a heightfield: the underside is fitted once per bin of this size and heading (about the
// ground's change over a quarter metre, well inside min_body_clearance_m), and the heuristic's
// raster closes cells where it is held at none of kBodyBlockHeadings headings.
constexpr double kBodyBinM = 0.25;
constexpr int kBodyHeadings = 72;
constexpr int kBodyBlockHeadings = 16;
// Over a heightfield: ground rising faster than this over a metre (±0.5 m) is a step's face, which
// no wheel of a car climbs; a body centred over one has climbed it. The heuristic's raster closes
// such cells, so that the search does not look for a way over a step that the body fit alone
// leaves open (a car straddling it along its length is held).
constexpr double kFaceBaselineM = 0.5;
constexpr double kMaxFaceGrade = 0.8;

/// Unit vector of a heading: (cos, sin).
GroundPoint ahead_of(double heading_rad) { return {std::cos(heading_rad), std::sin(heading_rad)}; }

/// One step along a motion primitive, in the frame of the pose it starts from (x ahead, z to
/// the left): the displacement, the turn, and the turn's unit vector.
struct LocalStep {
  GroundPoint offset;
  double turn_rad;
  GroundPoint turn;  // (cos, sin) of turn_rad
};

/// The step of arc length `s_m` (signed) at curvature `kappa`.
LocalStep local_step(double kappa, double s_m) {
  if (std::abs(kappa) < kStraightCurvature) return {{s_m, 0.0}, 0.0, {1.0, 0.0}};
  const double th = kappa * s_m;
  return {{std::sin(th) / kappa, (1 - std::cos(th)) / kappa}, th, ahead_of(th)};
}

/// A pose with its heading's unit vector, so that steps from it need no trigonometry.
struct OrientedPose {
  Pose2 pose;
  GroundPoint ahead;
};

/// Pose after `step` from `from` (whose heading's unit vector is `ahead`).
OrientedPose drive(const Pose2& from, const GroundPoint& ahead, const LocalStep& step) {
  const GroundPoint left(-ahead.y(), ahead.x());
  const GroundPoint p = GroundPoint(from.x_m, from.z_m) + step.offset.x() * ahead + step.offset.y() * left;
  const GroundPoint dir = step.turn.x() * ahead + step.turn.y() * left;
  // Into [-pi, pi): a primitive turns less than a full turn, so this loops once at most
  // (cheaper than wrap_angle's fmod).
  double heading = from.heading_rad + step.turn_rad;
  while (heading >= M_PI) heading -= 2 * M_PI;
  while (heading < -M_PI) heading += 2 * M_PI;
  return {{p.x(), p.y(), heading}, dir};
}

struct Node {
  Pose2 pose;
  GroundPoint ahead;  // (cos, sin) of the pose's heading, carried along the primitives
  double g = 0;
  int parent = -1;
  int direction = 1;
  int steer = 2;  // index into kSteerFractions
  bool closed = false;
};

/// Shortest Reeds–Shepp length from the origin, heading +x, to a point with any heading: the
/// minimum over kRsTableHeadings goal headings, memoised on a kRsTableCellM raster out to
/// kRsTableRadii turning radii (mirror symmetric in z), the straight distance beyond. Entries are
/// a pure function of the cell and the radius and are filled on first use, so one table serves
/// every planner of that radius in the process, from any thread: threads that fill the same
/// entry at once write the same value.
class RsPointTable {
 public:
  explicit RsPointTable(double radius_m)
      : radius_m_(radius_m),
        half_(static_cast<int>(std::ceil(kRsTableRadii * radius_m / kRsTableCellM))),
        entries_(static_cast<std::size_t>(2 * half_ + 1) * (half_ + 1)) {
    for (auto& e : entries_) e.store(-1.0f, std::memory_order_relaxed);
  }
  double radius_m() const { return radius_m_; }

  double at(double x, double z) const {
    const int i = static_cast<int>(std::lround(x / kRsTableCellM));
    const int j = static_cast<int>(std::lround(std::abs(z) / kRsTableCellM));
    if (std::abs(i) > half_ || j > half_) return std::hypot(x, z);
    std::atomic<float>& e = entries_[static_cast<std::size_t>(i + half_) * (half_ + 1) + j];
    float v = e.load(std::memory_order_relaxed);
    if (v < 0) {
      double best = std::numeric_limits<double>::infinity();
      for (int k = 0; k < kRsTableHeadings; ++k)
        best = std::min(
            best, reeds_shepp_distance(
                      {0, 0, 0}, {i * kRsTableCellM, j * kRsTableCellM, 2 * M_PI * k / kRsTableHeadings}, radius_m_));
      v = static_cast<float>(best);
      e.store(v, std::memory_order_relaxed);
    }
    return v;
  }

 private:
  double radius_m_;
  int half_;
  mutable std::vector<std::atomic<float>> entries_;
};

/// The process's table for this turning radius (the kRsTablesKept most recently asked for).
std::shared_ptr<const RsPointTable> rs_point_table(double radius_m) {
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const RsPointTable>> tables;  // most recent last
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = std::find_if(tables.begin(), tables.end(), [&](const auto& t) { return t->radius_m() == radius_m; });
  std::shared_ptr<const RsPointTable> table;
  if (it != tables.end()) {
    table = *it;
    tables.erase(it);
  } else {
    table = std::make_shared<const RsPointTable>(radius_m);
    if (tables.size() >= kRsTablesKept) tables.erase(tables.begin());
  }
  tables.push_back(table);
  return table;
}

}  // namespace

struct HybridAStar::Impl {
  const World& world;
  Box2 region;              // the part of the map searched (race_region)
  double cell_m;            // its raster: p.xy_resolution_m, coarser on large regions
  WallClearance footprint;  // radius = footprint margin, used for rectangles
  WallClearance disc;       // radius = half the car's width, for the 2D heuristic
  GradeMap grades;          // ground steeper than the car's max_grade is as closed as a wall
  GradeMap faces;           // and, for the heuristic, the faces of steps
  FreeSpaceGrid grid;
  // Cells where the footprint is free at every heading and every point: a sufficient test
  // that spares the exact rectangle test in open space (see roomy_radius_m).
  WallClearance roomy_walls;
  FreeSpaceGrid roomy;
  // Cached goal-distance field.
  GroundPoint field_goal{NAN, NAN};
  double field_radius = -1;
  std::vector<double> field;
  std::shared_ptr<const RsPointTable> rs_table;  // the Reeds–Shepp part of the heuristic
  CarUnderbody car_body;
  // Over a heightfield: the underside's clearance per body bin (body_clearance_m).
  mutable std::unordered_map<std::int64_t, double> body_bins;

  Impl(const World& w, const CarShape& car, const HybridAStarParams& p)
      : world(w),
        region(race_region(w)),
        cell_m(raster_cell_m(region, p.xy_resolution_m, kMaxGridCellsPerSide)),
        footprint(w, p.footprint_margin_m),
        disc(w, car.width_m / 2),
        grades(w, cell_m, kGradeBaselineM),
        faces(w, cell_m, kFaceBaselineM),
        grid(w, disc, cell_m, region),
        roomy_walls(w, roomy_radius_m(car, p, cell_m)),
        roomy(w, roomy_walls, cell_m, region),
        rs_table(rs_point_table(car.min_turn_radius_m())),
        car_body(car.underbody) {
    if (w.has_heightfield)
      grid.block([&](const GroundPoint& q) {
        return grades.grade(q) > car.max_grade || faces.grade(q) > kMaxFaceGrade ||
               chassis_blocked_at_every_heading(w, car.underbody, q, p.min_body_clearance_m, kBodyBlockHeadings);
      });
  }

  /// The underside's clearance (chassis_fit) at the centre of p's body bin, or minus infinity
  /// where a wheel would be compressed past its travel; fitted once per bin.
  double body_clearance_m(const Pose2& p) const {
    const double bin_rad = 2 * M_PI / kBodyHeadings;
    const auto ix = static_cast<std::int64_t>(std::floor((p.x_m - region.min_m.x()) / kBodyBinM));
    const auto iz = static_cast<std::int64_t>(std::floor((p.z_m - region.min_m.y()) / kBodyBinM));
    const auto ih = static_cast<std::int64_t>(std::lround(wrap_angle(p.heading_rad) / bin_rad)) % kBodyHeadings;
    const std::int64_t key = ((ix * kKeyRowStride + iz) * kBodyHeadings) + (ih + kBodyHeadings) % kBodyHeadings;
    if (auto it = body_bins.find(key); it != body_bins.end()) return it->second;
    const Pose2 centre{region.min_m.x() + (ix + 0.5) * kBodyBinM, region.min_m.y() + (iz + 0.5) * kBodyBinM,
                       ih * bin_rad};
    const ChassisFit fit = chassis_fit(world, car_body, centre);
    const double clear =
        fit.compression_m > car_body.suspension_travel_m ? -std::numeric_limits<double>::infinity() : fit.clearance_m;
    body_bins.emplace(key, clear);
    return clear;
  }

  /// A body centre with at least this clearance anywhere in its cell holds the footprint
  /// rectangle, inflated by the margin on every side, at any heading: the rectangle's half
  /// diagonal plus half the cell's diagonal.
  static double roomy_radius_m(const CarShape& car, const HybridAStarParams& p, double cell_m) {
    return std::hypot(car.length_m / 2 + p.footprint_margin_m, car.width_m / 2 + p.footprint_margin_m) +
           cell_m * M_SQRT1_2 + kRoomySlackM;
  }

  /// True only where the footprint is certainly free (false says nothing).
  bool surely_free(const GroundPoint& centre) const {
    int ix, iz;
    return roomy.cell_of(centre, &ix, &iz) && roomy.free(ix, iz);
  }

  void prepare_goal(const GoalDisc& goal) {
    if (goal.centre_m == field_goal && goal.radius_m == field_radius) return;
    field = grid.distance_to_goal(goal.centre_m, goal.radius_m);
    field_goal = goal.centre_m;
    field_radius = goal.radius_m;
  }

  double grid_distance(const Pose2& p) const {
    int ix, iz;
    if (!grid.cell_of({p.x_m, p.z_m}, &ix, &iz)) return std::numeric_limits<double>::infinity();
    return field[static_cast<std::size_t>(ix) * grid.nz() + iz];
  }

  /// `ahead`: the unit vector of p's heading.
  double heuristic(const Pose2& p, const GroundPoint& ahead, const GoalDisc& goal) const {
    const double d2 = grid_distance(p);
    const double dx = goal.centre_m.x() - p.x_m, dz = goal.centre_m.y() - p.z_m;
    const double c = ahead.x(), s = ahead.y();
    const double rs = rs_table->at(c * dx + s * dz, -s * dx + c * dz) - goal.radius_m;
    return std::max({d2, rs, 0.0});
  }
};

HybridAStar::HybridAStar(const World& world, const CarShape& car, const HybridAStarParams& params)
    : car_(car), params_(params), impl_(std::make_unique<Impl>(world, car, params)) {}

HybridAStar::~HybridAStar() = default;

GroundPoint HybridAStar::centre_of(const Pose2& p) const { return centre_of(p, ahead_of(p.heading_rad)); }

GroundPoint HybridAStar::centre_of(const Pose2& p, const GroundPoint& ahead) const {
  return {p.x_m + car_.rear_axle_to_centre_m * ahead.x(), p.z_m + car_.rear_axle_to_centre_m * ahead.y()};
}

bool HybridAStar::pose_free(const Pose2& p) const { return pose_free(p, ahead_of(p.heading_rad)); }

bool HybridAStar::pose_free(const Pose2& p, const GroundPoint& ahead) const {
  const GroundPoint centre = centre_of(p, ahead);
  if (impl_->world.has_heightfield) {
    // The ground under both axles and the centre within the car's grade limit.
    const GroundPoint rear(p.x_m, p.z_m);
    for (const GroundPoint& q : {rear, centre, GroundPoint(rear + car_.wheelbase_m * ahead)})
      if (impl_->grades.grade(q) > car_.max_grade) return false;
    if (!body_clear(p)) return false;
  }
  return impl_->surely_free(centre) ||
         impl_->footprint.rectangle_free(centre, ahead, car_.length_m / 2, car_.width_m / 2);
}

bool HybridAStar::body_clear(const Pose2& p) const {
  return impl_->body_clearance_m(p) >= params_.min_body_clearance_m;
}

/// One search from a start to a goal disc: nodes, open list and the best node per bin.
struct HybridAStar::Search {
  using Entry = std::tuple<double, long, int>;  // f, insertion order (deterministic ties), node

  const HybridAStar& planner;
  Impl& impl;
  const HybridAStarParams& P;
  const Pose2 start;
  const GoalDisc& goal;
  const double kappa_max;
  const double heading_bin;
  const int steps_per_primitive;
  // steps[(dir_index * kSteers + steer) * steps_per_primitive + m - 1]: the m-th step of that
  // primitive, dir_index 0 forward and 1 reverse.
  std::vector<LocalStep> steps;
  HybridAStarResult res;
  std::vector<Node> nodes;
  std::unordered_map<std::int64_t, int> best_in_bin;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  long pushes = 0;
  std::vector<CarPathPoint> tail;

  Search(const HybridAStar& h, const Pose2& s, const GoalDisc& g)
      : planner(h),
        impl(*h.impl_),
        P(h.params_),
        start(s),
        goal(g),
        kappa_max(std::tan(h.car_.max_steer_rad) / h.car_.wheelbase_m),
        heading_bin(2 * M_PI / P.headings),
        steps_per_primitive(static_cast<int>(std::ceil(P.primitive_length_m / kSubstepM))) {
    for (int dir : {1, -1})
      for (double steer : kSteerFractions)
        for (int m = 1; m <= steps_per_primitive; ++m)
          steps.push_back(local_step(steer * kappa_max, dir * P.primitive_length_m * m / steps_per_primitive));
  }

  const LocalStep* primitive(int dir, int si) const {
    return &steps[static_cast<std::size_t>(((dir > 0 ? 0 : 1) * kSteers + si) * steps_per_primitive)];
  }

  /// The pose's bin: P.xy_resolution_m cells over the race region (however coarse the heuristic's
  /// raster is), P.headings headings.
  std::int64_t key_of(const Pose2& p) const {
    const auto ix = static_cast<std::int64_t>(std::floor((p.x_m - impl.region.min_m.x()) / P.xy_resolution_m));
    const auto iz = static_cast<std::int64_t>(std::floor((p.z_m - impl.region.min_m.y()) / P.xy_resolution_m));
    const int nh = P.headings;
    int ih = static_cast<int>(std::floor((p.heading_rad + M_PI) / heading_bin)) % nh;
    if (ih < 0) ih += nh;
    return (ix * kKeyRowStride + iz) * nh + ih;
  }

  /// Finishes a path: the chain of nodes, then `tail` (already checked) to the goal region.
  void build(int last, const std::vector<CarPathPoint>& rest) {
    std::vector<int> chain;
    for (int v = last; v >= 0; v = nodes[v].parent) chain.push_back(v);
    std::reverse(chain.begin(), chain.end());
    std::vector<CarPathPoint> path{{start, chain.size() > 1 ? nodes[chain[1]].direction : 1}};
    for (std::size_t k = 1; k < chain.size(); ++k) {
      const Node& n = nodes[chain[k]];
      const Node& from = nodes[chain[k - 1]];
      const LocalStep* prim = primitive(n.direction, n.steer);
      for (int m = 0; m < steps_per_primitive; ++m)
        path.push_back({drive(from.pose, from.ahead, prim[m]).pose, n.direction});
      path.back().pose = n.pose;
    }
    path.insert(path.end(), rest.begin(), rest.end());
    res.path = std::move(path);
    res.length_m = 0;
    for (std::size_t k = 1; k < res.path.size(); ++k)
      res.length_m +=
          std::hypot(res.path[k].pose.x_m - res.path[k - 1].pose.x_m, res.path[k].pose.z_m - res.path[k - 1].pose.z_m);
  }

  /// Reeds–Shepp shot from `p` to the goal centre, heading along the line to it; cut where it
  /// enters the goal region. False when it hits a wall (or reverses where that is not allowed).
  bool shoot(const Pose2& p) {
    const double toward = std::atan2(goal.centre_m.y() - p.z_m, goal.centre_m.x() - p.x_m);
    const ReedsSheppPath rs =
        reeds_shepp_shortest(p, {goal.centre_m.x(), goal.centre_m.y(), toward}, planner.car_.min_turn_radius_m());
    tail.clear();
    bool first = true, reached = false;
    // Sampled only as far as the first pose that fails.
    reeds_shepp_visit(p, rs, kSubstepM, [&](const Pose2& q, int dir) {
      if (std::exchange(first, false)) return true;  // p itself
      if (!P.allow_reverse && dir < 0) return false;
      const GroundPoint ahead = ahead_of(q.heading_rad);  // once for both tests
      if (!planner.pose_free(q, ahead)) return false;
      tail.push_back({q, dir});
      reached = goal.contains(planner.centre_of(q, ahead));
      return !reached;
    });
    return reached;
  }

  /// Cost of one primitive from `cur` to `q`: length, reverse and steering penalties, cusps,
  /// climbing.
  double primitive_cost(const Node& cur, const Pose2& q, int dir, int si) const {
    double cost = P.primitive_length_m * (dir < 0 ? P.reverse_penalty : 1.0) *
                  (1 + P.steer_penalty * std::abs(kSteerFractions[si]) +
                   P.steer_change_penalty * std::abs(kSteerFractions[si] - kSteerFractions[cur.steer]));
    if (cur.parent >= 0 && dir != cur.direction) cost += P.direction_change_penalty_m;
    if (impl.world.has_heightfield) {
      const double rise =
          ground_height_m(impl.world, planner.centre_of(q)) - ground_height_m(impl.world, planner.centre_of(cur.pose));
      cost += P.climb_cost_per_m * std::max(0.0, rise);
      const double used = 1 - impl.body_clearance_m(q) / impl.car_body.rest_clearance_m;
      const double rough = std::clamp((used - P.rough_free_share) / (1 - P.rough_free_share), 0.0, 1.0);
      cost += P.rough_cost_per_m * P.primitive_length_m * rough;
    }
    return cost;
  }

  /// Pushes the successor of node `id` by one primitive, unless it hits a wall or its bin
  /// already holds a node at least as cheap.
  void expand(int id, const Node& cur, int dir, int si) {
    const LocalStep* prim = primitive(dir, si);
    OrientedPose o{cur.pose, cur.ahead};
    bool ok = true;
    for (int m = 0; m < steps_per_primitive && ok; ++m) {
      o = drive(cur.pose, cur.ahead, prim[m]);
      ok = planner.pose_free(o.pose, o.ahead);
    }
    if (!ok) return;
    const Pose2& q = o.pose;
    const double g = cur.g + primitive_cost(cur, q, dir, si);
    const std::int64_t key = key_of(q);
    auto it = best_in_bin.find(key);
    if (it != best_in_bin.end()) {
      const Node& other = nodes[it->second];
      if (other.closed || other.g <= g + kCostTie) return;
    }
    const double hq = impl.heuristic(q, o.ahead, goal);
    if (!std::isfinite(hq)) return;
    const int nid = static_cast<int>(nodes.size());
    nodes.push_back({q, o.ahead, g, id, dir, si, false});
    if (it != best_in_bin.end()) {
      nodes[it->second].closed = true;  // superseded
      it->second = nid;
    } else {
      best_in_bin.emplace(key, nid);
    }
    open.push({g + P.heuristic_weight * hq, pushes++, nid});
  }

  /// Says where the search was stopped: the explored pose nearest the goal, and where the first
  /// of its successors that the underside stopped would meet the ground.
  void describe_failure(int nearest) {
    const Node& n = nodes[nearest];
    res.nearest_m = planner.centre_of(n.pose, n.ahead);
    if (!impl.world.has_heightfield) return;
    for (int dir : {1, -1})
      for (int si = 0; si < kSteers; ++si) {
        const LocalStep* prim = primitive(dir, si);
        for (int m = 0; m < steps_per_primitive; ++m) {
          const OrientedPose o = drive(n.pose, n.ahead, prim[m]);
          if (planner.body_clear(o.pose)) continue;
          res.grounded_m = chassis_fit(impl.world, impl.car_body, o.pose).lowest_m;
          return;
        }
      }
  }

  /// Best-first expansion until the goal, a shot into it, the budget, or an empty open list.
  PlannerStatus run() {
    PlannerStatus st = search();
    if (st != PlannerStatus::kExactSolution && nearest >= 0) describe_failure(nearest);
    return st;
  }

  int nearest = -1;  // the closed node with the least heuristic
  double nearest_h = std::numeric_limits<double>::infinity();

  PlannerStatus search() {
    nodes.reserve(kInitialNodes);
    const GroundPoint start_ahead = ahead_of(start.heading_rad);
    nodes.push_back({start, start_ahead, 0.0, -1, 1, kStartSteer, false});
    best_in_bin[key_of(start)] = 0;
    open.push({P.heuristic_weight * impl.heuristic(start, start_ahead, goal), pushes++, 0});
    while (!open.empty()) {
      const auto [f, order, id] = open.top();
      open.pop();
      (void)order;
      if (nodes[id].closed) continue;
      nodes[id].closed = true;
      const Node cur = nodes[id];
      if (const double h = (f - cur.g) / P.heuristic_weight; h < nearest_h) nearest_h = h, nearest = id;
      if (++res.expansions > P.max_expansions) return PlannerStatus::kBudgetSpent;
      if (goal.contains(planner.centre_of(cur.pose, cur.ahead))) {
        build(id, {});
        return PlannerStatus::kExactSolution;
      }
      // Analytic expansion, more often as the goal gets near.
      const double h = (f - cur.g) / P.heuristic_weight;
      const long every = std::clamp(static_cast<long>(h / kShotSpacingM), 1L, kMaxShotEvery);
      if (res.expansions % every == 0 && shoot(cur.pose)) {
        build(id, tail);
        return PlannerStatus::kExactSolution;
      }
      for (int dir : {1, -1}) {
        if (dir < 0 && !P.allow_reverse) continue;
        for (int si = 0; si < kSteers; ++si) expand(id, cur, dir, si);
      }
    }
    return PlannerStatus::kNoSolution;  // every bin the car can reach was closed
  }
};

HybridAStarResult HybridAStar::stopped_short(const Pose2& start, const GoalDisc& goal) const {
  HybridAStarResult res;
  const FreeSpaceGrid& grid = impl_->grid;
  // The cells the start reaches: those at a finite distance from it.
  const std::vector<double> from_start = grid.distance_to_goal(centre_of(start), grid.resolution_m());
  double best_m = std::numeric_limits<double>::infinity();
  for (int ix = 0; ix < grid.nx(); ++ix)
    for (int iz = 0; iz < grid.nz(); ++iz)
      if (std::isfinite(from_start[static_cast<std::size_t>(ix) * grid.nz() + iz]))
        if (const double d = (grid.centre(ix, iz) - goal.centre_m).norm(); d < best_m)
          best_m = d, res.nearest_m = grid.centre(ix, iz);
  if (!impl_->world.has_heightfield || !res.nearest_m.allFinite()) return res;
  // Headed for the goal from there, the first place the underside comes down on the ground.
  const GroundPoint toward = (goal.centre_m - res.nearest_m).normalized();
  const double heading = std::atan2(toward.y(), toward.x());
  for (double s = 0; s <= best_m; s += kSubstepM) {
    const GroundPoint c = res.nearest_m + s * toward;
    const Pose2 rear{c.x() - car_.rear_axle_to_centre_m * toward.x(), c.y() - car_.rear_axle_to_centre_m * toward.y(),
                     heading};
    if (body_clear(rear)) continue;
    res.grounded_m = chassis_fit(impl_->world, car_.underbody, rear).lowest_m;
    break;
  }
  return res;
}

HybridAStarResult HybridAStar::solve(const Pose2& start, const GoalDisc& goal) {
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](HybridAStarResult res, PlannerStatus st) {
    res.status = st;
    res.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  };
  if (!pose_free(start)) return finish({}, PlannerStatus::kInvalidStart);
  impl_->prepare_goal(goal);
  if (!std::isfinite(impl_->grid_distance(start)))
    return finish(stopped_short(start, goal), PlannerStatus::kInvalidGoal);
  Search search(*this, start, goal);
  const PlannerStatus st = search.run();
  return finish(std::move(search.res), st);
}

}  // namespace vehsim
