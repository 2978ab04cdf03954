// Circuits in the TUM racetrack database's format: parsing and its refusals, the track's
// handedness, and lap timing (laps counted only forward, through every sector in order).
#include "test_util.hpp"
#include "track_util.hpp"
#include "vehsim/core/error.hpp"
#include "vehsim/worlds/track.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace {

using vehsim::GroundPoint;
using vehsim::LapCounter;
using vehsim::Track;
using vehsim::test::eight;
using vehsim::test::oval;
using vehsim::test::track_text;

/// Positions along the track's centre line every `step_m`, from arc length `from_m` to `to_m`
/// (backward when to < from).
std::vector<GroundPoint> along(const Track& t, double from_m, double to_m, double step_m) {
  std::vector<double> at(t.points.size() + 1, 0);
  for (std::size_t i = 0; i < t.points.size(); ++i)
    at[i + 1] = at[i] + (t.points[(i + 1) % t.points.size()].centre_m - t.points[i].centre_m).norm();
  auto point = [&](double s) {
    s = std::fmod(std::fmod(s, t.length_m) + t.length_m, t.length_m);
    const std::size_t i = std::upper_bound(at.begin(), at.end(), s) - at.begin() - 1;
    const GroundPoint a = t.points[i].centre_m, b = t.points[(i + 1) % t.points.size()].centre_m;
    return GroundPoint(a + (b - a) * ((s - at[i]) / (at[i + 1] - at[i])));
  };
  std::vector<GroundPoint> out;
  const int steps = static_cast<int>(std::floor(std::abs(to_m - from_m) / step_m));
  for (int k = 0; k <= steps; ++k) out.push_back(point(from_m + (to_m > from_m ? 1 : -1) * k * step_m));
  return out;
}

/// Feeds the positions to `laps` as steps of 0.02 s, after `t0` steps; returns the step count.
int drive(LapCounter& laps, const std::vector<GroundPoint>& path, int t0 = 0) {
  int k = t0;
  for (std::size_t i = 1; i < path.size(); ++i) laps.step(path[i - 1], path[i], ++k * 0.02);
  return k;
}

TEST(Track, AnOvalKeepsItsLengthItsHandednessAndGatesInOrder) {
  const Track t = vehsim::parse_tum_track(track_text(oval, 800, 4, 6), "oval.csv");
  EXPECT_EQ(t.name, "oval");
  EXPECT_NEAR(t.length_m, 200 + 2 * M_PI * 50, 0.1);
  // Counter-clockwise: the left edge is inside, toward the centre (50, 0).
  const GroundPoint centre(50, 0);
  EXPECT_LT((t.left_edge(0) - centre).norm(), (t.right_edge(0) - centre).norm());
  EXPECT_NEAR((t.left_edge(0) - t.points[0].centre_m).norm(), 6, 1e-9);
  EXPECT_NEAR((t.right_edge(0) - t.points[0].centre_m).norm(), 4, 1e-9);
  ASSERT_GE(t.gates.size(), 3u);  // the start/finish line and at least two sectors
  EXPECT_EQ(t.gates[0].point, 0u);
  for (std::size_t g = 1; g < t.gates.size(); ++g) EXPECT_GT(t.gates[g].at_m, t.gates[g - 1].at_m);
}

TEST(Track, LapsEndAtTheStepThatCrossesTheLineForward) {
  const Track t = vehsim::parse_tum_track(track_text(oval, 800), "oval.csv");
  LapCounter laps(t);
  const double step_m = 0.4;  // 20 m/s at 0.02 s a step
  drive(laps, along(t, 0, 3 * t.length_m - 1, step_m));
  ASSERT_EQ(laps.laps(), 2u);
  // The first step at or past the line's arc length ends each lap.
  for (int k = 1; k <= 2; ++k)
    EXPECT_NEAR(laps.lap_end_s()[k - 1], std::ceil(k * t.length_m / step_m) * 0.02, 1e-9) << k;
  const std::vector<double> times = laps.lap_times_s();
  EXPECT_NEAR(times[0] + times[1], laps.lap_end_s()[1], 1e-12);
  EXPECT_EQ(laps.next_gate(), 0u);  // the third lap all but done: only the line is left
}

TEST(Track, RockingAcrossTheLineOrDrivingTheWrongWayCountsNoLap) {
  const Track t = vehsim::parse_tum_track(track_text(oval, 800), "oval.csv");
  {
    LapCounter laps(t);  // 30 m on, 40 m back across the line, 50 m on across it again
    int k = drive(laps, along(t, 0, 30, 0.4));
    k = drive(laps, along(t, 30, -10, 0.4), k);
    drive(laps, along(t, -10, 40, 0.4), k);
    EXPECT_EQ(laps.laps(), 0u);
    EXPECT_EQ(laps.next_gate(), 1u);  // back where it started
  }
  {
    LapCounter laps(t);  // a whole lap backward
    drive(laps, along(t, 0, -t.length_m - 20, 0.4));
    EXPECT_EQ(laps.laps(), 0u);
  }
  {
    LapCounter laps(t);  // a lap, then back across the line and over it again: still one lap
    int k = drive(laps, along(t, 0, t.length_m + 5, 0.4));
    k = drive(laps, along(t, t.length_m + 5, t.length_m - 5, 0.4), k);
    drive(laps, along(t, t.length_m - 5, t.length_m + 30, 0.4), k);
    EXPECT_EQ(laps.laps(), 1u);
  }
}

TEST(Track, OnAFigureOfEightARacerThatTurnsTheWrongWayAtTheCrossingGetsNoLap) {
  const Track t = vehsim::parse_tum_track(track_text(eight, 1200, 6, 6), "eight.csv");  // crosses itself: taken
  {
    LapCounter laps(t);
    drive(laps, along(t, 0, t.length_m + 10, 0.4));
    EXPECT_EQ(laps.laps(), 1u);
  }
  // Round the right lobe only: from the start to the crossing (a quarter of the way), then on
  // the right lobe's other stretch (three quarters of the way) back to the start, three times.
  LapCounter laps(t);
  int k = 0;
  for (int round = 0; round < 3; ++round) {
    k = drive(laps, along(t, 0, t.length_m / 4, 0.4), k);
    k = drive(laps, along(t, 3 * t.length_m / 4, t.length_m + 10, 0.4), k);
  }
  EXPECT_EQ(laps.laps(), 0u);
}

/// The one-line InputError that parsing `text` gives.
std::string refusal(const std::string& text) {
  try {
    vehsim::parse_tum_track(text, "bad.csv");
  } catch (const vehsim::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find("bad.csv"), std::string::npos) << what;
    return what;
  }
  ADD_FAILURE() << "taken";
  return "";
}

TEST(Track, BadTracksAreRefusedInOneLineNamingTheRow) {
  const std::string good = track_text(oval, 100);
  EXPECT_NE(refusal(good + "1,2,3\n").find("row 102"), std::string::npos);
  EXPECT_NE(refusal(good + "1,2,x,4\n").find("four numbers"), std::string::npos);
  EXPECT_NE(refusal("0,0,5,5\n10,0,5,5\n").find("at least 4 points"), std::string::npos);
  std::string negative = good;
  negative.replace(negative.find(",5.000,5.000\n"), 13, ",-1.000,5.000\n");
  EXPECT_NE(refusal(negative).find("w_tr_right_m must be above 0"), std::string::npos);
  std::string zero = good;
  zero.replace(zero.find(",5.000,5.000\n"), 13, ",5.000,0.000\n");
  EXPECT_NE(refusal(zero).find("w_tr_left_m must be above 0"), std::string::npos);
  std::string wide = good;
  wide.replace(wide.find(",5.000,5.000\n"), 13, ",5.000,150.000\n");
  EXPECT_NE(refusal(wide).find("w_tr_left_m is over 100 m"), std::string::npos);
  EXPECT_NE(refusal("0,0,5,5\n50,0,5,5\n50,50,5,5\n2e6,0,5,5\n").find("beyond 1000 km"), std::string::npos);
  EXPECT_NE(refusal("0,0,5,5\n50,0,5,5\n50,200,5,5\n0,50,5,5\n").find("row 3"), std::string::npos);  // 200 m on
  // Open: three quarters of the oval.
  EXPECT_NE(refusal(track_text([](double u) { return oval(0.75 * u); }, 100)).find("open"), std::string::npos);
  // Folded: a hairpin whose two legs are 8 m apart, each 5 m wide to either side.
  auto hairpin = [](double u) {
    const double length = 2 * 300 + 2 * M_PI * 4;
    double s = u * length;
    if (s < 300) return GroundPoint(s, -4);
    s -= 300;
    if (s < M_PI * 4) return GroundPoint(300 + 4 * std::sin(s / 4), -4 * std::cos(s / 4));
    s -= M_PI * 4;
    if (s < 300) return GroundPoint(300 - s, 4);
    s -= 300;
    return GroundPoint(-4 * std::sin(s / 4), 4 * std::cos(s / 4));
  };
  const std::string folded = refusal(track_text(hairpin, 400));
  EXPECT_NE(folded.find("folded onto itself"), std::string::npos) << folded;
  EXPECT_NE(folded.find("row "), std::string::npos) << folded;
  // Folded the same, with one row far wider than the rest.
  std::string one_wide = track_text(hairpin, 400);
  one_wide.replace(one_wide.find(",5.000,5.000\n"), 13, ",30.000,30.000\n");
  EXPECT_NE(refusal(one_wide).find("folded onto itself"), std::string::npos);
  // A line that turns straight back: the points either side of one are in one place.
  EXPECT_NE(refusal("0,0,1,1\n10,0,1,1\n0,0,1,1\n0,10,1,1\n").find("turns straight back"), std::string::npos);
  // The same hairpin 2 m wide to either side is a track.
  EXPECT_NO_THROW(vehsim::parse_tum_track(track_text(hairpin, 400, 2, 2), "narrow.csv"));
}

}  // namespace

namespace {

std::filesystem::path circuits_dir() { return std::filesystem::path(vehsim::test::circuit_path("")); }

TEST(Track, TheShippedCircuitsAreWhatTheirReadmeSays) {
  std::ifstream readme(circuits_dir() / "README.md");
  std::string line;
  int rows = 0;
  while (std::getline(readme, line)) {
    char name[64];
    double length = 0, narrowest = 0;
    std::size_t points = 0;
    if (std::sscanf(line.c_str(), "| %63s | %lf m | %zu | %lf m |", name, &length, &points, &narrowest) != 4) continue;
    const Track t = vehsim::load_tum_track((circuits_dir() / (std::string(name) + ".csv")).string());
    char row[160];
    double least = 1e9;
    for (const vehsim::TrackPoint& p : t.points) least = std::min(least, p.left_m + p.right_m);
    std::snprintf(row, sizeof row, "| %s | %.1f m | %zu | %.1f m |", t.name.c_str(), t.length_m, t.points.size(),
                  least);
    EXPECT_EQ(line.substr(0, std::strlen(row)), row);
    ++rows;
  }
  EXPECT_EQ(rows, 3);
}

TEST(Track, OnSuzukaALapCountsAndTakingTheCrossingToTheOtherStretchDoesNot) {
  const Track t = vehsim::load_tum_track((circuits_dir() / "Suzuka.csv").string());
  {
    LapCounter laps(t);
    drive(laps, along(t, 0, t.length_m + 5, 0.5));
    EXPECT_EQ(laps.laps(), 1u);
  }
  // Where the centre line crosses itself: pieces i and j, far apart along it.
  const std::size_t n = t.points.size();
  std::vector<double> at(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    at[i + 1] = at[i] + (t.points[(i + 1) % n].centre_m - t.points[i].centre_m).norm();
  std::size_t cross_i = 0, cross_j = 0;
  auto meets = [](GroundPoint a, GroundPoint b, GroundPoint c, GroundPoint d) {
    auto o = [](GroundPoint p, GroundPoint q, GroundPoint r) {
      return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
    };
    return o(a, b, c) * o(a, b, d) < 0 && o(c, d, a) * o(c, d, b) < 0;
  };
  for (std::size_t i = 0; i < n && !cross_j; ++i)
    for (std::size_t j = i + 20; j + 1 < n; ++j)
      if (meets(t.points[i].centre_m, t.points[i + 1].centre_m, t.points[j].centre_m, t.points[j + 1].centre_m)) {
        cross_i = i, cross_j = j;
        break;
      }
  ASSERT_GT(cross_j, 0u) << "Suzuka's centre line should cross itself";
  // Up to the crossing, then on along the other stretch from there: the loop between is cut.
  LapCounter laps(t);
  const int k = drive(laps, along(t, 0, at[cross_i], 0.5));
  drive(laps, along(t, at[cross_j], t.length_m + 5, 0.5), k);
  EXPECT_EQ(laps.laps(), 0u);
}

}  // namespace

namespace {

/// How far the points of a line stray outside the track, the widths taken on their sides
/// (`flipped`: the right width on the left).
double outside_m(const Track& t, const std::vector<GroundPoint>& line, bool flipped) {
  double worst = 0;
  for (const GroundPoint& q : line) {
    std::size_t i = 0;
    for (std::size_t k = 1; k < t.points.size(); ++k)
      if ((t.points[k].centre_m - q).squaredNorm() < (t.points[i].centre_m - q).squaredNorm()) i = k;
    const GroundPoint f = t.forward(i);
    const double lateral = (q - t.points[i].centre_m).dot(GroundPoint(-f.y(), f.x()));  // + to the left
    const double left = flipped ? t.points[i].right_m : t.points[i].left_m;
    const double right = flipped ? t.points[i].left_m : t.points[i].right_m;
    worst = std::max({worst, lateral - left, -right - lateral});
  }
  return worst;
}

TEST(Track, ACircuitGivenAsAWorldIsAWorldOfItsLapsNamedByItsFileStartingAlongTheTrack) {
  vehsim::WorldOverrides three_laps;
  three_laps.laps = 3;
  const vehsim::World w = vehsim::load_world((circuits_dir() / "Monza.csv").string(), three_laps);
  ASSERT_TRUE(w.is_circuit());
  EXPECT_EQ(w.name, "Monza");
  EXPECT_EQ(w.laps, 3);
  EXPECT_TRUE(w.walls.empty());
  const GroundPoint f = w.track->forward(0);
  EXPECT_NEAR(std::cos(w.start_heading_rad), f.x(), 1e-12);
  EXPECT_NEAR(std::sin(w.start_heading_rad), f.y(), 1e-12);
  EXPECT_EQ(w.start_ground(), w.track->points[0].centre_m);
  // The shipped world file names the track and its laps; --laps replaces them, the name stays.
  const vehsim::World file = vehsim::load_world((circuits_dir() / "Monza.json").string());
  EXPECT_EQ(file.name, "Monza");
  EXPECT_EQ(file.laps, 2);
  EXPECT_EQ(file.track->points.size(), w.track->points.size());
  EXPECT_EQ(vehsim::load_world((circuits_dir() / "Monza.json").string(), three_laps).laps, 3);
}

TEST(Track, ABadCircuitWorldFileIsRefusedInOneLineNamingTheField) {
  const auto dir = vehsim::test::scratch_dir("circuit_json");
  vehsim::test::write_file(dir, "oval.csv", track_text(oval, 200));
  const std::pair<const char*, const char*> cases[] = {
      {R"({"track": "oval.csv", "laps": 0})", "laps"},
      {R"({"track": "oval.csv", "laps": 1.5})", "laps"},
      {R"({"track": "oval.csv", "walls": 3})", "walls"},
      {R"({"track": "oval.csv", "walls": [{"x_low": 1}]})", "walls[0]"},
      {R"({"track": "oval.csv", "walls": [{"x_low": 2, "x_high": 1, "z_low": 0, "z_high": 1}]})", "walls[0]"},
      {R"({"track": "oval.csv", "pits": []})", "pits"},
      {R"({"track": 3})", "track"},
      {R"({"track": "oval.map"})", "track"},
      {R"({"track": "missing.csv"})", "missing.csv"}};
  for (const auto& [text, field] : cases) {
    const std::string path = vehsim::test::write_file(dir, "w.json", text);
    try {
      vehsim::load_world(path);
      ADD_FAILURE() << text;
    } catch (const vehsim::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << text << ": " << e.what();
    }
  }
  const std::string good = vehsim::test::write_file(dir, "w.json", R"({"track": "oval.csv", "laps": 4})");
  EXPECT_EQ(vehsim::load_world(good).laps, 4);
}

TEST(Track, TheLeastLapIsTheChainOfCrossSectionsInsideTheBarriersNoLongerThanTheInsideLine) {
  // The oval's shortest lap for a disc of radius 2 m keeps 2 m inside its inner edge: two 100 m
  // straights and a circle of radius 50 - 5 + 2 m. The chain of sections every 2.6 m falls short
  // of it by the chords it cuts, under 1%.
  const Track o = vehsim::parse_tum_track(track_text(oval, 200), "oval.csv");
  const double inside_m = 200 + 2 * M_PI * 47;
  const double chain_m = vehsim::least_laps_distance_m(o, 1, 2.0);
  EXPECT_LE(chain_m, inside_m);
  EXPECT_GT(chain_m, 0.99 * inside_m);
  EXPECT_DOUBLE_EQ(vehsim::least_laps_distance_m(o, 3, 2.0), 3 * chain_m);
  // A larger body is held farther from the inner edge: a longer inside line, and chain.
  const double wider_m = vehsim::least_laps_distance_m(o, 1, 3.0);
  EXPECT_GT(wider_m, chain_m);
  EXPECT_LE(wider_m, 200 + 2 * M_PI * 48);
}

TEST(Track, BarriersRunAlongBothEdgesOutwardAndOpenOnlyWhereTheTrackOverlapsItself) {
  const Track o = vehsim::parse_tum_track(track_text(oval, 200), "oval.csv");
  ASSERT_EQ(o.barriers.size(), 2 * o.points.size());  // nothing overlaps on an oval
  // Distance from the oval's centre line: straights along y = +-50 for x in [0, 100], half
  // circles of radius 50 about (0, 0) and (100, 0).
  auto off_centre_m = [](const GroundPoint& p) {
    if (p.x() >= 0 && p.x() <= 100) return std::abs(std::abs(p.y()) - 50);
    return std::abs((p - GroundPoint(p.x() < 0 ? 0 : 100, 0)).norm() - 50);
  };
  for (const vehsim::TrackBarrier& b : o.barriers) {
    const GroundPoint mid = 0.5 * (b.a_m + b.b_m);
    EXPECT_NEAR(off_centre_m(mid), 5, 0.05);                            // 5 m either side, the chord's sag aside
    EXPECT_GT(off_centre_m(mid + 0.1 * b.outward), off_centre_m(mid));  // standing away from the track
  }
  const Track e = vehsim::parse_tum_track(track_text(eight, 400), "eight.csv");
  EXPECT_LT(e.barriers.size(), 2 * e.points.size());
  for (const vehsim::TrackBarrier& b : e.barriers) {
    const GroundPoint mid = 0.5 * (b.a_m + b.b_m);
    EXPECT_GT(mid.norm(), 4.0) << "a barrier stands across the crossing at " << mid.transpose();
  }
}

TEST(Track, TheDatabasesRaceLineLiesInsideEachShippedTrackWithItsWidthsOnTheirSides) {
  double worst_flipped = 0;
  for (const char* name : {"Monza", "Suzuka", "Norisring"}) {
    const Track t = vehsim::load_tum_track((circuits_dir() / (std::string(name) + ".csv")).string());
    std::ifstream in(circuits_dir() / (std::string(name) + "_raceline.csv"));
    std::vector<GroundPoint> line;
    std::string text;
    while (std::getline(in, text)) {
      double x = 0, y = 0;
      if (text[0] != '#' && std::sscanf(text.c_str(), "%lf,%lf", &x, &y) == 2) line.emplace_back(x, y);
    }
    ASSERT_GT(line.size(), 100u) << name;
    EXPECT_LT(outside_m(t, line, false), 0.05) << name;  // the right width on the right of travel
    worst_flipped = std::max(worst_flipped, outside_m(t, line, true));
  }
  EXPECT_GT(worst_flipped, 0.5);  // the other way round, Norisring's race line leaves the track
}

}  // namespace
