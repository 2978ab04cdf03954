#include "vehsim/sim/options.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/parse_number.hpp"

#include <cmath>
#include <cstdio>

namespace vehsim {

namespace {

/// How a race option is read from and written to RaceOptions.
struct RaceField {
  OptionSpec spec;
  void (*set)(RaceOptions&, double);
};

const std::vector<RaceField>& race_fields() {
  static const RaceOptions d;
  static const std::vector<RaceField> fields = {
      {{"planner_iterations", OptionKind::kWhole, 1, 1e7, double(d.planner_iterations),
        "a planner's iteration budget (hard cap)"},
       [](RaceOptions& o, double v) { o.planner_iterations = static_cast<long>(v); }},
      {{"planner_iterations_after_solution", OptionKind::kWhole, 0, 1e7, double(d.planner_iterations_after_solution),
        "iterations a planner goes on for after its first solution"},
       [](RaceOptions& o, double v) { o.planner_iterations_after_solution = static_cast<long>(v); }},
      {{"planner_time_s", OptionKind::kNumber, 0, 3600, d.planner_time_s,
        "wall-clock cap on planning, 0 none (a cap breaks bit-identical replays)"},
       [](RaceOptions& o, double v) { o.planner_time_s = v; }},
      {{"give_up_s", OptionKind::kNumber, 1e-3, rules::kMaxGiveUpS, d.give_up_s,
        "the race ends unfinished after this long (at most an hour: the record of its steps stays bounded)"},
       [](RaceOptions& o, double v) { o.give_up_s = v; }},
      {{"collision_penalty", OptionKind::kFlag, 0, 1, d.collision_penalty ? 1.0 : 0.0,
        "the course's penalty: each collision halves the drone's acceleration limit"},
       [](RaceOptions& o, double v) { o.collision_penalty = v != 0; }},
      // The plan is the same on any number of threads: only the planning time changes.
      {{"planner_threads", OptionKind::kWhole, 0, 1024, double(d.planner_threads),
        "threads a racer may plan on, 0 the machine's (the plan does not depend on it)"},
       [](RaceOptions& o, double v) { o.planner_threads = static_cast<int>(v); }},
  };
  return fields;
}

const RaceField* race_field(std::string_view name) {
  for (const RaceField& f : race_fields())
    if (f.spec.name == name) return &f;
  return nullptr;
}

std::string names_of(const std::vector<OptionSpec>& specs) {
  std::string s;
  for (const OptionSpec& o : specs) s += (s.empty() ? "" : ", ") + o.name;
  return s.empty() ? "none" : s;
}

}  // namespace

const std::vector<OptionSpec>& race_option_specs() {
  static const std::vector<OptionSpec> specs = [] {
    std::vector<OptionSpec> out;
    for (const RaceField& f : race_fields()) out.push_back(f.spec);
    return out;
  }();
  return specs;
}

const OptionSpec* find_option_spec(const std::vector<OptionSpec>& specs, std::string_view name) {
  for (const OptionSpec& o : specs)
    if (o.name == name) return &o;
  return nullptr;
}

double checked_option_value(const OptionSpec& spec, double value, const std::string& file, const std::string& field) {
  if (spec.kind == OptionKind::kFlag && value != 0 && value != 1)
    throw InputError(file, field, spec.name + ": expected true or false");
  if (spec.kind == OptionKind::kWhole && std::isfinite(value) && value != std::floor(value))
    throw InputError(file, field, spec.name + ": expected a whole number");
  if (!std::isfinite(value) || value < spec.min || value > spec.max) {
    char range[160];
    std::snprintf(range, sizeof range, "%s: expected %g to %g, got %g", spec.name.c_str(), spec.min, spec.max, value);
    throw InputError(file, field, range);
  }
  return value;
}

void set_option(RaceOptions& options, const Racer& racer, const std::string& name, double value,
                const std::string& file, const std::string& field) {
  if (const RaceField* f = race_field(name)) {
    f->set(options, checked_option_value(f->spec, value, file, field));
    return;
  }
  const std::vector<OptionSpec> params = racer.params();
  const OptionSpec* p = find_option_spec(params, name);
  if (!p)
    throw InputError(file, field,
                     "no option or parameter of racer '" + racer.name() + "' named '" + name +
                         "'; race options: " + names_of(race_option_specs()) + "; its parameters: " + names_of(params));
  options.racer_params[name] = checked_option_value(*p, value, file, field);
}

void apply_option(RaceOptions& options, const std::string& name, double value) {
  if (const RaceField* f = race_field(name))
    f->set(options, value);
  else
    options.racer_params[name] = value;
}

void check_racer_params(const RaceOptions& options, const Racer& racer, const std::string& file) {
  if (options.racer_params.empty()) return;
  const std::vector<OptionSpec> params = racer.params();
  for (const auto& [name, value] : options.racer_params) {
    const std::string field = "racer_params." + name;
    const OptionSpec* p = find_option_spec(params, name);
    if (!p)
      throw InputError(
          file, field,
          "racer '" + racer.name() + "' has no parameter '" + name + "'; its parameters: " + names_of(params));
    checked_option_value(*p, value, file, field);
  }
}

void set_option_text(RaceOptions& options, const Racer& racer, const std::string& text, const std::string& file,
                     const std::string& field) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(file, field, "expected NAME=VALUE, got '" + text + "'");
  const std::string name = text.substr(0, eq), value_text = text.substr(eq + 1);
  double value = 0;
  if (value_text == "true" || value_text == "false")
    value = value_text == "true" ? 1 : 0;
  else if (!parse_number_exact(value_text, &value))
    throw InputError(file, field, name + ": expected a number, got '" + value_text + "'");
  set_option(options, racer, name, value, file, field);
}

std::string describe_options(const std::vector<OptionSpec>& specs) {
  std::string out;
  for (const OptionSpec& o : specs) {
    char line[512];
    const char* kind = o.kind == OptionKind::kFlag ? "flag" : o.kind == OptionKind::kWhole ? "whole" : "number";
    std::snprintf(line, sizeof line, "%s\t%s\t%g..%g\tdefault %g\t%s\n", o.name.c_str(), kind, o.min, o.max,
                  o.default_value, o.help.c_str());
    out += line;
  }
  return out;
}

}  // namespace vehsim
