// PNG files: written whole through AtomicFile (libpng), read with libpng's simplified API.
#include "vehsim/core/error.hpp"
#include "vehsim/core/output_file.hpp"
#include "vehsim/render/snapshot.hpp"

#include <png.h>

#include <cstdio>
#include <stdexcept>

namespace vehsim {

void write_png(const Image& img, const std::string& path) {
  AtomicFile out(path);  // the PNG appears whole or not at all
  std::FILE* f = out.stream();
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path, "file", "PNG encoding failed");
  }
  png_init_io(png, f);
  png_set_compression_level(png, 2);  // fast; snapshots are mostly flat colour
  png_set_filter(png, 0, PNG_FILTER_SUB);
  png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int row = 0; row < img.height; ++row)
    png_write_row(png, const_cast<png_bytep>(&img.rgb[static_cast<std::size_t>(row) * img.width * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  out.commit();
}

Image read_png(const std::string& path) {
  png_image pi{};
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&pi, path.c_str())) throw std::runtime_error(path + ": not a readable PNG");
  pi.format = PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(pi.width);
  img.height = static_cast<int>(pi.height);
  img.rgb.resize(PNG_IMAGE_SIZE(pi));
  if (!png_image_finish_read(&pi, nullptr, img.rgb.data(), 0, nullptr)) {
    png_image_free(&pi);
    throw std::runtime_error(path + ": PNG decoding failed");
  }
  return img;
}

}  // namespace vehsim
