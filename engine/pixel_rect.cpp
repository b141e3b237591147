#include "pixel_rect.h"

namespace raio {

std::string PixelRect::text() const {
  return std::to_string(w) + "x" + std::to_string(h) + "+" + std::to_string(x) + "+" + std::to_string(y);
}

void HostFilm::reset(const PixelRect& r, bool with_aov) {
  region = r;
  sums.assign(r.pixels(), glm::vec4(0.0f));
  if (with_aov)
    aov.assign(r.pixels(), gpu::AovItem{});
  else
    aov.clear();
}

void set_tile(gpu::FrameParams& fp, const PixelRect& region, const PixelRect& t) {
  fp.tile_x = t.x;
  fp.tile_y = t.y;
  fp.tile_width = t.w;
  fp.tile_pixels = std::uint32_t(t.pixels());
  fp.film_stride = region.w;
  fp.film_base = (t.y - region.y) * region.w + (t.x - region.x);
}

}  // namespace raio
