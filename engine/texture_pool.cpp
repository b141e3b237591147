#include "texture_pool.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "shared/texture_sample.h"

namespace raio {

std::uint64_t TexturePool::texel_bytes() const {
  return words.size() > gpu::RAIO_SRGB_TABLE_WORDS ? (words.size() - gpu::RAIO_SRGB_TABLE_WORDS) * 4 : 0;
}

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double linear_to_srgb(double c) { return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

void init_pool(TexturePool& pool) {
  if (!pool.words.empty()) return;
  pool.words.resize(gpu::RAIO_SRGB_TABLE_WORDS);
  for (std::uint32_t i = 0; i < gpu::RAIO_SRGB_TABLE_WORDS; ++i)
    pool.words[i] = std::bit_cast<std::uint32_t>(float(srgb_to_linear(double(i) / 255.0)));
}

namespace {

std::uint32_t level_count(std::uint32_t w, std::uint32_t h) {
  std::uint32_t n = 1;
  while (w > 1 || h > 1) {
    w = std::max(w >> 1, 1u);
    h = std::max(h >> 1, 1u);
    ++n;
  }
  return n;
}

std::uint64_t chain_texels(std::uint32_t w, std::uint32_t h, std::uint32_t levels) {
  std::uint64_t n = 0;
  for (std::uint32_t k = 0; k < levels; ++k) {
    n += std::uint64_t(w) * h;
    w = std::max(w >> 1, 1u);
    h = std::max(h >> 1, 1u);
  }
  return n;
}

// Next level of a chain of `channels` floats per texel: each texel the mean of the 2x2 block it
// covers (1x2 or 2x1 where the level above is one texel wide or high; an odd last row or
// column is left out, as box-filtered GPU mipmaps do).
std::vector<float> halve(const std::vector<float>& src, std::uint32_t w, std::uint32_t h, int channels) {
  const std::uint32_t nw = std::max(w >> 1, 1u), nh = std::max(h >> 1, 1u);
  std::vector<float> out(std::size_t(nw) * nh * channels);
  for (std::uint32_t y = 0; y < nh; ++y)
    for (std::uint32_t x = 0; x < nw; ++x)
      for (int c = 0; c < channels; ++c) {
        const std::uint32_t x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
        const std::uint32_t y0 = std::min(2 * y, h - 1), y1 = std::min(2 * y + 1, h - 1);
        auto at = [&](std::uint32_t xx, std::uint32_t yy) { return src[(std::size_t(yy) * w + xx) * channels + c]; };
        out[(std::size_t(y) * nw + x) * channels + c] = 0.25f * (at(x0, y0) + at(x1, y0) + at(x0, y1) + at(x1, y1));
      }
  return out;
}

std::uint8_t to_byte(double v) { return std::uint8_t(std::clamp(std::lround(v * 255.0), 0L, 255L)); }

}  // namespace

bool add_image(TexturePool& pool, const Rgba8Image& img, bool srgb, bool mips, PooledImage& out) {
  init_pool(pool);
  const std::uint32_t levels = mips ? level_count(img.width, img.height) : 1;
  const std::uint64_t texels = chain_texels(img.width, img.height, levels);
  if (pool.words.size() + texels > kMaxPoolWords) return false;
  out = {std::uint32_t(pool.words.size()), levels, img.width, img.height, false};
  // Levels below 0 are averaged in linear light (sRGB channels decoded first), then re-encoded.
  float decode[256];
  for (int c = 0; c < 256; ++c) decode[c] = float(srgb_to_linear(c / 255.0));
  std::vector<float> lin(mips ? std::size_t(img.width) * img.height * 4 : 0);
  for (std::size_t i = 0; i < lin.size(); ++i)
    lin[i] = (srgb && i % 4 != 3) ? decode[img.rgba[i]] : float(img.rgba[i]) / 255.0f;
  std::uint32_t w = img.width, h = img.height;
  pool.words.reserve(pool.words.size() + texels);
  for (std::uint32_t k = 0; k < levels; ++k) {
    for (std::size_t t = 0; t < std::size_t(w) * h; ++t) {
      std::uint32_t word = 0;
      for (int c = 0; c < 4; ++c) {
        std::uint8_t b;
        if (k == 0)
          b = img.rgba[t * 4 + c];
        else
          b = to_byte((srgb && c != 3) ? linear_to_srgb(lin[t * 4 + c]) : lin[t * 4 + c]);
        word |= std::uint32_t(b) << (8 * c);
      }
      pool.words.push_back(word);
    }
    if (k + 1 < levels) {
      lin = halve(lin, w, h, 4);
      w = std::max(w >> 1, 1u);
      h = std::max(h >> 1, 1u);
    }
  }
  return true;
}

bool add_float3_image(TexturePool& pool, std::uint32_t width, std::uint32_t height, const std::vector<float>& rgb,
                      bool mips, PooledImage& out) {
  init_pool(pool);
  const std::uint32_t levels = mips ? level_count(width, height) : 1;
  const std::uint64_t texels = chain_texels(width, height, levels);
  if (pool.words.size() + 3 * texels > kMaxPoolWords) return false;
  out = {std::uint32_t(pool.words.size()), levels, width, height, true};
  std::vector<float> level = rgb;
  std::uint32_t w = width, h = height;
  for (std::uint32_t k = 0; k < levels; ++k) {
    for (float v : level) pool.words.push_back(std::bit_cast<std::uint32_t>(v));
    if (k + 1 < levels) {
      level = halve(level, w, h, 3);
      w = std::max(w >> 1, 1u);
      h = std::max(h >> 1, 1u);
    }
  }
  return true;
}

gpu::TextureRef make_texture_ref(const PooledImage& image, std::uint32_t sampler, std::uint32_t texcoord,
                                 const glm::vec3& row0, const glm::vec3& row1) {
  gpu::TextureRef t{};
  t.row0 = row0;
  t.row1 = row1;
  t.offset = image.offset;
  t.size = image.width | (image.height << 16);
  t.levels = image.levels;
  t.sampling = sampler | (image.float3 ? gpu::RAIO_SAMPLER_FLOAT3 : 0u);
  t.texcoord = texcoord;
  // A transform scales texture-coordinate areas by |det|: the footprint in texels with it.
  const double det = std::abs(double(row0.x) * row1.y - double(row0.y) * row1.x);
  const double area = double(image.width) * image.height * (det > 0.0 ? det : 1.0);
  t.lod_bias = float(0.5 * std::log2(area));
  return t;
}

}  // namespace raio
