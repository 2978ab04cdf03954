#include "vehsim/render/replay.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace vehsim {

void parse_trajectory_csv(const std::string& text, const std::string& path, SnapshotScene& s) {
  std::istringstream in(text);
  std::string header;
  std::getline(in, header);
  if (header.rfind("t,x,y,z,vx,vy,vz", 0) != 0)
    throw InputError(path, "header", "expected a vehsim trajectory.csv (t,x,y,z,vx,vy,vz,...)");
  std::string line;
  int row = 1, last_collisions = 0;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    double v[10];
    int collisions = 0;
    // Every field of a row: t, x, y, z, vx, vy, vz, ax, ay, az, collisions (and ground_y).
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%d", &v[0], &v[1], &v[2], &v[3], &v[4],
                    &v[5], &v[6], &v[7], &v[8], &v[9], &collisions) != 11)
      throw InputError(path, "row " + std::to_string(row), "expected the numbers t,x,y,z,vx,vy,vz,ax,ay,az,collisions");
    for (int k = 0; k < 10; ++k)
      if (!std::isfinite(v[k])) throw InputError(path, "row " + std::to_string(row), "not a finite number");
    s.driven.push_back({v[0], {v[1], v[3]}, std::hypot(v[4], v[6]), std::atan2(v[6], v[4]), v[2]});
    if (collisions > last_collisions) s.collisions_m.push_back({v[1], v[3]});
    last_collisions = collisions;
  }
  if (s.driven.empty()) throw InputError(path, "rows", "no trajectory rows");
}

std::optional<VehicleKind> parse_plan_json(const std::string& text, const std::string& path, SnapshotScene& s) {
  check_json_document(text, path);
  const nlohmann::json plan = nlohmann::json::parse(text);
  if (!plan.is_object()) throw InputError(path, "(document)", "expected a JSON object");
  if (!plan.contains("path") || !plan["path"].is_array()) throw InputError(path, "path", "missing");
  for (const auto& q : plan["path"]) {
    if (!q.is_array() || q.size() != 2 || !q[0].is_number() || !q[1].is_number())
      throw InputError(path, "path", "expected [x, z] pairs");
    const GroundPoint p(q[0].get<double>(), q[1].get<double>());
    if (!p.allFinite()) throw InputError(path, "path", "not a finite number");
    s.planned_path.push_back(p);
  }
  if (!plan.contains("vehicle")) return std::nullopt;
  const auto kind = plan["vehicle"].is_string() ? vehicle_kind(plan["vehicle"].get<std::string>()) : std::nullopt;
  if (!kind) throw InputError(path, "vehicle", "expected \"drone\" or \"car\", got " + plan["vehicle"].dump());
  return kind;
}

}  // namespace vehsim
