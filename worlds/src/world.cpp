#include "vehsim/worlds/world.hpp"

#include "grid_map.hpp"

#include "heightfield_io.hpp"
#include "vehsim/core/parse_number.hpp"
#include "vehsim/worlds/ros_map.hpp"
#include "vehsim/worlds/track.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_set>

namespace vehsim {

GroundPoint TerrainGrid::cell_centre(int i, int j) const {
  return {x_low_m + dx_m() / 2 + dx_m() * i, z_low_m + dz_m() / 2 + dz_m() * j};
}

int TerrainGrid::index_x(double x_m) const {
  const int i = static_cast<int>(std::floor(x_n * (x_m - x_low_m) / (x_high_m - x_low_m)));
  return std::clamp(i, 0, x_n - 1);
}

int TerrainGrid::index_z(double z_m) const {
  const int j = static_cast<int>(std::floor(z_n * (z_m - z_low_m) / (z_high_m - z_low_m)));
  return std::clamp(j, 0, z_n - 1);
}

double HeightField::min_height_m() const {
  return height_m.empty() ? 0.0 : *std::min_element(height_m.begin(), height_m.end());
}
double HeightField::max_height_m() const {
  return height_m.empty() ? 0.0 : *std::max_element(height_m.begin(), height_m.end());
}

std::vector<Box2> merge_wall_cells(const TerrainGrid& g) {
  struct Run {
    int j0, j1;  // inclusive cell range along z
    int i0;      // first row along x
  };
  std::vector<Box2> boxes;
  std::vector<Run> open;  // runs of the previous row that may still grow along x
  const double dx = g.dx_m(), dz = g.dz_m();
  auto close = [&](const Run& r, int i_end) {
    boxes.push_back(
        {{g.x_low_m + dx * r.i0, g.z_low_m + dz * r.j0}, {g.x_low_m + dx * i_end, g.z_low_m + dz * (r.j1 + 1)}});
  };
  for (int i = 0; i <= g.x_n; ++i) {
    std::vector<Run> row;
    if (i < g.x_n) {
      for (int j = 0; j < g.z_n;) {
        if (!g.is_wall(i, j)) {
          ++j;
          continue;
        }
        int k = j;
        while (k + 1 < g.z_n && g.is_wall(i, k + 1)) ++k;
        row.push_back({j, k, i});
        j = k + 1;
      }
    }
    std::vector<Run> next;
    for (Run r : row) {
      auto same = std::find_if(open.begin(), open.end(), [&](const Run& o) { return o.j0 == r.j0 && o.j1 == r.j1; });
      if (same != open.end()) {
        r.i0 = same->i0;
        open.erase(same);
      }
      next.push_back(r);
    }
    for (const Run& o : open) close(o, i);
    open = std::move(next);
  }
  return boxes;
}

double ground_height_m(const World& w, const GroundPoint& p) {
  const HeightField& hf = w.ground;
  const TerrainGrid& g = w.grid;
  if (!w.has_heightfield || hf.x_nodes < 2 || hf.z_nodes < 2) return 0.0;  // flat: y = 0 (finish_world)
  const double fx = std::clamp((p.x() - g.x_low_m) / (g.x_high_m - g.x_low_m), 0.0, 1.0) * (hf.x_nodes - 1);
  const double fz = std::clamp((p.y() - g.z_low_m) / (g.z_high_m - g.z_low_m), 0.0, 1.0) * (hf.z_nodes - 1);
  const int i = std::min(static_cast<int>(fx), hf.x_nodes - 2), j = std::min(static_cast<int>(fz), hf.z_nodes - 2);
  const double u = fx - i, v = fz - j;
  auto h = [&](int a, int b) { return hf.height_m[static_cast<std::size_t>(a) * hf.z_nodes + b]; };
  // Bullet's split of cell (i, j): triangles (i, j) (i, j+1) (i+1, j) and (i+1, j) (i, j+1) (i+1, j+1).
  if (u + v <= 1) return h(i, j) + u * (h(i + 1, j) - h(i, j)) + v * (h(i, j + 1) - h(i, j));
  return h(i + 1, j + 1) + (1 - u) * (h(i, j + 1) - h(i + 1, j + 1)) + (1 - v) * (h(i + 1, j) - h(i + 1, j + 1));
}

namespace {

constexpr double kWallFootingM = 1.0;  // walls on a heightfield reach this far below the lowest ground

/// Lowest and highest ground over a box: at the samples inside it and along its edges at the
/// sample spacing (the ground is piecewise linear, so that bounds it to within the spacing's
/// variation; the footing covers the rest).
std::pair<double, double> ground_range(const World& w, const Box2& b) {
  const HeightField& hf = w.ground;
  const TerrainGrid& g = w.grid;
  const double sx = (g.x_high_m - g.x_low_m) / (hf.x_nodes - 1), sz = (g.z_high_m - g.z_low_m) / (hf.z_nodes - 1);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](double x, double z) {
    const double y = ground_height_m(w, {x, z});
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  };
  const int nx = std::max(1, static_cast<int>(std::ceil(b.size().x() / sx)));
  const int nz = std::max(1, static_cast<int>(std::ceil(b.size().y() / sz)));
  for (int a = 0; a <= nx; ++a)
    for (int c = 0; c <= nz; ++c) take(b.min_m.x() + b.size().x() * a / nx, b.min_m.y() + b.size().y() * c / nz);
  return {lo, hi};
}

}  // namespace

void finish_world(World& w) {
  w.walls = merge_wall_cells(w.grid);
  if (!w.has_heightfield) {
    w.ground.x_nodes = w.grid.x_n + 1;
    w.ground.z_nodes = w.grid.z_n + 1;
    w.ground.height_m.assign(static_cast<std::size_t>(w.ground.x_nodes) * w.ground.z_nodes, 0.0);
    w.wall_spans.assign(w.walls.size(), WallSpan{});
    return;
  }
  w.start_m.y() = ground_height_m(w, w.start_ground());
  w.goal_m.y() = ground_height_m(w, w.goal_ground());
  w.wall_spans.clear();
  for (const Box2& b : w.walls) {
    const auto [lo, hi] = ground_range(w, b);
    w.wall_spans.push_back({lo - kWallFootingM, hi + rules::kWallHeightM});
  }
}

namespace {

using nlohmann::json;

std::string stem_of(const std::string& path) { return std::filesystem::path(path).stem().string(); }

double number_field(const json& obj, const char* key, const std::string& file, const std::string& field_name) {
  auto it = obj.find(key);
  if (it == obj.end()) throw InputError(file, field_name, "missing");
  if (!it->is_number()) throw InputError(file, field_name, "expected a number, got " + it->dump());
  const double v = it->get<double>();
  if (!std::isfinite(v)) throw InputError(file, field_name, "not a finite number");
  return v;
}

int count_field(const json& obj, const char* key, const std::string& file) {
  auto it = obj.find(key);
  if (it == obj.end()) throw InputError(file, key, "missing");
  if (!it->is_number_integer() && !it->is_number_unsigned())
    throw InputError(file, key, "expected a positive integer, got " + it->dump());
  const auto v = it->get<long long>();
  if (v <= 0 || v > 100000) throw InputError(file, key, "expected a positive integer, got " + it->dump());
  return static_cast<int>(v);
}

Eigen::Vector3d point_field(const json& obj, const char* key, const std::string& file) {
  auto it = obj.find(key);
  if (it == obj.end()) throw InputError(file, key, "missing");
  if (!it->is_object()) throw InputError(file, key, "expected an object {x, y, z}");
  const std::string k = key;
  return {number_field(*it, "x", file, k + ".x"), number_field(*it, "y", file, k + ".y"),
          number_field(*it, "z", file, k + ".z")};
}

/// Refuses a map side [low, high] wider than kMaxMapSideM or with an edge beyond
/// kMaxMapCoordinateM, naming `low_field` or `high_field`.
void check_map_side(double low, double high, char axis, const std::string& path, const std::string& low_field,
                    const std::string& high_field) {
  char what[200];
  if (!(high - low <= kMaxMapSideM)) {  // a NaN side is refused too
    std::snprintf(what, sizeof what, "the map is %.0f m across in %c; vehsim takes at most %.0f m per side", high - low,
                  axis, kMaxMapSideM);
    throw InputError(path, high_field, what);
  }
  for (const double v : {low, high})
    if (!(std::abs(v) <= kMaxMapCoordinateM)) {
      std::snprintf(what, sizeof what, "%g m lies beyond %.0f m from the origin", v, kMaxMapCoordinateM);
      throw InputError(path, v == low ? low_field : high_field, what);
    }
}

/// On a flat world the ground is y = 0 and walls rise rules::kWallHeightM / 2 above it: a race
/// starts and ends between the two.
void check_level(double y_m, const std::string& path, const std::string& field) {
  if (y_m >= 0 && y_m <= rules::kWallHeightM / 2) return;
  char what[200];
  std::snprintf(what, sizeof what, "%g m is not between the ground (0 m) and the walls' top (%.1f m)", y_m,
                rules::kWallHeightM / 2);
  throw InputError(path, field, what);
}

void check_inside(const World& w, const Eigen::Vector3d& p, const char* field) {
  if (!w.grid.contains({p.x(), p.z()})) {
    std::ostringstream s;
    s << "(" << p.x() << ", " << p.z() << ") lies outside the map x [" << w.grid.x_low_m << ", " << w.grid.x_high_m
      << "], z [" << w.grid.z_low_m << ", " << w.grid.z_high_m << "]";
    throw InputError(w.source_path, field, s.str());
  }
}

}  // namespace

/// Refuses a grid of more than kMaxGridCells, before anything is allocated for it; `product`
/// names the two counts as the file gives them ("x_N * z_N").
void check_grid_cells(int a, int b, const std::string& path, const std::string& field, const std::string& product) {
  const long long cells = static_cast<long long>(a) * b;
  if (cells > kMaxGridCells)
    throw InputError(
        path, field,
        product + " is " + std::to_string(cells) + " cells; at most " + std::to_string(kMaxGridCells) + " are taken");
}

static json parse_json_document(const std::string& text, const std::string& path) {
  // A key given twice in one object is refused: nlohmann would keep the last silently. Nesting
  // is bounded, so that nothing that walks the document recursively can run out of stack.
  std::vector<std::unordered_set<std::string>> keys;  // per open object
  const json::parser_callback_t unique = [&](int depth, json::parse_event_t event, json& parsed) {
    if (depth > kMaxJsonDepth)
      throw InputError(path, "(document)", "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    if (event == json::parse_event_t::object_start) {
      keys.emplace_back();
    } else if (event == json::parse_event_t::object_end) {
      keys.pop_back();
    } else if (event == json::parse_event_t::key) {
      std::string k = parsed.get<std::string>();
      if (!keys.back().insert(k).second) throw InputError(path, k, "given twice in one object");
    }
    return true;
  };
  try {
    return json::parse(text, unique);
  } catch (const json::parse_error& e) {
    // nlohmann's message is multi-clause; keep the byte position, which is what a user needs.
    throw InputError(path, "(document)", "not valid JSON (syntax error at byte " + std::to_string(e.byte) + ")");
  } catch (const json::exception& e) {  // e.g. a number literal that overflows a double
    throw InputError(path, "(document)", std::string("not usable JSON (") + e.what() + ")");
  }
}

void check_json_document(const std::string& text, const std::string& path) { parse_json_document(text, path); }

std::vector<std::string> terrain_files_in(const std::string& dir, const std::string& file, const std::string& field) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") found.push_back(e.path().string());
  if (ec) throw InputError(file, field, "cannot read directory '" + dir + "' (" + ec.message() + ")");
  if (found.empty()) throw InputError(file, field, "no .json terrains in directory '" + dir + "'");
  std::sort(found.begin(), found.end());
  return found;
}

/// A circuit world file's extra walls: boxes {"x_low", "x_high", "z_low", "z_high"} on the track.
std::vector<Box2> circuit_walls(const json& walls, const std::string& path) {
  if (!walls.is_array()) throw InputError(path, "walls", "expected an array of boxes");
  if (walls.size() > kMaxCircuitWalls)
    throw InputError(path, "walls", "more than " + std::to_string(kMaxCircuitWalls) + " boxes");
  std::vector<Box2> out;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const std::string field = "walls[" + std::to_string(k) + "]";
    const json& b = walls[k];
    if (!b.is_object() || b.size() != 4)
      throw InputError(path, field, "expected a box {\"x_low\", \"x_high\", \"z_low\", \"z_high\"}");
    Box2 box;
    box.min_m = {number_field(b, "x_low", path, field + ".x_low"), number_field(b, "z_low", path, field + ".z_low")};
    box.max_m = {number_field(b, "x_high", path, field + ".x_high"),
                 number_field(b, "z_high", path, field + ".z_high")};
    if (!(box.max_m.x() > box.min_m.x()) || !(box.max_m.y() > box.min_m.y()))
      throw InputError(path, field, "x_high and z_high must be greater than x_low and z_low");
    if (box.min_m.cwiseAbs().maxCoeff() > kMaxMapCoordinateM || box.max_m.cwiseAbs().maxCoeff() > kMaxMapCoordinateM)
      throw InputError(path, field, "the box lies beyond 1000 km from the origin");
    out.push_back(box);
  }
  return out;
}

/// A circuit world file: {"track": "Monza.csv", "laps": 2, "walls": [...]}, the track file
/// relative to the world file's directory, laps 1 unless given, walls none unless given. The
/// world is named by its own file.
World parse_circuit_json(const json& doc, const std::string& path) {
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (it.key() != "track" && it.key() != "laps" && it.key() != "walls")
      throw InputError(path, it.key(), "unknown key: a circuit world gives \"track\", \"laps\" and \"walls\" only");
  const json& track = doc.at("track");
  if (!track.is_string() || track.get<std::string>().empty())
    throw InputError(path, "track", "expected the track file's name (a TUM track file, .csv)");
  int laps = 1;
  if (const auto it = doc.find("laps"); it != doc.end()) {
    if (!it->is_number_integer()) throw InputError(path, "laps", "expected a whole number, got " + it->dump());
    const long long n = it->get<long long>();
    if (n < 1 || n > kMaxLaps)
      throw InputError(path, "laps", "must be from 1 to " + std::to_string(kMaxLaps) + ", got " + it->dump());
    laps = static_cast<int>(n);
  }
  std::filesystem::path file = track.get<std::string>();
  if (file.is_relative()) file = std::filesystem::path(path).parent_path() / file;
  if (file.extension() != ".csv") throw InputError(path, "track", "expected a TUM track file (.csv)");
  World w = circuit_world(std::make_shared<const Track>(load_tum_track(file.string())), laps);
  w.name = stem_of(path);
  w.source_path = path;  // the track's own errors name the track file
  if (const auto it = doc.find("walls"); it != doc.end()) {
    w.walls = circuit_walls(*it, path);
    w.wall_spans.assign(w.walls.size(), WallSpan{});
  }
  return w;
}

World parse_course_terrain(const std::string& text, const std::string& path) {
  const json doc = parse_json_document(text, path);
  if (!doc.is_object()) throw InputError(path, "(document)", "expected a JSON object");
  if (doc.contains("track")) return parse_circuit_json(doc, path);

  World w;
  w.source_path = path;
  w.name = stem_of(path);
  TerrainGrid& g = w.grid;
  g.x_low_m = number_field(doc, "x_low", path, "x_low");
  g.x_high_m = number_field(doc, "x_high", path, "x_high");
  g.z_low_m = number_field(doc, "z_low", path, "z_low");
  g.z_high_m = number_field(doc, "z_high", path, "z_high");
  g.x_n = count_field(doc, "x_N", path);
  g.z_n = count_field(doc, "z_N", path);
  if (!(g.x_high_m > g.x_low_m)) throw InputError(path, "x_high", "must be greater than x_low");
  if (!(g.z_high_m > g.z_low_m)) throw InputError(path, "z_high", "must be greater than z_low");
  check_map_side(g.x_low_m, g.x_high_m, 'x', path, "x_low", "x_high");
  check_map_side(g.z_low_m, g.z_high_m, 'z', path, "z_low", "z_high");

  auto trav = doc.find("traversability");
  if (trav == doc.end()) throw InputError(path, "traversability", "missing");
  if (!trav->is_array() || trav->empty())
    throw InputError(path, "traversability", "expected a non-empty array of rows");
  if (static_cast<int>(trav->size()) != g.x_n)
    throw InputError(path, "traversability",
                     "has " + std::to_string(trav->size()) + " rows, x_N is " + std::to_string(g.x_n));
  check_grid_cells(g.x_n, g.z_n, path, "z_N", "x_N * z_N");
  for (int i = 0; i < g.x_n; ++i)  // every row's length before anything is allocated for them
    if ((*trav)[i].is_array() && static_cast<int>((*trav)[i].size()) != g.z_n)
      throw InputError(path, "traversability[" + std::to_string(i) + "]",
                       "has " + std::to_string((*trav)[i].size()) + " values, z_N is " + std::to_string(g.z_n));
  g.wall.assign(static_cast<std::size_t>(g.x_n) * g.z_n, 0);
  for (int i = 0; i < g.x_n; ++i) {
    const json& row = (*trav)[i];
    const std::string row_name = "traversability[" + std::to_string(i) + "]";
    if (!row.is_array()) throw InputError(path, row_name, "expected an array");
    if (static_cast<int>(row.size()) != g.z_n)
      throw InputError(path, row_name,
                       "has " + std::to_string(row.size()) + " values, z_N is " + std::to_string(g.z_n));
    for (int j = 0; j < g.z_n; ++j) {
      const json& v = row[j];
      const std::string cell = row_name + "[" + std::to_string(j) + "]";
      if (!v.is_number()) throw InputError(path, cell, "expected a number, got " + v.dump());
      const double value = v.get<double>();
      if (!std::isfinite(value)) throw InputError(path, cell, "not a finite number");
      g.wall[static_cast<std::size_t>(i) * g.z_n + j] = value > 0.5 ? 1 : 0;
    }
  }
  w.start_m = point_field(doc, "start_pos", path);
  w.goal_m = point_field(doc, "goal_pos", path);
  if (auto hf = doc.find("heightfield"); hf != doc.end()) {
    w.ground = read_heightfield(*hf, path, g);
    w.has_heightfield = true;
  } else {  // over a heightfield both stand on the ground, whatever y says
    check_level(w.start_m.y(), path, "start_pos.y");
    check_level(w.goal_m.y(), path, "goal_pos.y");
  }
  finish_world(w);
  return w;
}

World load_course_terrain(const std::string& path) { return parse_course_terrain(read_input_file(path), path); }

World load_movingai_map(const std::string& path, double cell_size_m) {
  return parse_movingai_map(read_input_file(path), path, cell_size_m);
}

World parse_movingai_map(const std::string& text, const std::string& path, double cell_size_m) {
  if (!(cell_size_m > 0) || !std::isfinite(cell_size_m))
    throw InputError(path, "cell_size_m", "must be a positive number of metres");
  std::istringstream in(text);
  std::string line;
  int height = -1, width = -1;
  bool saw_type = false, saw_map = false;
  auto trim = [](std::string s) {
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
    return s;
  };
  while (!saw_map && std::getline(in, line)) {
    line = trim(line);
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::string key, value, extra;
    ls >> key >> value;
    const bool one_value = !value.empty() && !(ls >> extra);
    if (key == "type") {
      if (saw_type) throw InputError(path, "type", "given twice");
      if (!one_value || value != "octile")
        throw InputError(path, "type", "expected 'octile', got '" + line.substr(0, 40) + "'");
      saw_type = true;
    } else if (key == "height" || key == "width") {
      int& dim = key == "height" ? height : width;
      if (dim >= 0) throw InputError(path, key, "given twice");
      long long v = 0;
      if (!one_value || !parse_number_exact(value, &v) || v <= 0 || v > 100000)
        throw InputError(path, key, "expected a positive integer up to 100000, got '" + line.substr(0, 40) + "'");
      dim = static_cast<int>(v);
    } else if (key == "map" && value.empty()) {
      saw_map = true;
    } else {
      throw InputError(path, "header", "unexpected line '" + line.substr(0, 40) + "'");
    }
  }
  if (!saw_type) throw InputError(path, "type", "missing");
  if (height < 0) throw InputError(path, "height", "missing");
  if (width < 0) throw InputError(path, "width", "missing");
  if (!saw_map) throw InputError(path, "map", "missing");
  check_grid_cells(width, height, path, "width", "width * height");

  // The rows first, so that a header promising more than the file holds allocates nothing.
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty()) continue;
    if (static_cast<int>(rows.size()) >= height)
      throw InputError(path, "map", "has more than height = " + std::to_string(height) + " rows");
    if (static_cast<int>(line.size()) != width)
      throw InputError(path, "map row " + std::to_string(rows.size()),
                       "has " + std::to_string(line.size()) + " cells, width is " + std::to_string(width));
    rows.push_back(std::move(line));
  }
  const int r = static_cast<int>(rows.size());
  if (r != height)
    throw InputError(path, "map", "has " + std::to_string(r) + " rows, height is " + std::to_string(height));

  std::vector<std::uint8_t> wall(static_cast<std::size_t>(width) * height, 0);
  for (int row = 0; row < height; ++row)
    for (int c = 0; c < width; ++c) {
      const char ch = rows[row][c];
      bool blocked;
      if (ch == '.' || ch == 'G' || ch == 'S')
        blocked = false;
      else if (ch == '@' || ch == 'O' || ch == 'T' || ch == 'W')
        blocked = true;
      else
        throw InputError(path, "map row " + std::to_string(row),
                         std::string("unknown cell character '") + ch + "' at column " + std::to_string(c));
      wall[static_cast<std::size_t>(c) * height + row] = blocked ? 1 : 0;  // row r -> z
    }
  return grid_map_world(path, width, height, {0, 0}, cell_size_m, std::move(wall), "cell_size_m");
}

World grid_map_world(const std::string& path, int width, int height, const GroundPoint& low_m, double cell_m,
                     std::vector<std::uint8_t> wall, const std::string& cell_field) {
  World w;
  w.source_path = path;
  w.name = stem_of(path);
  TerrainGrid& g = w.grid;
  g.x_n = width;
  g.z_n = height;
  g.x_low_m = low_m.x();
  g.z_low_m = low_m.y();
  g.x_high_m = low_m.x() + width * cell_m;
  g.z_high_m = low_m.y() + height * cell_m;
  check_map_side(g.x_low_m, g.x_high_m, 'x', path, cell_field, cell_field);
  check_map_side(g.z_low_m, g.z_high_m, 'z', path, cell_field, cell_field);
  g.wall = std::move(wall);
  // No start or goal in the formats: the centre of the map until overridden.
  w.start_m = {(g.x_low_m + g.x_high_m) / 2, 0, (g.z_low_m + g.z_high_m) / 2};
  w.goal_m = w.start_m;
  finish_world(w);
  return w;
}

World load_world(const std::string& path, const WorldOverrides& o) {
  World w = load_world_file(path, o.movingai_cell_size_m, o.map_resolution_m);
  apply_world_overrides(w, path, o);
  return w;
}

World load_world_file(const std::string& path, double movingai_cell_size_m, std::optional<double> ros_resolution_m) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".map") return load_movingai_map(path, movingai_cell_size_m);
  if (is_ros_map_file(path)) return load_ros_map(path, ros_resolution_m);
  if (ext == ".csv") return circuit_world(std::make_shared<const Track>(load_tum_track(path)), 1);
  return load_course_terrain(path);
}

bool is_ros_map_file(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

void apply_world_overrides(World& w, const std::string& path, const WorldOverrides& o) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (w.is_circuit() && (o.start_m || o.goal_m))
    throw InputError(path, o.start_m ? o.start_field : o.goal_field,
                     "a circuit starts and finishes on its first centre-line point: it takes no start or goal");
  if (!w.is_circuit() && o.laps) throw InputError(path, "laps", "only a circuit (a TUM track file) is raced for laps");
  if (w.is_circuit() && o.laps) {  // a new world of those laps, with the file's name and walls
    World laps = circuit_world(w.track, *o.laps);
    laps.name = std::move(w.name);
    laps.walls = std::move(w.walls);
    laps.wall_spans = std::move(w.wall_spans);
    w = std::move(laps);
  }
  if (o.start_m) {
    w.start_m = {o.start_m->x(), w.start_m.y(), o.start_m->y()};
    w.start_field = o.start_field;
  }
  if (o.goal_m) {
    w.goal_m = {o.goal_m->x(), w.goal_m.y(), o.goal_m->y()};
    w.goal_field = o.goal_field;
  }
  if ((ext == ".map" || is_ros_map_file(path)) && (!o.start_m || !o.goal_m))
    throw InputError(
        path, o.start_m ? o.goal_field : o.start_field,
        std::string(ext == ".map" ? "a MovingAI map" : "a ROS map") + " has no start or goal of its own: give both");
  if (o.goal_tolerance_m) {
    if (!(*o.goal_tolerance_m > 0) || !std::isfinite(*o.goal_tolerance_m))
      throw InputError(path, "goal_tolerance_m", "must be a positive number of metres");
    w.goal_tolerance_m = *o.goal_tolerance_m;
  }
  check_inside(w, w.start_m, w.start_field.c_str());
  check_inside(w, w.goal_m, w.goal_field.c_str());
  if (w.has_heightfield) {  // overridden points stand on the ground too
    w.start_m.y() = ground_height_m(w, w.start_ground());
    w.goal_m.y() = ground_height_m(w, w.goal_ground());
  }
}

World open_ground(double x_low, double x_high, double z_low, double z_high, const GroundPoint& start,
                  const GroundPoint& goal) {
  char text[512];
  std::snprintf(text, sizeof text,
                R"({"x_low": %.17g, "x_high": %.17g, "x_N": 1, "z_low": %.17g, "z_high": %.17g, "z_N": 1,
                    "start_pos": {"x": %.17g, "y": 0, "z": %.17g}, "goal_pos": {"x": %.17g, "y": 0, "z": %.17g},
                    "traversability": [[0.0]]})",
                x_low, x_high, z_low, z_high, start.x(), start.y(), goal.x(), goal.y());
  return parse_course_terrain(text, "open_ground.json");
}

}  // namespace vehsim
