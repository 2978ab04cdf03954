// The command line's own names for the fields that library errors name.
#pragma once

#include "vehsim/core/error.hpp"

#include <initializer_list>
#include <utility>

namespace vehsim {

/// Runs `f`; an InputError it throws for one of the `fields` is thrown again naming that field's
/// command-line flag instead ({"results file", "--out"}, say), with the same file and problem.
template <class F>
auto with_flag_names(std::initializer_list<std::pair<const char*, const char*>> fields, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    for (const auto& [field, flag] : fields)
      if (e.field() == field) throw InputError(e.file(), flag, e.problem());
    throw;
  }
}

}  // namespace vehsim
