#include "vehsim/core/output_file.hpp"

#include "vehsim/core/error.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace vehsim {

namespace fs = std::filesystem;

namespace {

std::string why(int err) { return std::strerror(err); }

/// The path is a directory or exists as something other than a regular file.
void refuse_non_regular(const std::string& path, const std::string& field) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return;
  if (fs::is_directory(st)) throw InputError(path, field, "is a directory, not a file");
  if (!fs::is_regular_file(st)) throw InputError(path, field, "exists and is not a regular file");
}

/// The directory a file path lies in ("." for a bare name).
fs::path directory_of(const fs::path& p) { return p.has_parent_path() ? p.parent_path() : fs::path("."); }

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  refuse_non_regular(path, "file");
  const fs::path p(path);
  std::string name = ".";
  name.append(p.filename().string()).append(".XXXXXX");
  std::string tmpl = (directory_of(p) / name).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw InputError(path, "file", "cannot create a file beside it (" + why(errno) + ")");
  tmp_ = tmpl;
  ::fchmod(fd, 0644);
  f_ = ::fdopen(fd, "wb");
  if (!f_) {
    ::close(fd);
    ::unlink(tmp_.c_str());
    throw InputError(path, "file", "cannot open for writing");
  }
}

AtomicFile::~AtomicFile() {
  if (f_) std::fclose(f_);
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
}

void AtomicFile::write(std::string_view text) {
  if (f_ && !text.empty()) std::fwrite(text.data(), 1, text.size(), f_);
}

void AtomicFile::close() {
  if (!f_) return;
  const bool failed = std::ferror(f_) != 0;
  const int flushed = std::fflush(f_);
  const int flush_err = errno;
  const int closed = std::fclose(f_);
  const int close_err = errno;
  f_ = nullptr;
  if (failed || flushed != 0 || closed != 0)
    throw InputError(path_, "file", "cannot write (" + why(flushed != 0 ? flush_err : close_err) + ")");
}

void AtomicFile::commit() {
  if (tmp_.empty()) throw InputError(path_, "file", "already written");
  close();
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw InputError(path_, "file", "cannot put in place (" + why(errno) + ")");
  tmp_.clear();
}

void check_output_file(const std::string& path, const std::string& flag) {
  if (path.empty()) throw InputError(path, flag, "empty path");
  refuse_non_regular(path, flag);
  const fs::path dir = directory_of(path);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(path, flag, "its directory " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0) throw InputError(path, flag, "its directory is not writable");
}

void check_output_dir(const std::string& dir, const std::string& flag) {
  if (dir.empty()) throw InputError(dir, flag, "empty path");
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  if (fs::exists(p, ec) && !fs::is_directory(p, ec)) throw InputError(dir, flag, "exists and is not a directory");
  while (!fs::exists(p, ec) && p.has_parent_path() && p != p.parent_path()) p = p.parent_path();
  if (!fs::is_directory(p, ec)) throw InputError(dir, flag, p.string() + " is not a directory");
  if (::access(p.c_str(), W_OK) != 0) throw InputError(dir, flag, p.string() + " is not writable");
}

}  // namespace vehsim
