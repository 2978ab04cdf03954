// libpng's classic reader with its errors turned into a message. Private to vehsim_worlds.
#pragma once

#include <png.h>

#include <cstdio>

namespace vehsim {

/// libpng's classic reader, errors turned into a message (libpng reports them by longjmp).
struct PngReader {
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[256] = "";
  ~PngReader() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
  static void on_error(png_structp p, png_const_charp msg) {
    auto* self = static_cast<PngReader*>(png_get_error_ptr(p));
    std::snprintf(self->message, sizeof self->message, "%s", msg);
    png_longjmp(p, 1);
  }
  static void on_warning(png_structp, png_const_charp) {}
  /// Sets up libpng's read and info structures; false when it cannot.
  bool create() {
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, this, on_error, on_warning);
    if (png) info = png_create_info_struct(png);
    return png && info;
  }
};

}  // namespace vehsim
