// Exposure and tone mapping for 8-bit outputs (PNG): linear radiance x 2^EV, then
// shared/tonemap.h's operator; the writer encodes the result as sRGB. EXR is never touched.
#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace raio {

struct DisplayTransform {
  float exposure = 0.0f;      // EV stops
  std::uint32_t tonemap = 0;  // gpu::RAIO_TONEMAP_*; clamp by default, so images do not change
  bool identity() const { return exposure == 0.0f && tonemap == 0; }
};

// "clamp", "pbr-neutral", "agx"; throws raio::Error(where = "--tonemap") otherwise.
std::uint32_t parse_tonemap(const std::string& name);

void apply_display_transform(std::vector<glm::vec3>& image, const DisplayTransform& t);

}  // namespace raio
