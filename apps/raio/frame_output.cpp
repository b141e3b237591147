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

FrameOutput::FrameOutput(std::filesystem::path path, ImageFormat format, const PixelRect& region,
                         std::uint32_t full_width, std::uint32_t full_height, std::vector<std::string> aovs,
                         const DisplayTransform& display)
    : path_(std::move(path)),
      format_(format),
      region_(region),
      full_width_(full_width),
      full_height_(full_height),
      aovs_(std::move(aovs)),
      display_(display) {}

ImageWriter& FrameOutput::writer() {
  if (!writer_) writer_.emplace(path_, region_.w, region_.h, aovs_, ImagePlacement{region_.x, region_.y, full_width_, full_height_});
  return *writer_;
}

void FrameOutput::write(std::span<const glm::vec3> radiance, std::span<const gpu::AovItem> aov) {
  Timer t(write_ms_);
  if (format_ != ImageFormat::png || display_.identity()) {
    writer().write(radiance, aov);
    return;
  }
  shown_.assign(radiance.begin(), radiance.end());
  apply_display_transform(shown_, display_);
  writer().write(shown_, aov);
}

void FrameOutput::finish() {
  Timer t(write_ms_);
  writer().finish();
}

}  // namespace raio::app
