// The one error type for bad input: files, fields, command-line options, plugins.
#pragma once

#include <stdexcept>
#include <string>

namespace vehsim {

/// Bad input: names the file and the field so that the message alone tells the user what to fix.
/// The command line prints what() as one line and exits with status 2.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& field, const std::string& what)
      : std::runtime_error(file + ": field '" + field + "': " + what), file_(file), field_(field), problem_(what) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  /// What is wrong, without the file and field.
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string field_;
  std::string problem_;
};

}  // namespace vehsim
