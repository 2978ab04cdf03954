#include "video_encoder.hpp"

#include "vehsim/core/error.hpp"
#include "vehsim/core/output_file.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace vehsim::detail {

namespace {

/// x264's speed preset and quality: "veryfast" encodes 720p several times faster than real time
/// on one core; CRF 20 keeps thin lines and small text legible.
constexpr const char* kH264Preset = "veryfast";
constexpr const char* kH264Crf = "20";
/// Encoder threads, fixed so that the same frames give the same file on any machine.
constexpr int kEncoderThreads = 2;
constexpr int kGopFrames = 60;  // a key frame every 2 s at 30 fps, for seeking
/// The GIF palette: a 6 x 6 x 6 colour cube and the first frame's most common other colours.
constexpr int kCubeLevels = 6;
constexpr int kPaletteSize = 256;

std::string av_error(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(err, buf, sizeof buf);
  return buf;
}

enum class Container { kMp4, kGif };

Container container_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".mp4") return Container::kMp4;
  if (ext == ".gif") return Container::kGif;
  throw InputError(path, "video", "expected a file ending in .mp4 (H.264) or .gif, got '" + ext + "'");
}

/// The palette a GIF's frames share, and each 15-bit colour's nearest entry in it.
class GifPalette {
 public:
  /// The cube, then the most common colours of `first` that the cube does not hold closely.
  explicit GifPalette(const Image& first) {
    for (int r = 0; r < kCubeLevels; ++r)
      for (int g = 0; g < kCubeLevels; ++g)
        for (int b = 0; b < kCubeLevels; ++b) add(level(r), level(g), level(b));
    std::vector<std::pair<int, int>> counts(1 << 15);
    for (int k = 0; k < (1 << 15); ++k) counts[k] = {0, k};
    for (std::size_t i = 0; i + 2 < first.rgb.size(); i += 3) ++counts[key(&first.rgb[i])].first;
    std::sort(counts.begin(), counts.end(), std::greater<>());
    for (const auto& [n, k] : counts) {
      if (n == 0 || colours_.size() == kPaletteSize) break;
      const int r = (k >> 10) << 3 | 4, g = ((k >> 5) & 31) << 3 | 4, b = (k & 31) << 3 | 4;
      if (distance(nearest(r, g, b), r, g, b) > 3 * 8 * 8) add(r, g, b);
    }
    while (colours_.size() < kPaletteSize) add(0, 0, 0);
    for (int k = 0; k < (1 << 15); ++k)
      lut_[k] = static_cast<std::uint8_t>(nearest((k >> 10) << 3 | 4, ((k >> 5) & 31) << 3 | 4, (k & 31) << 3 | 4));
  }
  std::uint8_t index(const std::uint8_t* rgb) const { return lut_[key(rgb)]; }
  /// Entry k as FFmpeg's PAL8 palette holds it: 0xAARRGGBB in native order.
  std::uint32_t argb(int k) const {
    const auto& c = colours_[k];
    return 0xff000000u | static_cast<std::uint32_t>(c[0]) << 16 | static_cast<std::uint32_t>(c[1]) << 8 | c[2];
  }

 private:
  static int level(int k) { return k * 255 / (kCubeLevels - 1); }
  static int key(const std::uint8_t* p) { return (p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3); }
  void add(int r, int g, int b) { colours_.push_back({r, g, b}); }
  int distance(int k, int r, int g, int b) const {
    const auto& c = colours_[k];
    return (c[0] - r) * (c[0] - r) + (c[1] - g) * (c[1] - g) + (c[2] - b) * (c[2] - b);
  }
  int nearest(int r, int g, int b) const {
    int best = 0;
    for (int k = 1; k < static_cast<int>(colours_.size()); ++k)
      if (distance(k, r, g, b) < distance(best, r, g, b)) best = k;
    return best;
  }
  std::vector<std::array<int, 3>> colours_;
  std::array<std::uint8_t, 1 << 15> lut_{};
};

}  // namespace

void check_video_container(const std::string& path) { container_of(path); }

/// FFmpeg says nothing on stderr: every error comes back as a status and is reported in one line.
void quiet_ffmpeg() {
  static const bool once = (av_log_set_level(AV_LOG_QUIET), true);
  (void)once;
}

struct VideoEncoder::Impl {
  std::string path;
  Container container;
  int width, height;
  AtomicFile file;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  std::unique_ptr<GifPalette> palette;
  long frames = 0;
  bool io_open = false;

  Impl(const std::string& p, int w, int h) : path(p), container(container_of(p)), width(w), height(h), file(p) {
    quiet_ffmpeg();
    file.close();  // FFmpeg writes the temporary by its name
  }
  ~Impl() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format && io_open) avio_closep(&format->pb);
    avformat_free_context(format);
  }

  [[noreturn]] void fail(const std::string& what, int err) const {
    throw InputError(path, "video", what + " (" + av_error(err) + ")");
  }
  void check(int err, const std::string& what) const {
    if (err < 0) fail(what, err);
  }

  void open(double fps) {
    const bool mp4 = container == Container::kMp4;
    check(avformat_alloc_output_context2(&format, nullptr, mp4 ? "mp4" : "gif", file.temp_path().c_str()),
          "cannot make the container");
    const AVCodec* enc = mp4 ? avcodec_find_encoder_by_name("libx264") : avcodec_find_encoder(AV_CODEC_ID_GIF);
    if (!enc) throw InputError(path, "video", std::string("FFmpeg has no ") + (mp4 ? "libx264" : "GIF") + " encoder");
    stream = avformat_new_stream(format, nullptr);
    codec = avcodec_alloc_context3(enc);
    if (!stream || !codec) throw InputError(path, "video", "out of memory");
    const AVRational rate = av_d2q(fps, 100000);
    codec->width = width;
    codec->height = height;
    codec->time_base = av_inv_q(rate);
    codec->framerate = rate;
    codec->pix_fmt = mp4 ? AV_PIX_FMT_YUV420P : AV_PIX_FMT_PAL8;
    codec->gop_size = kGopFrames;
    codec->max_b_frames = 0;  // every frame shown as encoded: no reordering delay trimmed by the MP4 edit list
    codec->thread_count = kEncoderThreads;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if (mp4) {
      av_opt_set(codec->priv_data, "preset", kH264Preset, 0);
      av_opt_set(codec->priv_data, "crf", kH264Crf, 0);
    }
    check(avcodec_open2(codec, enc, nullptr), "cannot open the encoder");
    check(avcodec_parameters_from_context(stream->codecpar, codec), "cannot describe the stream");
    stream->time_base = codec->time_base;
    check(avio_open(&format->pb, file.temp_path().c_str(), AVIO_FLAG_WRITE), "cannot open the file");
    io_open = true;
    AVDictionary* options = nullptr;
    if (mp4) av_dict_set(&options, "movflags", "+faststart", 0);  // the index first: plays while loading
    const int err = avformat_write_header(format, &options);
    av_dict_free(&options);
    check(err, "cannot write the header");
    frame = av_frame_alloc();
    packet = av_packet_alloc();
    if (!frame || !packet) throw InputError(path, "video", "out of memory");
    frame->format = codec->pix_fmt;
    frame->width = width;
    frame->height = height;
    check(av_frame_get_buffer(frame, 0), "cannot allocate a frame");
    if (mp4) {
      sws = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr,
                           nullptr, nullptr);
      if (!sws) throw InputError(path, "video", "cannot convert RGB to YUV");
    }
  }

  /// Fills the frame from the image: YUV through swscale, or palette indices for a GIF.
  void fill(const Image& img) {
    check(av_frame_make_writable(frame), "cannot write a frame");
    if (container == Container::kMp4) {
      const std::uint8_t* src[1] = {img.rgb.data()};
      const int stride[1] = {3 * width};
      sws_scale(sws, src, stride, 0, height, frame->data, frame->linesize);
      return;
    }
    if (!palette) palette = std::make_unique<GifPalette>(img);
    auto* pal = reinterpret_cast<std::uint32_t*>(frame->data[1]);
    for (int k = 0; k < kPaletteSize; ++k) pal[k] = palette->argb(k);
    for (int row = 0; row < height; ++row) {
      std::uint8_t* dst = frame->data[0] + static_cast<std::ptrdiff_t>(row) * frame->linesize[0];
      const std::uint8_t* src = &img.rgb[static_cast<std::size_t>(row) * width * 3];
      for (int col = 0; col < width; ++col) dst[col] = palette->index(src + 3 * col);
    }
  }

  /// Sends a frame (null: the end) and writes every packet the encoder has ready.
  void send(AVFrame* f) {
    check(avcodec_send_frame(codec, f), "cannot encode a frame");
    for (;;) {
      const int err = avcodec_receive_packet(codec, packet);
      if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
      check(err, "cannot encode a frame");
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(format, packet), "cannot write");
    }
  }
};

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>(path, width, height)) {
  if (width % 2 || height % 2) throw InputError(path, "video", "width and height must be even");
  impl_->open(fps);
}

VideoEncoder::~VideoEncoder() = default;

void VideoEncoder::add(const Image& img) {
  if (img.width != impl_->width || img.height != impl_->height)
    throw std::invalid_argument("VideoEncoder::add: a frame of another size");
  impl_->fill(img);
  impl_->frame->pts = impl_->frames++;
  impl_->send(impl_->frame);
}

void VideoEncoder::finish() {
  impl_->send(nullptr);
  impl_->check(av_write_trailer(impl_->format), "cannot finish the file");
  impl_->io_open = false;
  impl_->check(avio_closep(&impl_->format->pb), "cannot write");
  impl_->file.commit();
}

long VideoEncoder::frames() const { return impl_->frames; }

}  // namespace vehsim::detail
