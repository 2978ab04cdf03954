#include "offscreen_context.hpp"

#include <GL/gl.h>
#if defined(VEHSIM_RENDER_OSMESA)
#include <GL/osmesa.h>
#elif defined(VEHSIM_RENDER_EGL)
#include <EGL/egl.h>
#include <EGL/eglext.h>
#else
#error "vehsim_render needs an off-screen backend: VEHSIM_RENDER_OSMESA or VEHSIM_RENDER_EGL"
#endif

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vehsim::detail {

#if defined(VEHSIM_RENDER_OSMESA)
class OsMesaContext : public OffscreenContext {
 public:
  OsMesaContext(int w, int h) : buffer_(static_cast<std::size_t>(w) * h * 4) {
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!ctx_) throw std::runtime_error("off-screen rendering: OSMesa could not create a context");
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, w, h)) {
      OSMesaDestroyContext(ctx_);
      throw std::runtime_error("off-screen rendering: OSMesa could not bind a " + std::to_string(w) + "x" +
                               std::to_string(h) + " buffer");
    }
  }
  ~OsMesaContext() override { OSMesaDestroyContext(ctx_); }
  const std::vector<std::uint8_t>& pixels() const override {
    glFinish();
    return buffer_;
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<std::uint8_t> buffer_;
};

std::unique_ptr<OffscreenContext> OffscreenContext::create(int w, int h) {
  return std::make_unique<OsMesaContext>(w, h);
}

#elif defined(VEHSIM_RENDER_EGL)
/// EGL on Mesa's surfaceless platform with a pbuffer: no window system, no GPU needed.
class EglContext : public OffscreenContext {
 public:
  EglContext(int w, int h) : w_(w), h_(h), buffer_(static_cast<std::size_t>(w) * h * 4) {
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) fail("no eglGetPlatformDisplayEXT");
    dpy_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (dpy_ == EGL_NO_DISPLAY || !eglInitialize(dpy_, &major, &minor)) fail("no surfaceless EGL display");
    eglBindAPI(EGL_OPENGL_API);
    const EGLint config_attr[] = {EGL_SURFACE_TYPE,
                                  EGL_PBUFFER_BIT,
                                  EGL_RED_SIZE,
                                  8,
                                  EGL_GREEN_SIZE,
                                  8,
                                  EGL_BLUE_SIZE,
                                  8,
                                  EGL_ALPHA_SIZE,
                                  8,
                                  EGL_DEPTH_SIZE,
                                  24,
                                  EGL_RENDERABLE_TYPE,
                                  EGL_OPENGL_BIT,
                                  EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglChooseConfig(dpy_, config_attr, &config, 1, &n) || n < 1) fail("no RGBA8 + depth24 pbuffer config");
    const EGLint surface_attr[] = {EGL_WIDTH, w, EGL_HEIGHT, h, EGL_NONE};
    surface_ = eglCreatePbufferSurface(dpy_, config, surface_attr);
    ctx_ = eglCreateContext(dpy_, config, EGL_NO_CONTEXT, nullptr);
    if (surface_ == EGL_NO_SURFACE || ctx_ == EGL_NO_CONTEXT || !eglMakeCurrent(dpy_, surface_, surface_, ctx_))
      fail("could not make a " + std::to_string(w) + "x" + std::to_string(h) + " pbuffer current");
  }
  ~EglContext() override {
    if (dpy_ != EGL_NO_DISPLAY) {
      eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (ctx_ != EGL_NO_CONTEXT) eglDestroyContext(dpy_, ctx_);
      if (surface_ != EGL_NO_SURFACE) eglDestroySurface(dpy_, surface_);
    }
  }
  const std::vector<std::uint8_t>& pixels() const override {
    glFinish();
    glReadPixels(0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, buffer_.data());  // rows bottom to top
    return buffer_;
  }

 private:
  [[noreturn]] void fail(const std::string& what) { throw std::runtime_error("off-screen rendering: EGL: " + what); }
  int w_, h_;
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLSurface surface_ = EGL_NO_SURFACE;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  mutable std::vector<std::uint8_t> buffer_;
};

std::unique_ptr<OffscreenContext> OffscreenContext::create(int w, int h) { return std::make_unique<EglContext>(w, h); }
#endif

namespace {

/// downsample() for ss = 2, the default, in one pass over each pair of rows (a video frame's
/// most expensive step when done by the general loop).
void downsample_2x2(const std::vector<std::uint8_t>& px, int W, int H, Image& img) {
  for (int row = 0; row < img.height; ++row) {
    const std::uint8_t* a = &px[static_cast<std::size_t>(H - 1 - 2 * row) * W * 4];
    const std::uint8_t* b = a - static_cast<std::ptrdiff_t>(W) * 4;  // the next image row: GL's row below
    std::uint8_t* dst = &img.rgb[static_cast<std::size_t>(row) * img.width * 3];
    for (int col = 0; col < img.width; ++col, a += 8, b += 8, dst += 3)
      for (int c = 0; c < 3; ++c) dst[c] = static_cast<std::uint8_t>((a[c] + a[c + 4] + b[c] + b[c + 4] + 2) >> 2);
  }
}

}  // namespace

Image downsample(const std::vector<std::uint8_t>& px, int W, int H, int ss, int width, int height) {
  Image img;
  img.width = width;
  img.height = height;
  img.rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
  if (ss == 2 && W == 2 * width && H == 2 * height) {
    downsample_2x2(px, W, H, img);
    return img;
  }
  std::vector<int> sum(static_cast<std::size_t>(img.width) * 3);
  for (int row = 0; row < img.height; ++row) {
    std::fill(sum.begin(), sum.end(), 0);
    for (int a = 0; a < ss; ++a) {
      const std::uint8_t* src = &px[static_cast<std::size_t>(H - 1 - (row * ss + a)) * W * 4];
      for (int col = 0; col < img.width; ++col)
        for (int b = 0; b < ss; ++b, src += 4) {
          sum[col * 3] += src[0];
          sum[col * 3 + 1] += src[1];
          sum[col * 3 + 2] += src[2];
        }
    }
    std::uint8_t* dst = &img.rgb[static_cast<std::size_t>(row) * img.width * 3];
    const int n = ss * ss;
    for (int k = 0; k < img.width * 3; ++k) dst[k] = static_cast<std::uint8_t>((sum[k] + n / 2) / n);
  }
  return img;
}

}  // namespace vehsim::detail
