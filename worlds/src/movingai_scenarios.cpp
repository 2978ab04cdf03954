#include "vehsim/worlds/world.hpp"

#include "vehsim/core/parse_number.hpp"

#include <cmath>
#include <sstream>

namespace vehsim {

namespace {

/// One query line's nine columns, checked; `field` names the line in errors.
MovingAiScenario parse_query(const std::string& text, std::size_t line, const std::string& path) {
  const std::string field = "line " + std::to_string(line);
  std::istringstream in(text);
  std::string col[9], extra;
  for (std::string& c : col)
    if (!(in >> c)) throw InputError(path, field, "expected 9 columns: bucket map width height x y x y length");
  if (in >> extra) throw InputError(path, field, "more than 9 columns");
  MovingAiScenario s;
  s.line = line;
  s.map = col[1];
  int* whole[] = {&s.bucket, &s.map_width, &s.map_height, &s.start_x, &s.start_y, &s.goal_x, &s.goal_y};
  const int at[] = {0, 2, 3, 4, 5, 6, 7};
  for (int k = 0; k < 7; ++k)
    if (!parse_number_exact(col[at[k]], whole[k]) || *whole[k] < 0)
      throw InputError(path, field,
                       "column " + std::to_string(at[k] + 1) + ": expected a whole number, got '" + col[at[k]] + "'");
  if (!parse_number_exact(col[8], &s.optimal_length_cells) || !std::isfinite(s.optimal_length_cells) ||
      s.optimal_length_cells < 0)
    throw InputError(path, field, "column 9: expected a length, got '" + col[8] + "'");
  if (s.start_x >= s.map_width || s.goal_x >= s.map_width || s.start_y >= s.map_height || s.goal_y >= s.map_height)
    throw InputError(path, field, "start or goal outside the " + col[2] + " x " + col[3] + " map");
  return s;
}

}  // namespace

std::vector<MovingAiScenario> parse_movingai_scenarios(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  // "version 1" (some files say "version 1.0"), trailing blanks allowed.
  if (!std::getline(in, line)) throw InputError(path, "line 1", "expected 'version 1'");
  line.erase(line.find_last_not_of(" \t\r") + 1);
  if (line != "version 1" && line != "version 1.0") throw InputError(path, "line 1", "expected 'version 1'");
  std::vector<MovingAiScenario> out;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank
    out.push_back(parse_query(line, n, path));
  }
  return out;
}

std::vector<MovingAiScenario> load_movingai_scenarios(const std::string& path) {
  return parse_movingai_scenarios(read_input_file(path), path);
}

}  // namespace vehsim
