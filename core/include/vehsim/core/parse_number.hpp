// Numbers read from text whole: the one way the readers of user files turn a token into a number.
#pragma once

#include <charconv>
#include <string_view>
#include <system_error>

namespace vehsim {

/// Reads `text` as one number of type T (an integer type or double): true only when all of it
/// is the number (no sign for unsigned types, no blanks, no trailing characters) and it fits T.
template <class T>
bool parse_number_exact(std::string_view text, T* value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

}  // namespace vehsim
