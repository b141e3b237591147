#include "frame_output.h"

#include <chrono>
#include <utility>

namespace raio::app {
namespace {

class Timer {
 public:
  explicit Timer(double& into) : into_(into), t0_(std::chrono::steady_clock::now()) {}
  ~Timer() { into_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count(); }
  Timer(const Timer&) = delete;
  Timer& operator=(const Timer&) = delete;

 private:
  double& into_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

const char* const kOutputFormatsHelp =
    "Output formats (-o FILE, chosen by its extension; any format OpenImageIO writes):\n"
    "  display-referred, after --exposure/--tonemap, sRGB-encoded:\n"
    "    .png .tif/.tiff .sgi .dpx .rla  8 bits per channel, or 16 with --bit-depth 16\n"
    "    .ppm/.pnm                       8 bits (16 only where OpenImageIO's PNM writer holds them: 2.4's does not)\n"
    "    .jpg .bmp .tga .webp .gif ...   8 bits per channel (any other format OpenImageIO writes)\n"
    "  linear radiance (no display transform):\n"
    "    .exr                            float, or half with --exr-type half (Z and primid stay float);\n"
    "                                    the only format for --aov; a crop is its data window\n"
    "                                    (--alpha: A, colour premultiplied as rendered)\n"
    "    .hdr                            RGBE: each channel within 1/128 of the pixel's largest\n"
    "    .tif with --bit-depth 32        float\n"
    "  Refused before rendering: --bit-depth 16 where a format holds 8, --bit-depth on .exr/.hdr,\n"
    "  --exr-type on anything but .exr, --aov on anything but .exr, --alpha on anything but .png\n"
    "  (RGBA, unassociated alpha) and .exr, extensions OpenImageIO cannot\n"
    "  write (and .pgm/.pbm, .iff, .heic, .zfile). Every format but EXR holds a crop's pixels alone.\n";

FrameOutput::FrameOutput(std::filesystem::path path, ImageFormat format, const PixelRect& region,
                         std::uint32_t full_width, std::uint32_t full_height, std::vector<std::string> aovs,
                         const DisplayTransform& display, const OutputOptions& options)
    : path_(std::move(path)),
      format_(format),
      region_(region),
      full_width_(full_width),
      full_height_(full_height),
      aovs_(std::move(aovs)),
      display_(display),
      options_(options) {}

ImageWriter& FrameOutput::writer() {
  if (!writer_)
    writer_.emplace(path_, region_.w, region_.h, aovs_, ImagePlacement{region_.x, region_.y, full_width_, full_height_},
                    options_);
  return *writer_;
}

void FrameOutput::write(std::span<const glm::vec3> radiance, std::span<const gpu::AovItem> aov) {
  Timer t(write_ms_);
  const bool unassociate = options_.alpha && !format_.linear;
  if (format_.linear || (display_.identity() && !unassociate)) {
    writer().write(radiance, aov);
    return;
  }
  shown_.assign(radiance.begin(), radiance.end());
  // PNG's alpha is unassociated: the colour of the covered part alone, before the display
  // transform (exact with the default black background, which adds nothing where rays miss).
  if (unassociate)
    for (std::size_t i = 0; i < shown_.size(); ++i)
      if (aov[i].alpha > 0.0f) shown_[i] /= aov[i].alpha;
  apply_display_transform(shown_, display_);
  writer().write(shown_, aov);
}

void FrameOutput::finish() {
  Timer t(write_ms_);
  writer().finish();
}

}  // namespace raio::app
