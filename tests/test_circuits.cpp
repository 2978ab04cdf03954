// Circuits raced for laps: the closed racing lines, the barriers in the physics, both built-in
// racers' laps, and the refusal of a track too narrow for the vehicle.
#include "test_util.hpp"
#include "track_util.hpp"
#include "vehsim/core/error.hpp"
#include "vehsim/planners/closed_line.hpp"
#include "vehsim/racers/builtin.hpp"
#include "vehsim/sim/race_io.hpp"
#include "vehsim/worlds/clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <numeric>

namespace {

using vehsim::GroundPoint;
using vehsim::Path2;
using vehsim::Track;
using vehsim::World;

std::shared_ptr<const Track> oval_track(double width_m = 6) {
  return std::make_shared<const Track>(
      vehsim::parse_tum_track(vehsim::test::track_text(vehsim::test::oval, 200, width_m, width_m), "oval.csv"));
}

std::shared_ptr<const Track> shipped(const std::string& name) {
  return std::make_shared<const Track>(vehsim::load_tum_track(vehsim::test::circuit_path(name + ".csv")));
}

/// Least distance from any point of `line` (closed) to any barrier of the track.
double least_barrier_distance_m(const Track& t, const Path2& line) {
  double least = INFINITY;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const GroundPoint &a = line[i], &b = line[(i + 1) % line.size()];
    for (const vehsim::TrackBarrier& w : t.barriers)
      least = std::min({least, std::sqrt(vehsim::distance_sq_point_segment(a, w.a_m, w.b_m)),
                        std::sqrt(vehsim::distance_sq_point_segment(w.a_m, a, b))});
  }
  return least;
}

/// Turn (radians) and curvature (1/m) at each point of a closed line, from its neighbours.
struct Bends {
  std::vector<double> turn_rad, curvature_per_m;
};
Bends bends(const Path2& p) {
  Bends out;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const GroundPoint a = p[i] - p[(i + n - 1) % n], b = p[(i + 1) % n] - p[i];
    const double turn = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
    out.turn_rad.push_back(turn);
    out.curvature_per_m.push_back(turn / (0.5 * (a.norm() + b.norm())));
  }
  return out;
}

void expect_line_closes_smoothly_inside(const Track& t, double reach_m, const std::string& what) {
  SCOPED_TRACE(what);
  const vehsim::MinCurvatureLine opt = vehsim::min_curvature_line(vehsim::track_corridor(t, reach_m));
  EXPECT_TRUE(opt.converged) << opt.steps << " steps";
  const Path2 loop = vehsim::circuit_loop(t, {}, reach_m, 1.0);
  ASSERT_GT(loop.size(), 100u);
  EXPECT_LT((loop.front() - t.points[0].centre_m).norm(), 1e-9) << "the line starts on the start";
  // Position: the closing gap is a sample spacing like the others.
  double longest_gap = 0;
  for (std::size_t i = 1; i < loop.size(); ++i) longest_gap = std::max(longest_gap, (loop[i] - loop[i - 1]).norm());
  EXPECT_LE((loop.front() - loop.back()).norm(), 1.001 * longest_gap);
  // Heading and curvature: no kink or jump at the start that the line has nowhere else.
  const Bends b = bends(loop);
  const std::size_t n = loop.size();
  double turn_elsewhere = 0, jump_elsewhere = 0;
  for (std::size_t i = 2; i + 2 < n; ++i) {
    turn_elsewhere = std::max(turn_elsewhere, std::abs(b.turn_rad[i]));
    jump_elsewhere = std::max(jump_elsewhere, std::abs(b.curvature_per_m[i + 1] - b.curvature_per_m[i]));
  }
  for (const std::size_t i : {n - 1, std::size_t{0}, std::size_t{1}}) {
    EXPECT_LE(std::abs(b.turn_rad[i]), turn_elsewhere);
    EXPECT_LE(std::abs(b.curvature_per_m[(i + 1) % n] - b.curvature_per_m[i]), jump_elsewhere);
  }
  // Inside the track with the reach everywhere: at its optimised points exactly; between them
  // the spline and the edges' chords may come a few centimetres closer.
  EXPECT_GE(least_barrier_distance_m(t, loop), reach_m - 0.1);
}

TEST(Circuits, ClosedRacingLinesAreContinuousThroughTheStartAndInsideTheTrackWithTheVehiclesReach) {
  expect_line_closes_smoothly_inside(*oval_track(), 2.0, "oval");
  for (const char* name : {"Monza", "Suzuka", "Norisring"})
    expect_line_closes_smoothly_inside(*shipped(name), 1.8, name);
}

TEST(Circuits, TheMinimumCurvatureLineOfAnOvalRunsTheStraightsAndUsesTheWidthInTheBends) {
  const auto track = oval_track();
  const Track& t = *track;
  const vehsim::MinCurvatureLine line = vehsim::min_curvature_line(vehsim::track_corridor(t, 1.0));
  ASSERT_TRUE(line.converged);
  double least = INFINITY, most = -INFINITY;
  for (const double a : line.offset_m) least = std::min(least, a), most = std::max(most, a);
  // It swings out to the edges before the bends and cuts to the apex inside them.
  EXPECT_NEAR(least, -5.0, 1e-6);
  EXPECT_NEAR(most, 5.0, 1e-6);
  // It turns no tighter than the tightest circle the corridor holds at the bend's apex
  // (radius 45 m, on the inside edge).
  const Bends b = bends(line.points);
  for (std::size_t i = 0; i < b.curvature_per_m.size(); ++i)
    EXPECT_LE(std::abs(b.curvature_per_m[i]), 1.0 / 45 + 1e-3) << i << " " << line.points[i].transpose();
}

/// Laps, each counted, adding up to the race time; the flying laps faster than the standing one.
void expect_laps(const vehsim::RaceResult& r, int laps) {
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.laps, laps);
  ASSERT_EQ(r.lap_times_s.size(), static_cast<std::size_t>(laps));
  EXPECT_NEAR(std::accumulate(r.lap_times_s.begin(), r.lap_times_s.end(), 0.0), r.race_time_s, 1e-9);
  for (std::size_t k = 1; k < r.lap_times_s.size(); ++k) EXPECT_LT(r.lap_times_s[k], r.lap_times_s[0]);
  EXPECT_EQ(*r.best_lap_s(), *std::min_element(r.lap_times_s.begin(), r.lap_times_s.end()));
  for (const double t : r.lap_times_s)
    EXPECT_EQ(t, vehsim::rules::time_after(std::lround(t * vehsim::rules::kStepHz))) << "a lap is whole steps";
  ASSERT_TRUE(r.lower_bound_s.has_value());  // the laps' bound, which no race beats
  EXPECT_GT(*r.lower_bound_s, 0);
  EXPECT_LE(*r.lower_bound_s, r.race_time_s);
}

TEST(Circuits, BothRacersFinishTheirLapsOnAnOvalWithoutTouchingABarrier) {
  const World w = vehsim::circuit_world(oval_track(), 3);
  for (const auto& racer : {vehsim::make_drone_racer(), vehsim::make_car_racer()}) {
    SCOPED_TRACE(racer->name());
    const vehsim::RaceResult r = vehsim::run_race(w, *racer, {});
    expect_laps(r, 3);
    // The speed profile is periodic after the standing lap: the flying laps repeat in Bullet to
    // a few steps.
    EXPECT_NEAR(r.lap_times_s[2], r.lap_times_s[1], 5 * vehsim::rules::kStepS);
    // The race's JSON carries the laps, and reads back as they were.
    const vehsim::RaceResult back = vehsim::parse_summary_json(vehsim::summary_json(r), "summary.json");
    EXPECT_EQ(back.laps, 3);
    EXPECT_EQ(back.lap_times_s, r.lap_times_s);
  }
}

TEST(Circuits, BothRacersRaceSuzukaAcrossItsCrossingWithoutTouchingABarrier) {
  const World w = vehsim::circuit_world(shipped("Suzuka"), 1);
  for (const auto& racer : {vehsim::make_drone_racer(), vehsim::make_car_racer()}) {
    SCOPED_TRACE(racer->name());
    expect_laps(vehsim::run_race(w, *racer, {}), 1);
  }
}

TEST(Circuits, TheBarriersStopACarThatDrivesStraightOnIntoTheBend) {
  const World w = vehsim::circuit_world(oval_track(), 1);
  const auto car = vehsim::make_car_racer();
  vehsim::Simulation sim(w, car->vehicle(), {true, 10.0, false, 0});
  double farthest = 0;
  while (!sim.done()) {
    const vehsim::Observation& o = sim.step(vehsim::CarCommand{0, 1, 0, 0});
    if (o.position_m.x() > 100) farthest = std::max(farthest, std::hypot(o.position_m.x() - 100, o.position_m.z()));
  }
  const vehsim::RaceResult r = sim.take_result();
  EXPECT_GT(r.collisions, 0);
  EXPECT_LT(farthest, 56 + 1.0) << "the outer barrier stands 56 m from the bend's centre";
  EXPECT_TRUE(r.lap_times_s.empty());
}

TEST(Circuits, ATrackNarrowerThanTheVehicleIsRefusedNamingTheRowAndWhere) {
  std::string text = vehsim::test::track_text(vehsim::test::oval, 200, 6, 6);
  // The 31st point (file line 32, after the header) is 3 m wide: room for the car (2 m across),
  // not the drone (5.4 m).
  std::size_t at = 0;
  for (int line = 1; line < 32; ++line) at = text.find('\n', at) + 1;
  const std::size_t end = text.find('\n', at);
  const std::string row = text.substr(at, end - at);
  const std::size_t comma = row.find(',', row.find(',') + 1);
  text.replace(at, end - at, row.substr(0, comma) + ",1.5,1.5");
  const World w = vehsim::circuit_world(std::make_shared<const Track>(vehsim::parse_tum_track(text, "narrow.csv")), 1);
  EXPECT_TRUE(
      vehsim::test::refused_saying(vehsim::test::refusal([&] { vehsim::run_race(w, *vehsim::make_drone_racer(), {}); }),
                                   {"narrow.csv", "row 32", "narrower than the drone"}));
  EXPECT_NO_THROW(vehsim::make_car_racer()->check(w));
}

/// A circuit world file over the oval (10 m either side) with `walls` (JSON) on it.
World oval_with_walls(const std::string& name, const std::string& walls) {
  const auto dir = vehsim::test::scratch_dir("circuit_walls");
  vehsim::test::write_file(dir, "oval.csv", vehsim::test::track_text(vehsim::test::oval, 200, 10, 10));
  return vehsim::load_world(
      vehsim::test::write_file(dir, name + ".json", R"({"track": "oval.csv", "laps": 2, "walls": )" + walls + "}"));
}

TEST(Circuits, WallsOnTheTrackStandInBulletAndBothRacersPassThemClean) {
  // The outer 8 m of the back straight's 20 are walled off over 20 m (it runs along z = 50).
  const World w = oval_with_walls("chicane", R"([{"x_low": 40, "x_high": 60, "z_low": 52, "z_high": 61}])");
  ASSERT_EQ(w.walls.size(), 1u);
  for (const auto& racer : {vehsim::make_drone_racer(), vehsim::make_car_racer()}) {
    SCOPED_TRACE(racer->name());
    const vehsim::RaceResult r = vehsim::run_race(w, *racer, {});
    expect_laps(r, 2);
    for (const vehsim::StepRecord& st : r.steps) {  // past the wall on the open side
      if (st.p_m.x() > 40 && st.p_m.x() < 60 && st.p_m.z() > 0) {
        EXPECT_LT(st.p_m.z(), 52);
      }
    }
  }
  // Without the wall the car's line takes the outside there.
  const World open = oval_with_walls("open", "[]");
  const vehsim::RaceResult free = vehsim::run_race(open, *vehsim::make_car_racer(), {});
  double outermost = 0;
  for (const vehsim::StepRecord& st : free.steps)
    if (st.p_m.x() > 40 && st.p_m.x() < 60 && st.p_m.z() > 0) outermost = std::max(outermost, st.p_m.z());
  EXPECT_GT(outermost, 52);
}

TEST(Circuits, WallsThatCloseTheTrackOrStandOnTheStartAreRefusedNamingTheWall) {
  const World closed = oval_with_walls("closed", R"([{"x_low": 1, "x_high": 2, "z_low": 80, "z_high": 90},
                                                     {"x_low": 40, "x_high": 41, "z_low": 30, "z_high": 70}])");
  EXPECT_TRUE(vehsim::test::refused_saying(
      vehsim::test::refusal([&] { vehsim::run_race(closed, *vehsim::make_car_racer(), {}); }),
      {"closed.json: field 'walls[1]'", "no way across"}));
  const World start = oval_with_walls("start", R"([{"x_low": 49, "x_high": 51, "z_low": -51, "z_high": -49}])");
  EXPECT_THROW(vehsim::run_race(start, *vehsim::make_drone_racer(), {}), vehsim::InputError);
}

TEST(Circuits, LapsOutsideTheirRangeAreRefusedNamingTheTrack) {
  for (const int laps : {0, -1, vehsim::kMaxLaps + 1}) {
    EXPECT_THROW(vehsim::circuit_world(oval_track(), laps), vehsim::InputError) << laps;
  }
  // Monza's 5.8 km at the give-up speed fills the hour in 6 laps.
  EXPECT_NO_THROW(vehsim::circuit_world(shipped("Monza"), 6));
  EXPECT_THROW(vehsim::circuit_world(shipped("Monza"), 7), vehsim::InputError);
}

}  // namespace
