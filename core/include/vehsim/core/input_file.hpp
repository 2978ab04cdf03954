// Input files read within stated limits: whole (worlds, saved runs, baselines) or line by line
// (results files, trajectories), so that no input makes vehsim hold much more than the input.
#pragma once

#include <cstddef>
#include <fstream>
#include <string>

namespace vehsim {

/// Largest file vehsim reads whole (a world, a heightfield text grid, a saved run, a baseline).
constexpr unsigned long long kMaxInputFileBytes = 256ull << 20;

/// The whole of an input file, at most kMaxInputFileBytes. A regular file over the limit is
/// refused before it is read; a device or a pipe is read in chunks and cut off at the limit, so
/// the most held is the limit itself. @throws InputError(path, "file", ...) for a missing or
/// unreadable file, a directory, or one over the limit.
std::string read_input_file(const std::string& path);

/// Reads a text file one line at a time, each line at most `max_line_bytes` (without its '\n'),
/// so that a file of any length is read in the memory of its longest line.
class LineReader {
 public:
  /// @throws InputError(path, "file", ...) for a missing or unreadable file or a directory.
  LineReader(const std::string& path, std::size_t max_line_bytes);
  /// The next line into `line` (a last line without '\n' included); false at the end.
  /// @throws InputError(path, "line N", ...) for a line over the limit; the reader has then
  /// skipped that line, so a caller that forgives it may read on.
  bool next(std::string& line);
  /// 1-based number of the line next() returned last.
  std::size_t line_number() const { return line_number_; }

 private:
  std::string path_;
  std::size_t max_line_bytes_;
  std::ifstream in_;
  std::size_t line_number_ = 0;
};

}  // namespace vehsim
