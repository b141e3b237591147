#include "crop_stream.h"

#include <chrono>

#include <nlohmann/json.hpp>

#include "crop_option.h"
#include "engine/error.h"
#include "engine/image_io.h"
#include "frame_output.h"

namespace raio::app {
namespace {

void answer(std::FILE* out, const nlohmann::json& j) {
  const std::string line = j.dump() + "\n";
  std::fwrite(line.data(), 1, line.size(), out);
  std::fflush(out);
}

double ms_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

void serve_crops(RenderJob& job, TileScheduler& devices, const std::vector<std::string>& aovs,
                 const DisplayTransform& display, const std::function<void()>& check_validation, std::istream& in,
                 std::FILE* out, const OutputOptions& options) {
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      const std::size_t space = line.find(' ');
      if (space == std::string::npos || space + 1 == line.size())
        throw Error("--crops-from-stdin", "expected 'X0,Y0,X1,Y1 OUTPUT', got '" + line + "'");
      const std::string output = line.substr(space + 1);
      // Only the region changes between crops: the prepared scene (and its BVH) is reused.
      job.settings.region = parse_crop(line.substr(0, space), job.settings.width, job.settings.height);
      const ImageFormat format = check_output_path(output, aovs, options);
      const auto t0 = std::chrono::steady_clock::now();
      FrameOutput image(output, format, job.settings.region, job.settings.width, job.settings.height, aovs, display,
                        options);
      FrameCallbacks cb;
      cb.sink = [&](std::size_t, std::span<const glm::vec3> radiance, std::span<const gpu::AovItem> aov) {
        image.write(radiance, aov);
      };
      RenderResult result = render_frame(job, devices, cb);
      check_validation();
      const auto t1 = std::chrono::steady_clock::now();
      image.finish();
      const auto t2 = std::chrono::steady_clock::now();
      // The render's time leaves out the bands written while it ran; write_ms holds them all.
      const double write_ms = image.write_ms();
      nlohmann::json a = {{"crop", result.region.text()},
                          {"output", output},
                          {"render_ms", ms_between(t0, t1) - (write_ms - ms_between(t1, t2))},
                          {"write_ms", write_ms}};
      if (!result.stats.warnings.empty()) a["warnings"] = result.stats.warnings;
      answer(out, a);
    } catch (const std::exception& e) {
      answer(out, {{"error", e.what()}});
    }
  }
}

}  // namespace raio::app
