#include "sky_setup.h"

#include <cmath>

#include "error.h"
#include "texture_decode.h"
#include "texture_pool.h"

namespace raio {

glm::vec3 environment_mean(std::uint32_t w, std::uint32_t h, const std::vector<float>& rgb) {
  glm::dvec3 sum(0.0);
  double weight = 0.0;
  for (std::uint32_t y = 0; y < h; ++y) {
    // Row y covers polar angles [y, y + 1] * pi / h: solid angle proportional to this.
    const double t0 = M_PI * y / h, t1 = M_PI * (y + 1) / h;
    const double wy = std::cos(t0) - std::cos(t1);
    for (std::uint32_t x = 0; x < w; ++x) {
      const std::size_t i = (std::size_t(y) * w + x) * 3;
      sum += wy * glm::dvec3(rgb[i], rgb[i + 1], rgb[i + 2]);
      weight += wy;
    }
  }
  return weight > 0.0 ? glm::vec3(sum / weight) : glm::vec3(0.0f);
}

glm::vec3 setup_sky(PreparedScene& p, const RenderSettings& s) {
  p.sky = gpu::SkyParams{};
  p.sky.background = s.background;
  p.sky.environment = gpu::RAIO_NO_TEXTURE;
  const double rot = s.environment_rotation * M_PI / 180.0;
  p.sky.rotation_cos = float(std::cos(rot));
  p.sky.rotation_sin = float(std::sin(rot));
  p.sky.scale = s.environment_scale;
  p.has_sky = s.background != glm::vec3(0.0f);
  if (s.environment.empty()) return glm::vec3(0.0f);
  std::uint32_t w = 0, h = 0;
  const std::vector<float> rgb = read_environment(s.environment, w, h);
  PooledImage img;
  if (!add_float3_image(p.textures, w, h, rgb, true, img))
    throw Error(s.environment, "environment does not fit the texture pool's limit of " +
                                   std::to_string(kMaxPoolWords * 4) + " bytes");
  // Azimuth wraps, the poles clamp; trilinear, the level from the cone's spread against the
  // angle of one texel row (pi / height).
  const std::uint32_t bits = gpu::RAIO_WRAP_REPEAT | (gpu::RAIO_WRAP_CLAMP << gpu::RAIO_SAMPLER_WRAP_T_SHIFT) |
                             gpu::RAIO_SAMPLER_MAG_LINEAR | gpu::RAIO_SAMPLER_MIN_LINEAR | gpu::RAIO_SAMPLER_MIP_LINEAR;
  gpu::TextureRef ref = make_texture_ref(img, bits, 0);
  ref.lod_bias = float(std::log2(double(h) / M_PI));
  p.textures.refs.push_back(ref);
  p.sky.environment = std::uint32_t(p.textures.refs.size() - 1);
  p.has_sky = true;
  return environment_mean(w, h, rgb) * s.environment_scale;
}

}  // namespace raio
