#include "render_settings.h"

#include <string>

#include "error.h"

namespace raio {

void validate(const RenderSettings& s) {
  auto side = [](const char* flag, std::uint32_t v) {
    if (v == 0 || v > kMaxImageSide)
      throw Error(flag, std::to_string(v) + " is out of range (1.." + std::to_string(kMaxImageSide) + ")");
  };
  side("--width", s.width);
  side("--height", s.height);
  if (std::uint64_t(s.width) * s.height > kMaxImagePixels)
    throw Error("--width x --height", std::to_string(std::uint64_t(s.width) * s.height) +
                                          " pixels: more than the limit of 2^28 (268435456)");
  if (s.spp == 0 || s.spp > kMaxSpp)
    throw Error("--spp", std::to_string(s.spp) + " is out of range (1.." + std::to_string(kMaxSpp) + ")");
  if (!s.region.empty() && (std::uint64_t(s.region.x) + s.region.w > s.width || std::uint64_t(s.region.y) + s.region.h > s.height))
    throw Error("region", s.region.text() + " lies outside the " + std::to_string(s.width) + "x" +
                              std::to_string(s.height) + " image");
  if (s.depth > kMaxDepth)
    throw Error("--depth", std::to_string(s.depth) + " is out of range (0.." + std::to_string(kMaxDepth) + ")");
}

void validate_threads(long threads, const char* flag, long min_threads) {
  if (threads < min_threads || threads > kMaxThreads)
    throw Error(flag, std::to_string(threads) + " is out of range (" + std::to_string(min_threads) + ".." +
                          std::to_string(kMaxThreads) + (min_threads == 0 ? "; 0: all hardware threads)" : ")"));
}

}  // namespace raio
