// Rectangles of image pixels (tiles, frame regions) and the host's film of a frame region:
// what the scheduler deals, what every device's film covers and what resolve() fills.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "shared/layout.h"

namespace raio {

struct PixelRect {
  std::uint32_t x = 0, y = 0;  // top-left pixel in the image
  std::uint32_t w = 0, h = 0;
  std::size_t pixels() const { return std::size_t(w) * h; }
  bool empty() const { return w == 0 || h == 0; }
  bool contains(const PixelRect& r) const {
    return r.x >= x && r.y >= y && r.x + r.w <= x + w && r.y + r.h <= y + h;
  }
  bool operator==(const PixelRect&) const = default;
  std::string text() const;  // "WxH+X+Y"
};

// Radiance sums (and first-sample AOVs) of every pixel of a frame region, row-major from the
// region's top-left pixel. The region's film on the host: devices resolve their tiles into it;
// the CPU device accumulates into it directly (its memory is the host's).
struct HostFilm {
  PixelRect region;
  std::vector<glm::vec4> sums;
  std::vector<gpu::AovItem> aov;  // empty unless the frame writes AOVs
  // Zeroed sums (and AOVs when asked) for `region`.
  void reset(const PixelRect& r, bool with_aov);
  std::size_t index(std::uint32_t x, std::uint32_t y) const {
    return std::size_t(y - region.y) * region.w + (x - region.x);
  }
};

// The FrameParams tile fields for tile t of a film covering `region` (t inside region).
void set_tile(gpu::FrameParams& fp, const PixelRect& region, const PixelRect& t);

}  // namespace raio
