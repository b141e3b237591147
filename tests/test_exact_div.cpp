// The kernels' exact_divmod (shared/exact_div.h) is divmod_by_float, which replaces / and %
// on pixel and sample indices, so it must be exact wherever the renderer divides: pixel
// indices below 32768^2 by widths up to 32768, sample indices by sample-grid sides. Checked
// against the integer operators at every width's hard points (a row's first pixel, the one
// before and the one after) and at random.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "engine/render_settings.h"
#include "kernels/shared/exact_div.h"

namespace raio {
namespace {

void expect_exact(std::uint32_t a, std::uint32_t b) {
  glm::uvec2 r = gpu::divmod_by_float(a, b);  // what the kernels compute
  ASSERT_EQ(r.x, a / b) << a << " / " << b;
  ASSERT_EQ(r.y, a % b) << a << " % " << b;
}

TEST(ExactDiv, PixelIndicesAtRowBoundariesForEveryWidth) {
  const std::uint32_t side = kMaxImageSide;
  for (std::uint32_t w = 1; w <= side; ++w) {
    // Rows near the top of the largest image and a spread below it, with the pixels at,
    // just before and just after each row start (where a quotient off by one would show).
    for (std::uint32_t row : {0u, 1u, 2u, 3u, 1000u, side / 2, side - 2, side - 1}) {
      std::uint64_t p = std::uint64_t(row) * w;
      for (int d = -1; d <= 1; ++d) {
        std::int64_t a = std::int64_t(p) + d;
        if (a < 0 || a >= std::int64_t(side) * side) continue;
        expect_exact(std::uint32_t(a), w);
        if (HasFatalFailure()) return;
      }
    }
  }
}

TEST(ExactDiv, RandomPixelsAndSampleGrids) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::uint32_t> width(1, kMaxImageSide);
  for (int i = 0; i < 3000000; ++i) {
    std::uint32_t w = width(rng);
    std::uint32_t a = std::uniform_int_distribution<std::uint32_t>(0, w * kMaxImageSide - 1)(rng);
    expect_exact(a, w);
    if (HasFatalFailure()) return;
  }
  for (std::uint32_t spp = 1; spp <= 65536; ++spp) {
    std::uint32_t nx = std::uint32_t(std::ceil(std::sqrt(float(spp))));
    expect_exact(spp + nx - 1, nx);
    for (std::uint32_t s : {0u, spp / 2, spp - 1}) expect_exact(s, nx);
    if (HasFatalFailure()) return;
  }
}

}  // namespace
}  // namespace raio
