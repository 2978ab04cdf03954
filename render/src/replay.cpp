#include "vehsim/render/replay.hpp"

#include "vehsim/core/input_file.hpp"
#include "vehsim/core/rules.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <unordered_set>

namespace vehsim {

namespace {

constexpr const char* kHeader = "t,x,y,z,vx,vy,vz";
/// Longest trajectory.csv row: twelve numbers of at most 24 characters and their commas.
constexpr std::size_t kMaxRowBytes = 4096;

/// The trajectory rows read so far into a scene, one row at a time.
class TrajectoryRows {
 public:
  TrajectoryRows(const std::string& path, SnapshotScene& s) : path_(path), s_(s) {}
  void header(std::string_view line) const {
    if (line.substr(0, std::string_view(kHeader).size()) != kHeader)
      throw InputError(path_, "header", "expected a vehsim trajectory.csv (t,x,y,z,vx,vy,vz,...)");
  }
  /// One row (`row` its 1-based line number): every field t, x, y, z, vx, vy, vz, ax, ay, az,
  /// collisions (and ground_y).
  void add(std::string_view line, std::size_t row) {
    if (line.empty()) return;
    const std::string field = "row " + std::to_string(row);
    if (s_.driven.size() >= kMaxTrajectoryRows)
      throw InputError(path_, field, "more than " + std::to_string(kMaxTrajectoryRows) + " rows");
    const std::string text(line);
    double v[10];
    int collisions = 0;
    if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%d", &v[0], &v[1], &v[2], &v[3], &v[4],
                    &v[5], &v[6], &v[7], &v[8], &v[9], &collisions) != 11)
      throw InputError(path_, field, "expected the numbers t,x,y,z,vx,vy,vz,ax,ay,az,collisions");
    for (int k = 0; k < 10; ++k)
      if (!std::isfinite(v[k])) throw InputError(path_, field, "not a finite number");
    s_.driven.push_back({v[0], {v[1], v[3]}, std::hypot(v[4], v[6]), std::atan2(v[6], v[4]), v[2], collisions});
    if (collisions > last_collisions_) s_.collisions_m.push_back({v[1], v[3]});
    last_collisions_ = collisions;
  }
  void done() const {
    if (s_.driven.empty()) throw InputError(path_, "rows", "no trajectory rows");
  }

 private:
  const std::string& path_;
  SnapshotScene& s_;
  int last_collisions_ = 0;
};

using nlohmann::json;

/// Reads plan.json as the parser goes: its "path" into the scene and its "vehicle", nothing else
/// of the document held. Refuses what the other JSON inputs refuse (a key twice in one object,
/// nesting deeper than kMaxJsonDepth) and a path of more than kMaxPlanPoints.
class PlanReader : public nlohmann::json_sax<json> {
 public:
  PlanReader(const std::string& path, SnapshotScene& s) : path_(path), s_(s) {}

  bool null() override { return scalar(false, 0, "null"); }
  bool boolean(bool) override { return scalar(false, 0, "a flag"); }
  bool number_integer(number_integer_t v) override { return scalar(true, static_cast<double>(v), ""); }
  bool number_unsigned(number_unsigned_t v) override { return scalar(true, static_cast<double>(v), ""); }
  bool number_float(number_float_t v, const string_t&) override { return scalar(true, v, ""); }
  bool string(string_t& v) override {
    if (top_level_key("vehicle")) vehicle_ = v;
    return scalar(false, 0, "a string");
  }
  bool binary(binary_t&) override { return scalar(false, 0, "binary"); }
  bool start_object(std::size_t) override {
    if (in(Role::kPath) || in(Role::kPoint)) bad_path();
    open(Role::kOther, true);
    return true;
  }
  bool key(string_t& k) override {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second) throw InputError(path_, k, "given twice in one object");
    f.key = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override {
    const Role role = top_level_key("path") ? Role::kPath : in(Role::kPath) ? Role::kPoint : Role::kOther;
    if (in(Role::kPoint)) bad_path();
    open(role, false);
    if (role == Role::kPath) saw_path_ = true;
    return true;
  }
  bool end_array() override {
    if (in(Role::kPoint)) {
      const Frame& f = frames_.back();
      if (f.count != 2) bad_path();
      const GroundPoint p(f.xz[0], f.xz[1]);
      if (!p.allFinite()) throw InputError(path_, "path", "not a finite number");
      if (s_.planned_path.size() >= kMaxPlanPoints)
        throw InputError(path_, "path", "more than " + std::to_string(kMaxPlanPoints) + " points");
      s_.planned_path.push_back(p);
    }
    return close();
  }
  bool parse_error(std::size_t byte, const std::string&, const nlohmann::detail::exception&) override {
    throw InputError(path_, "(document)", "not valid JSON (syntax error at byte " + std::to_string(byte) + ")");
  }

  /// After the document: its vehicle, or none. @throws InputError for a missing path or vehicle
  /// that is not "drone" or "car".
  std::optional<VehicleKind> finish() const {
    if (!saw_path_) throw InputError(path_, "path", "missing");
    if (!vehicle_) return std::nullopt;
    const auto kind = vehicle_kind(*vehicle_);
    if (!kind) throw InputError(path_, "vehicle", "expected \"drone\" or \"car\", got \"" + *vehicle_ + "\"");
    return kind;
  }

 private:
  enum class Role { kOther, kPath, kPoint };
  struct Frame {
    Role role = Role::kOther;
    bool object = false;
    std::unordered_set<std::string> keys;
    std::string key;
    int count = 0;
    double xz[2] = {0, 0};
  };

  bool in(Role r) const { return !frames_.empty() && frames_.back().role == r; }
  /// The value now read is that of `k` in the document's own object.
  bool top_level_key(const char* k) const {
    return frames_.size() == 1 && frames_.back().object && frames_.back().key == k;
  }
  void open(Role role, bool object) {
    if (frames_.empty() && !object) throw InputError(path_, "(document)", "expected a JSON object");
    if (top_level_key("vehicle")) throw InputError(path_, "vehicle", "expected \"drone\" or \"car\"");
    if (top_level_key("path") && object) throw InputError(path_, "path", "missing");
    if (frames_.size() >= static_cast<std::size_t>(kMaxJsonDepth))
      throw InputError(path_, "(document)", "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    frames_.push_back({});
    frames_.back().role = role;
    frames_.back().object = object;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }
  /// A scalar value (`number` with value `v`, or `what`).
  bool scalar(bool number, double v, const char* what) {
    if (frames_.empty()) throw InputError(path_, "(document)", std::string("expected a JSON object, got ") + what);
    if (top_level_key("vehicle") && std::string_view(what) != "a string")
      throw InputError(path_, "vehicle", "expected \"drone\" or \"car\"");
    if (top_level_key("path")) throw InputError(path_, "path", "missing");
    if (in(Role::kPath)) bad_path();
    if (in(Role::kPoint)) {
      Frame& f = frames_.back();
      if (!number || f.count >= 2) bad_path();
      f.xz[f.count++] = v;
    }
    return true;
  }
  [[noreturn]] void bad_path() const { throw InputError(path_, "path", "expected [x, z] pairs"); }

  const std::string& path_;
  SnapshotScene& s_;
  std::vector<Frame> frames_;
  std::optional<std::string> vehicle_;
  bool saw_path_ = false;
};

/// Runs the plan reader over `input` (text or a stream).
template <class Input>
std::optional<VehicleKind> read_plan(Input&& input, const std::string& path, SnapshotScene& s) {
  PlanReader reader(path, s);
  try {
    json::sax_parse(std::forward<Input>(input), &reader);
  } catch (const json::exception& e) {  // e.g. a number literal that overflows a double
    throw InputError(path, "(document)", std::string("not usable JSON (") + e.what() + ")");
  }
  return reader.finish();
}

}  // namespace

void parse_trajectory_csv(const std::string& text, const std::string& path, SnapshotScene& s) {
  TrajectoryRows rows(path, s);
  std::string_view rest(text);
  std::size_t row = 0;
  while (!rest.empty()) {
    const std::size_t end = rest.find('\n');
    const std::string_view line = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    if (++row == 1)
      rows.header(line);
    else
      rows.add(line, row);
  }
  if (row == 0) rows.header("");
  rows.done();
}

void read_trajectory_csv(const std::string& path, SnapshotScene& s) {
  TrajectoryRows rows(path, s);
  LineReader in(path, kMaxRowBytes);
  std::string line;
  rows.header(in.next(line) ? line : std::string());
  while (in.next(line)) rows.add(line, in.line_number());
  rows.done();
}

std::optional<VehicleKind> parse_plan_json(const std::string& text, const std::string& path, SnapshotScene& s) {
  return read_plan(text, path, s);
}

std::optional<VehicleKind> read_plan_json(const std::string& path, SnapshotScene& s) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return parse_plan_json(read_input_file(path), path, s);
  if (std::filesystem::file_size(path, ec) > kMaxPlanFileBytes)
    throw InputError(path, "file",
                     "is larger than " + std::to_string(kMaxPlanFileBytes >> 20) + " MB, the most a plan.json may be");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "file", "cannot open for reading");
  return read_plan(in, path, s);
}

}  // namespace vehsim
