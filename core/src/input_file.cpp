#include "vehsim/core/input_file.hpp"

#include "vehsim/core/error.hpp"

#include <filesystem>
#include <vector>

namespace vehsim {

namespace fs = std::filesystem;

namespace {

std::string megabytes(unsigned long long bytes) { return std::to_string(bytes >> 20) + " MB"; }

[[noreturn]] void refuse_too_large(const std::string& path) {
  throw InputError(path, "file",
                   "is larger than " + megabytes(kMaxInputFileBytes) + ", the most vehsim reads from one input file");
}

/// Opens `path` for reading. @throws InputError for a directory or a file that cannot be opened.
std::ifstream open_input(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "file", "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "file", "cannot open for reading");
  return in;
}

}  // namespace

std::string read_input_file(const std::string& path) {
  std::ifstream in = open_input(path);
  std::error_code ec;
  std::string out;
  if (fs::is_regular_file(path, ec)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > kMaxInputFileBytes) refuse_too_large(path);
    if (!ec) out.reserve(size);
  }
  constexpr std::size_t kChunk = 1 << 20;
  std::vector<char> buf(kChunk);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    if (out.size() + n > kMaxInputFileBytes) refuse_too_large(path);  // checked before it is held
    out.append(buf.data(), n);
  }
  if (in.bad()) throw InputError(path, "file", "read error");
  return out;
}

LineReader::LineReader(const std::string& path, std::size_t max_line_bytes)
    : path_(path), max_line_bytes_(max_line_bytes), in_(open_input(path)) {}

bool LineReader::next(std::string& line) {
  line.clear();
  std::streambuf* buf = in_.rdbuf();
  bool any = false, too_long = false;
  for (;;) {
    const int c = buf->sbumpc();
    if (c == std::char_traits<char>::eof()) break;
    any = true;
    if (c == '\n') break;
    if (line.size() < max_line_bytes_)
      line.push_back(static_cast<char>(c));
    else
      too_long = true;  // read on to the line's end, holding no more of it
  }
  if (!any) return false;
  ++line_number_;
  if (too_long) {
    line.clear();
    throw InputError(path_, "line " + std::to_string(line_number_),
                     "is longer than " + std::to_string(max_line_bytes_) + " bytes, the most vehsim reads as one line");
  }
  return true;
}

}  // namespace vehsim
