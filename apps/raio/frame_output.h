// The image file a render streams into, shared by `raio render` and --crops-from-stdin: bands
// arrive from the renderer's sink and go to the streamed ImageWriter; bands of display-referred
// formats (PNG, JPEG, TIFF, ...) pass through the display transform first (EXR, HDR and 32-bit
// TIFF stay linear); a crop is placed in the full frame (EXR's data window inside the display
// window). The file is opened with the first band, so a frame
// that fails before (every device lost) leaves no half-begun file, and it only becomes `path`
// at finish().
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/display_transform.h"
#include "engine/image_io.h"
#include "engine/pixel_rect.h"

namespace raio::app {

// The formats `raio render -o` writes and the rules for them, for --help.
extern const char* const kOutputFormatsHelp;

class FrameOutput {
 public:
  // region: the pixels rendered, in the full_width x full_height frame.
  // format and options: check_output_path's answer and what it was asked.
  FrameOutput(std::filesystem::path path, ImageFormat format, const PixelRect& region, std::uint32_t full_width,
              std::uint32_t full_height, std::vector<std::string> aovs, const DisplayTransform& display,
              const OutputOptions& options = {});

  // The renderer's sink: the next pixels of the region in row-major order.
  void write(std::span<const glm::vec3> radiance, std::span<const gpu::AovItem> aov);
  void finish();
  double write_ms() const { return write_ms_; }  // spent in write() and finish()

  // Opened on first use: metadata (samples reached, render time) is set before the first band.
  ImageWriter& writer();

 private:
  std::filesystem::path path_;
  ImageFormat format_;
  PixelRect region_;
  std::uint32_t full_width_, full_height_;
  std::vector<std::string> aovs_;
  DisplayTransform display_;
  OutputOptions options_;
  std::optional<ImageWriter> writer_;
  std::vector<glm::vec3> shown_;
  double write_ms_ = 0.0;
};

}  // namespace raio::app
