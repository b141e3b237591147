// Filling a TexturePool (scene.h): decoded images become levels of 32-bit words (RGBA8, or
// three float words per texel for environments), each with its mip chain when its sampler
// minifies through mipmaps, and TextureRefs describe each use of them.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene.h"

namespace raio {

// Largest image side and texel count a texture may declare (checked from the file's header,
// before any pixel is allocated), and the most words the pool may hold (lavapipe's
// maxTexelBufferElements is 2^27; 512 MiB of RGBA8 texels).
inline constexpr std::uint32_t kMaxTextureSide = 16384;
inline constexpr std::uint64_t kMaxTexturePixels = std::uint64_t{1} << 26;
inline constexpr std::uint64_t kMaxPoolWords = std::uint64_t{1} << 27;

struct Rgba8Image {
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, rows from the top
};

struct PooledImage {
  std::uint32_t offset = 0, levels = 0, width = 0, height = 0;
  bool float3 = false;
};

// The sRGB decode table, once, when the pool is still empty.
void init_pool(TexturePool& pool);
// Appends an image's levels (srgb: averaged in linear light, as a GPU's sRGB mipmaps are).
// Returns false, leaving the pool as it was, when it would exceed kMaxPoolWords.
bool add_image(TexturePool& pool, const Rgba8Image& image, bool srgb, bool mips, PooledImage& out);
bool add_float3_image(TexturePool& pool, std::uint32_t width, std::uint32_t height, const std::vector<float>& rgb,
                      bool mips, PooledImage& out);

// A TextureRef for an image with the sampler bits of shared/layout.h (RAIO_WRAP_*, RAIO_SAMPLER_*),
// a texture-coordinate set and a 2x3 transform (rows; identity by default).
gpu::TextureRef make_texture_ref(const PooledImage& image, std::uint32_t sampler, std::uint32_t texcoord,
                                 const glm::vec3& row0 = {1, 0, 0}, const glm::vec3& row1 = {0, 1, 0});

double srgb_to_linear(double c);
double linear_to_srgb(double c);

}  // namespace raio
