// Frames encoded into a video file with FFmpeg's libraries: H.264 in MP4, or an animated GIF.
// Internal to vehsim_render.
#pragma once

#include "vehsim/render/snapshot.hpp"

#include <memory>
#include <string>

namespace vehsim::detail {

/// Refuses a path that does not end in ".mp4" or ".gif" (any case). @throws InputError(path, "video", ...).
void check_video_container(const std::string& path);

/// A video file written a frame at a time and put in place whole by finish(): H.264 (libx264,
/// yuv420p) in MP4 for a path ending in ".mp4", an animated GIF (a 256-colour palette made from
/// the first frame) for ".gif". Frames are encoded as they come, none is held. Destroyed before
/// finish(), it leaves no file.
class VideoEncoder {
 public:
  /// @throws InputError(path, "video", ...) for another extension or when the encoder or the file
  /// cannot be opened.
  VideoEncoder(const std::string& path, int width, int height, double fps);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// Encodes the next frame (of the size given). @throws InputError when encoding or writing fails.
  void add(const Image& frame);
  /// Flushes the encoder, writes the file's index and renames it into place.
  /// @throws InputError when writing fails.
  void finish();
  /// Frames added so far.
  long frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vehsim::detail
