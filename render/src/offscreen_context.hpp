// An off-screen OpenGL context (OSMesa or EGL, chosen at build time) and the read-back of its
// frame into an Image. Internal to vehsim_render.
#pragma once

#include "vehsim/render/snapshot.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace vehsim::detail {

/// An off-screen OpenGL context with an RGBA colour buffer of its own.
class OffscreenContext {
 public:
  virtual ~OffscreenContext() = default;
  /// Rows bottom to top, RGBA.
  virtual const std::vector<std::uint8_t>& pixels() const = 0;
  static std::unique_ptr<OffscreenContext> create(int width, int height);
};

/// Averages ss x ss blocks of the RGBA frame (W x H, rows bottom to top) into a width x height
/// image, flipping rows (GL's origin is the bottom left).
Image downsample(const std::vector<std::uint8_t>& px, int W, int H, int ss, int width, int height);

}  // namespace vehsim::detail
