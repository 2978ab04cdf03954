// Output files a script can trust: written whole or not at all, every error reported.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace vehsim {

/// A file written into a temporary file beside `path` and renamed over it by commit(), so that a
/// killed or failed run leaves the previous file (or none), never a part. Every write, the flush
/// and the close are checked. Destroyed without commit(), the temporary is removed. Not copyable.
class AtomicFile {
 public:
  /// @throws InputError(path, "file", ...) when the temporary cannot be created, or `path` is a
  /// directory or exists as something other than a regular file (a device, say).
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The open temporary, for writers that take a FILE* (libpng).
  std::FILE* stream() { return f_; }
  /// The temporary's path, for writers that open a file by name (FFmpeg's muxers): close() the
  /// stream first, then let the writer fill the file; commit() puts it in place.
  const std::string& temp_path() const { return tmp_; }
  void write(std::string_view text);
  /// Flushes and closes the temporary. @throws InputError(path, "file", ...) on any error so far
  /// (a full device, say) or in these steps.
  void close();
  /// close() if still open, then renames into place. @throws InputError(path, "file", ...).
  void commit();

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
};

/// Before any work: refuses an output file whose directory does not exist or that is a directory
/// or a non-regular file. @throws InputError(path, flag, ...).
void check_output_file(const std::string& path, const std::string& flag);
/// Before any work: refuses an output directory that exists as something else, or whose nearest
/// existing ancestor is not a directory. @throws InputError(dir, flag, ...).
void check_output_dir(const std::string& dir, const std::string& flag);

}  // namespace vehsim
