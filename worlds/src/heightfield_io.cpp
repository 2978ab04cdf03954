#include "heightfield_io.hpp"

#include "png_reader.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace vehsim {

namespace {

using nlohmann::json;

constexpr const char* kField = "heightfield";
constexpr int kMaxSmoothingSamples = 16;  // smoothing_m is at most this many sample spacings

std::string sub(const char* key) { return std::string(kField) + "." + key; }

/// A grid of samples read as an image: rows along z (j), columns along x (i).
struct Raster {
  int columns = 0, rows = 0;
  std::vector<double> value;  ///< row-major: value[r * columns + c]
};

/// Samples (i along x, j along z) from a raster whose column c is i and row r is j.
HeightField from_raster(const Raster& r, double scale, double offset) {
  HeightField hf;
  hf.x_nodes = r.columns;
  hf.z_nodes = r.rows;
  hf.height_m.resize(static_cast<std::size_t>(r.columns) * r.rows);
  for (int i = 0; i < r.columns; ++i)
    for (int j = 0; j < r.rows; ++j)
      hf.height_m[static_cast<std::size_t>(i) * r.rows + j] =
          offset + scale * r.value[static_cast<std::size_t>(j) * r.columns + i];
  return hf;
}

void check_size(int columns, int rows, const std::string& file, const std::string& field) {
  if (columns < 2 || rows < 2)
    throw InputError(
        file, field,
        "needs at least 2 samples per side, got " + std::to_string(columns) + " x " + std::to_string(rows));
  if (columns > kMaxHeightSamplesPerSide || rows > kMaxHeightSamplesPerSide ||
      static_cast<long long>(columns) * rows > kMaxHeightSamples)
    throw InputError(file, field,
                     std::to_string(columns) + " x " + std::to_string(rows) + " samples is more than the " +
                         std::to_string(kMaxHeightSamplesPerSide) + " per side and " +
                         std::to_string(kMaxHeightSamples) + " in all that vehsim takes");
}

/// Reads the header and the rows of a greyscale PNG into `bytes`; false with `why` otherwise.
/// Nothing here owns memory across the longjmp: `bytes` and `rows` belong to the caller.
bool read_png_rows(PngReader& r, std::FILE* f, png_uint_32* w, png_uint_32* h, int* depth, int* colour,
                   std::vector<png_byte>& bytes, std::vector<png_bytep>& rows, std::string& why) {
  if (setjmp(png_jmpbuf(r.png))) {
    why = r.message[0] ? r.message : "not a readable PNG";
    return false;
  }
  png_init_io(r.png, f);
  png_read_info(r.png, r.info);
  *w = png_get_image_width(r.png, r.info);
  *h = png_get_image_height(r.png, r.info);
  *depth = png_get_bit_depth(r.png, r.info);
  *colour = png_get_color_type(r.png, r.info);
  if (*colour != PNG_COLOR_TYPE_GRAY || (*depth != 8 && *depth != 16)) return true;  // refused by the caller
  if (*w < 2 || *h < 2 || *w > static_cast<png_uint_32>(kMaxHeightSamplesPerSide) ||
      *h > static_cast<png_uint_32>(kMaxHeightSamplesPerSide) || static_cast<long long>(*w) * *h > kMaxHeightSamples)
    return true;  // refused by the caller, before any row is read
  const std::size_t stride = static_cast<std::size_t>(*w) * (*depth / 8);
  bytes.resize(stride * *h);
  rows.resize(*h);
  for (png_uint_32 k = 0; k < *h; ++k) rows[k] = bytes.data() + k * stride;
  png_read_image(r.png, rows.data());
  png_read_end(r.png, nullptr);
  return true;
}

Raster read_png_grey(const std::string& path, const std::string& field) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, field, "cannot open for reading");
  PngReader r;
  if (!r.create()) {
    std::fclose(f);
    throw InputError(path, field, "cannot set up the PNG reader");
  }
  png_uint_32 w = 0, h = 0;
  int depth = 0, colour = 0;
  std::vector<png_byte> bytes;
  std::vector<png_bytep> rows;
  std::string why;
  const bool ok = read_png_rows(r, f, &w, &h, &depth, &colour, bytes, rows, why);
  std::fclose(f);
  if (!ok) throw InputError(path, field, "not a readable PNG (" + why + ")");
  if (colour != PNG_COLOR_TYPE_GRAY)
    throw InputError(path, field, "the PNG is not greyscale (8- or 16-bit grey without alpha is needed)");
  if (depth != 8 && depth != 16)
    throw InputError(path, field, "the PNG has " + std::to_string(depth) + "-bit samples; 8 or 16 are needed");
  check_size(static_cast<int>(w), static_cast<int>(h), path, field);
  Raster out{static_cast<int>(w), static_cast<int>(h), {}};
  out.value.resize(static_cast<std::size_t>(w) * h);
  const double full = depth == 16 ? 65535.0 : 255.0;
  for (std::size_t k = 0; k < out.value.size(); ++k)
    out.value[k] = (depth == 16 ? (bytes[2 * k] << 8 | bytes[2 * k + 1]) : bytes[k]) / full;
  return out;
}

/// One grid row per line; numbers separated by commas and/or white space, trailing separators
/// allowed; blank lines are skipped.
Raster read_text_grid(const std::string& path, const std::string& field) {
  std::string text;
  try {
    text = read_input_file(path);
  } catch (const InputError& e) {
    throw InputError(path, field, e.problem());
  }
  std::istringstream in(text);
  Raster out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    for (char& c : line)
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    std::istringstream s(line);
    std::vector<double> row;
    std::string tok;
    while (s >> tok) {
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || !std::isfinite(v))
        throw InputError(path, "line " + std::to_string(line_no), "'" + tok + "' is not a finite number");
      row.push_back(v);
    }
    if (row.empty()) continue;
    if (out.rows > 0 && static_cast<int>(row.size()) != out.columns)
      throw InputError(
          path, "line " + std::to_string(line_no),
          "has " + std::to_string(row.size()) + " values, the first row has " + std::to_string(out.columns));
    if (out.rows == 0) out.columns = static_cast<int>(row.size());
    if (out.columns > kMaxHeightSamplesPerSide || out.rows + 1 > kMaxHeightSamplesPerSide ||
        static_cast<long long>(out.columns) * (out.rows + 1) > kMaxHeightSamples)
      check_size(std::max(out.columns, 2), out.rows + 1, path, field);
    out.value.insert(out.value.end(), row.begin(), row.end());
    ++out.rows;
  }
  check_size(out.columns, out.rows, path, field);
  return out;
}

HeightField inline_heights(const json& heights, const std::string& world, double scale) {
  const std::string field = sub("heights");
  if (!heights.is_array()) throw InputError(world, field, "expected an array of rows (i along x)");
  const int ni = static_cast<int>(heights.size());
  const int nj = ni > 0 && heights[0].is_array() ? static_cast<int>(heights[0].size()) : 0;
  check_size(ni, nj, world, field);
  HeightField hf;
  hf.x_nodes = ni;
  hf.z_nodes = nj;
  hf.height_m.resize(static_cast<std::size_t>(ni) * nj);
  for (int i = 0; i < ni; ++i) {
    const json& row = heights[i];
    const std::string row_name = field + "[" + std::to_string(i) + "]";
    if (!row.is_array()) throw InputError(world, row_name, "expected an array");
    if (static_cast<int>(row.size()) != nj)
      throw InputError(world, row_name,
                       "has " + std::to_string(row.size()) + " values, the first row has " + std::to_string(nj));
    for (int j = 0; j < nj; ++j) {
      const json& v = row[j];
      const std::string cell = row_name + "[" + std::to_string(j) + "]";
      if (!v.is_number()) throw InputError(world, cell, "expected a number, got " + v.dump());
      const double h = scale * v.get<double>();
      if (!std::isfinite(h)) throw InputError(world, cell, "not a finite number");
      hf.height_m[static_cast<std::size_t>(i) * nj + j] = h;
    }
  }
  return hf;
}

double positive_number(const json& spec, const char* key, const std::string& world) {
  const json& v = spec.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()) || !(v.get<double>() > 0))
    throw InputError(world, sub(key), "expected a positive number, got " + v.dump());
  return v.get<double>();
}

/// [lo, hi] with lo < hi, both finite.
std::pair<double, double> height_range(const json& spec, const std::string& world) {
  const json& v = spec.at("height_range_m");
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    throw InputError(world, sub("height_range_m"), "expected [low, high] in metres");
  const double lo = v[0].get<double>(), hi = v[1].get<double>();
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
    throw InputError(world, sub("height_range_m"), "expected finite low < high, got " + v.dump());
  return {lo, hi};
}

void check_keys(const json& spec, const std::string& world) {
  for (const auto& [key, value] : spec.items())
    if (key != "file" && key != "heights" && key != "height_scale" && key != "height_range_m" && key != "smoothing_m")
      throw InputError(world, sub(key.c_str()),
                       "unknown key (expected file, heights, height_scale, height_range_m, smoothing_m)");
  if (spec.contains("file") == spec.contains("heights"))
    throw InputError(world, kField, "give exactly one of \"file\" and \"heights\"");
}

/// One pass of a Gaussian of `sigma` samples along one lattice axis (stride `step` between
/// neighbours, `n` samples per line), edges clamped.
void blur_axis(std::vector<double>& h, int lines, int n, std::size_t line_stride, std::size_t step, double sigma) {
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> w(2 * r + 1);
  double total = 0;
  for (int k = -r; k <= r; ++k) total += w[k + r] = std::exp(-0.5 * k * k / (sigma * sigma));
  std::vector<double> line(n);
  for (int l = 0; l < lines; ++l) {
    const std::size_t base = l * line_stride;
    for (int i = 0; i < n; ++i) line[i] = h[base + i * step];
    for (int i = 0; i < n; ++i) {
      double acc = 0;
      for (int k = -r; k <= r; ++k) acc += w[k + r] * line[std::clamp(i + k, 0, n - 1)];
      h[base + i * step] = acc / total;
    }
  }
}

/// The optional Gaussian smoothing of the samples, sigma in metres (0: none).
void smooth(HeightField& hf, const json& spec, const std::string& world, const TerrainGrid& grid) {
  if (!spec.contains("smoothing_m")) return;
  const json& v = spec.at("smoothing_m");
  const double sigma_m = v.is_number() ? v.get<double>() : -1;
  const double spacing_x = (grid.x_high_m - grid.x_low_m) / (hf.x_nodes - 1);
  const double spacing_z = (grid.z_high_m - grid.z_low_m) / (hf.z_nodes - 1);
  const double max_m = kMaxSmoothingSamples * std::min(spacing_x, spacing_z);
  if (!std::isfinite(sigma_m) || sigma_m < 0 || sigma_m > max_m)
    throw InputError(world, sub("smoothing_m"),
                     "expected a number of metres from 0 to " + std::to_string(kMaxSmoothingSamples) +
                         " sample spacings (" + std::to_string(max_m) + " m), got " + v.dump());
  if (sigma_m == 0) return;
  // Samples are stored ix * z_nodes + iz: along z the stride is 1, along x it is z_nodes.
  blur_axis(hf.height_m, hf.x_nodes, hf.z_nodes, hf.z_nodes, 1, sigma_m / spacing_z);
  blur_axis(hf.height_m, hf.z_nodes, hf.x_nodes, 1, hf.z_nodes, sigma_m / spacing_x);
}

HeightField read_samples(const json& spec, const std::string& world);

}  // namespace

HeightField read_heightfield(const json& spec, const std::string& world, const TerrainGrid& grid) {
  if (!spec.is_object()) throw InputError(world, kField, "expected an object");
  check_keys(spec, world);
  HeightField hf = read_samples(spec, world);
  smooth(hf, spec, world, grid);
  return hf;
}

namespace {

HeightField read_samples(const json& spec, const std::string& world) {
  if (spec.contains("heights")) {
    if (spec.contains("height_range_m"))
      throw InputError(world, sub("height_range_m"), "applies to PNG files only; inline heights are in metres");
    const double scale = spec.contains("height_scale") ? positive_number(spec, "height_scale", world) : 1.0;
    return inline_heights(spec.at("heights"), world, scale);
  }
  const json& file = spec.at("file");
  if (!file.is_string() || file.get<std::string>().empty())
    throw InputError(world, sub("file"), "expected a file name");
  const std::filesystem::path rel = file.get<std::string>();
  const std::string path = (std::filesystem::path(world).parent_path() / rel).string();
  if (rel.extension() == ".png" || rel.extension() == ".PNG") {
    if (spec.contains("height_scale"))
      throw InputError(world, sub("height_scale"), "applies to text grids; a PNG takes height_range_m");
    if (!spec.contains("height_range_m"))
      throw InputError(world, sub("height_range_m"), "missing: a PNG needs [low, high] in metres");
    const auto [lo, hi] = height_range(spec, world);
    return from_raster(read_png_grey(path, sub("file")), hi - lo, lo);
  }
  if (spec.contains("height_range_m"))
    throw InputError(world, sub("height_range_m"), "applies to PNG files; a text grid takes height_scale");
  const double scale = spec.contains("height_scale") ? positive_number(spec, "height_scale", world) : 1.0;
  return from_raster(read_text_grid(path, sub("file")), scale, 0.0);
}

}  // namespace

}  // namespace vehsim
