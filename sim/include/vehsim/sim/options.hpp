// Options by name, one schema for the command line (`--set NAME=VALUE`), sweep specs ("options")
// and Python (`options={...}`): the race's own options (RaceOptions' fields) and the tuning
// parameters a racer declares (Racer::params(), kept in RaceOptions::racer_params).
#pragma once

#include "vehsim/sim/racer.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace vehsim {

/// The race options that may be set by name: planner_iterations, planner_iterations_after_solution,
/// planner_time_s, give_up_s, collision_penalty and planner_threads (the seed is an argument of
/// its own everywhere).
const std::vector<OptionSpec>& race_option_specs();

/// The spec named `name` in `specs`, or null.
const OptionSpec* find_option_spec(const std::vector<OptionSpec>& specs, std::string_view name);

/// `value` if it fits `spec`: a whole number for kWhole, 0 or 1 for kFlag, finite and within
/// [min, max]. @throws InputError(file, field, ...) saying what was expected.
double checked_option_value(const OptionSpec& spec, double value, const std::string& file, const std::string& field);

/// Sets `name` to `value` on `options`: the RaceOptions field of that name, or else the racer's
/// parameter of that name (into options.racer_params), checked against `racer`'s spec.
/// @throws InputError(file, field, ...) for a name neither has, listing both, or a bad value.
void set_option(RaceOptions& options, const Racer& racer, const std::string& name, double value,
                const std::string& file, const std::string& field);

/// As set_option() for a name and value checked already: the field if it is a race option, else
/// the racer parameter.
void apply_option(RaceOptions& options, const std::string& name, double value);

/// Refuses racer parameters in `options` that `racer` does not declare or whose values do not fit.
/// @throws InputError(file, "racer_params.<name>", ...).
void check_racer_params(const RaceOptions& options, const Racer& racer, const std::string& file);

/// "name=value" split and set as set_option() does; `text` names the flag in errors.
/// @throws InputError(file, field, ...) for text without '=', a value that is not a number (or
/// true/false for a flag), or what set_option() throws.
void set_option_text(RaceOptions& options, const Racer& racer, const std::string& text, const std::string& file,
                     const std::string& field);

/// One line per option: name, kind, range, default and help (for `vehsim racers --params`).
std::string describe_options(const std::vector<OptionSpec>& specs);

}  // namespace vehsim
