#include "display_transform.h"

#include <cmath>

#include "error.h"
#include "shared/tonemap.h"

namespace raio {

std::uint32_t parse_tonemap(const std::string& name) {
  if (name == "clamp") return gpu::RAIO_TONEMAP_CLAMP;
  if (name == "pbr-neutral") return gpu::RAIO_TONEMAP_PBR_NEUTRAL;
  if (name == "agx") return gpu::RAIO_TONEMAP_AGX;
  throw UsageError("--tonemap", "unknown tone mapping '" + name + "' (clamp, pbr-neutral, agx)");
}

void apply_display_transform(std::vector<glm::vec3>& image, const DisplayTransform& t) {
  if (t.identity()) return;
  const float scale = std::exp2(t.exposure);
  for (glm::vec3& px : image) {
    glm::vec3 v = px * scale;
    // NaN (never produced, but cheap to exclude) and negative radiance show as black.
    for (int c = 0; c < 3; ++c)
      if (!(v[c] > 0.0f)) v[c] = 0.0f;
    px = gpu::tonemap(v, t.tonemap);
  }
}

}  // namespace raio
