// World model: the place a race runs in, and its file formats. Frames and units are those of
// vehsim/core/geometry.hpp (x–z ground, y up, metres).
#pragma once

#include "vehsim/core/error.hpp"
#include "vehsim/core/geometry.hpp"
#include "vehsim/core/input_file.hpp"
#include "vehsim/core/rules.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vehsim {

/// Occupancy grid in the course's indexing: cell (i, j) has i along x, j along z.
struct TerrainGrid {
  double x_low_m = 0, x_high_m = 0, z_low_m = 0, z_high_m = 0;
  int x_n = 0, z_n = 0;
  std::vector<std::uint8_t> wall;  ///< x_n * z_n flags, index i * z_n + j

  double dx_m() const { return (x_high_m - x_low_m) / x_n; }
  double dz_m() const { return (z_high_m - z_low_m) / z_n; }
  bool is_wall(int i, int j) const { return wall[static_cast<std::size_t>(i) * z_n + j] != 0; }
  /// Centre of cell (i, j): x = x_low + dx/2 + dx*i, z = z_low + dz/2 + dz*j.
  GroundPoint cell_centre(int i, int j) const;
  /// Course formula i = floor(x_N (x - x_low) / (x_high - x_low)), clamped to [0, x_N-1].
  int index_x(double x_m) const;
  int index_z(double z_m) const;
  bool contains(const GroundPoint& p) const {
    return p.x() >= x_low_m && p.x() <= x_high_m && p.y() >= z_low_m && p.y() <= z_high_m;
  }
};

/// Ground heights on a regular lattice spanning the map rectangle corner to corner: sample
/// (i, j) lies at x = x_low + i (x_high - x_low) / (x_nodes - 1), z = z_low + j (z_high - z_low) /
/// (z_nodes - 1). Flat at y = 0 unless the world file has a "heightfield". Between samples the
/// ground is the two triangles of each cell split along the diagonal from (i, j + 1) to
/// (i + 1, j), as Bullet's btHeightfieldTerrainShape builds it.
struct HeightField {
  int x_nodes = 0, z_nodes = 0;
  std::vector<double> height_m;  ///< x_nodes * z_nodes, index ix * z_nodes + iz
  double min_height_m() const;
  double max_height_m() const;
  bool flat() const { return min_height_m() == max_height_m(); }
};

/// Largest heightfield vehsim takes: samples per side and in all (the latter 128 MB of heights).
constexpr int kMaxHeightSamplesPerSide = 8193;
constexpr long long kMaxHeightSamples = 1LL << 24;
/// Widest map vehsim takes, per side, and how far from the origin its edges may lie. Beyond these
/// a world is refused when it loads (planning and proof rasters cover at most the race region in
/// at most 4096 cells per side, so no map size makes a race allocate more than that).
constexpr double kMaxMapSideM = 100e3;
constexpr double kMaxMapCoordinateM = 1e6;
/// Most cells an occupancy grid may have (course terrains and MovingAI maps), 16 MB of flags.
constexpr long long kMaxGridCells = 1LL << 24;

/// The course terrains of directory `dir`: its .json files (not its subdirectories'), sorted by
/// name. @throws InputError(file, field, ...) when `dir` cannot be read or holds none.
std::vector<std::string> terrain_files_in(const std::string& dir, const std::string& file, const std::string& field);

/// Deepest nesting of arrays and objects a JSON input may have (vehsim's own formats need 4).
constexpr int kMaxJsonDepth = 64;
/// Refuses text that is not one JSON document, that nests deeper than kMaxJsonDepth, or that
/// gives a key twice in one object (which a JSON parser would take silently, the last one
/// winning). @throws InputError naming `path`.
void check_json_document(const std::string& text, const std::string& path);

/// Vertical extent of one wall box, metres.
struct WallSpan {
  double bottom_m = -rules::kWallHeightM / 2, top_m = rules::kWallHeightM / 2;
};

struct Track;  // vehsim/worlds/track.hpp

/// Everything a race needs to know about the place it runs in. Immutable once loaded.
struct World {
  std::string name;         ///< short name, e.g. "terrainA"
  std::string source_path;  ///< file it came from (used in error messages)
  TerrainGrid grid;
  HeightField ground;
  bool has_heightfield = false;  ///< the file gave one (else the ground is flat at y = 0)
  std::vector<Box2> walls;       ///< wall cells merged into larger rectangles
  /// One per wall: centred on y = 0 and rules::kWallHeightM tall on flat worlds (the course's);
  /// on a heightfield, from below the lowest ground under the box to that height above the highest.
  std::vector<WallSpan> wall_spans;
  Eigen::Vector3d start_m{0, 0, 0};  ///< (x, y, z)
  Eigen::Vector3d goal_m{0, 0, 0};
  double goal_tolerance_m = rules::kGoalToleranceM;  ///< 3D distance that ends the race
  /// Where start and goal came from, for error messages ("start_pos" or "--start").
  std::string start_field = "start_pos", goal_field = "goal_pos";
  /// Heading of the vehicle at the release, radians from +x toward +z (+z: the course's).
  double start_heading_rad = M_PI / 2;
  /// A circuit's track (vehsim/worlds/track.hpp): its barriers are walls too, and the race ends
  /// after `laps` laps instead of at the goal. None for a race from a start to a goal.
  std::shared_ptr<const Track> track;
  int laps = 0;

  bool is_circuit() const { return track != nullptr; }

  GroundPoint start_ground() const { return {start_m.x(), start_m.z()}; }
  GroundPoint goal_ground() const { return {goal_m.x(), goal_m.z()}; }
};

/// Overrides a user may put on any world (command-line --start, --goal, --goal-tolerance).
struct WorldOverrides {
  std::optional<GroundPoint> start_m, goal_m;
  std::optional<double> goal_tolerance_m;
  double movingai_cell_size_m = 1.0;  ///< MovingAI maps carry no scale of their own
  /// A ROS map's metres per pixel in place of its YAML's resolution (none: the YAML's).
  std::optional<double> map_resolution_m = std::nullopt;
  /// Laps of a circuit (a TUM track file); none: one.
  std::optional<int> laps = std::nullopt;
  /// What errors about the overridden start and goal call them (the command line: its flags).
  std::string start_field = "start", goal_field = "goal";
  /// Whether apply_world_overrides would move anything (the cell size is read at loading).
  bool changes_world() const { return start_m || goal_m || goal_tolerance_m; }
};

/// Loads a course terrain (.json), a MovingAI map (.map), a ROS map_server map (.yaml, .yml;
/// vehsim/worlds/ros_map.hpp) or a circuit: a TUM track file (.csv; vehsim/worlds/track.hpp) or
/// a world file naming one ({"track": "Monza.csv", "laps": 2}). Throws InputError on bad input.
World load_world(const std::string& path, const WorldOverrides& overrides = {});
/// The world a file holds as it stands: a MovingAI or ROS map still without start and goal, a
/// track file's circuit of one lap.
World load_world_file(const std::string& path, double movingai_cell_size_m,
                      std::optional<double> ros_resolution_m = std::nullopt);
/// Whether the file is a ROS map_server map, by its name (.yaml or .yml).
bool is_ros_map_file(const std::string& path);
/// Puts the overrides on a world loaded from `path` (load_world's second half).
/// @throws InputError for a point off the map, a bad tolerance, a map left without start or goal.
void apply_world_overrides(World& world, const std::string& path, const WorldOverrides& overrides);
World load_course_terrain(const std::string& path);
World load_movingai_map(const std::string& path, double cell_size_m);
/// Parses course-terrain JSON text; `path` only labels errors.
World parse_course_terrain(const std::string& text, const std::string& path);
/// A flat world of one open cell over [x_low, x_high] x [z_low, z_high] without walls, with its
/// start and goal on the ground: where a vehicle's limits are measured.
World open_ground(double x_low, double x_high, double z_low, double z_high, const GroundPoint& start,
                  const GroundPoint& goal);
/// Parses MovingAI map text (octile format, `cell_size_m` metres per cell); `path` labels errors.
World parse_movingai_map(const std::string& text, const std::string& path, double cell_size_m);

/// One query of a MovingAI scenario file (".scen", version 1): a start and a goal cell on a map
/// (x the column, y the row from the top, as in the map file) and the octile length of the
/// shortest 8-connected path between them, in cells.
struct MovingAiScenario {
  std::size_t line = 0;  ///< 1-based line of the file
  int bucket = 0;
  std::string map;  ///< the map file as the line names it
  int map_width = 0, map_height = 0;
  int start_x = 0, start_y = 0, goal_x = 0, goal_y = 0;
  double optimal_length_cells = 0;

  /// The centre of a cell on the map loaded with `cell_size_m` metres per cell.
  static GroundPoint cell_centre_m(int x, int y, double cell_size_m) {
    return {(x + 0.5) * cell_size_m, (y + 0.5) * cell_size_m};
  }
  GroundPoint start_m(double cell_size_m) const { return cell_centre_m(start_x, start_y, cell_size_m); }
  GroundPoint goal_m(double cell_size_m) const { return cell_centre_m(goal_x, goal_y, cell_size_m); }
};

/// Parses a scenario file's text; `path` labels errors.
/// @throws InputError naming the line ("line 7") for anything but "version 1" and nine columns.
std::vector<MovingAiScenario> parse_movingai_scenarios(const std::string& text, const std::string& path);
std::vector<MovingAiScenario> load_movingai_scenarios(const std::string& path);

/// Ground height under p (clamped to the map), on the heightfield's triangles.
double ground_height_m(const World& world, const GroundPoint& p);

/// Builds the derived parts from `grid`: merged walls and their spans, and flat ground unless
/// `world.ground` already holds a heightfield (then start and goal take the ground height under
/// them). Called by the loaders.
void finish_world(World& world);

/// Merges wall cells into few rectangles: runs along z, then equal runs stacked along x.
std::vector<Box2> merge_wall_cells(const TerrainGrid& grid);

}  // namespace vehsim
