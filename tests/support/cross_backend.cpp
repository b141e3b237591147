#include "cross_backend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cpu/cpu_backend.h"
#include "engine/vulkan/vulkan_backend.h"
#include "render_helpers.h"

namespace raio::test {

void expect_backends_agree(const std::string& label, const Scene& scene, const RenderSettings& settings) {
  SCOPED_TRACE(label);
  const std::size_t before = vk::validation_message_count();
  auto vkb = vk::make_vulkan_backend(vk::vulkan_options("", true));  // throws (test fails) without a device
  auto cpub = cpu::make_cpu_backend(0);
  const RenderResult a = render_with(scene, *cpub, settings);
  const RenderResult b = render_with(scene, *vkb, settings);
  ASSERT_EQ(a.image.size(), b.image.size());
  const std::size_t n = a.image.size();

  double peak = 0.0;
  for (const auto& p : a.image) peak = std::max({peak, double(p.x), double(p.y), double(p.z)});
  peak = std::max(peak, 1e-6);
  double max_diff = 0.0, sum2 = 0.0;
  std::size_t off = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double px = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double d = std::abs(double(a.image[i][k]) - double(b.image[i][k]));
      px = std::max(px, d);
      sum2 += d * d;
    }
    max_diff = std::max(max_diff, px);
    if (px > 1e-3 * peak) ++off;
  }
  const double rmse = std::sqrt(sum2 / (3.0 * double(n)));
  std::size_t same_prim = n;
  if (settings.aov) {
    ASSERT_EQ(a.aov.size(), n);
    ASSERT_EQ(b.aov.size(), n);
    same_prim = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const bool same = a.aov[i].primid == b.aov[i].primid;
      same_prim += same;
      if (!same && i + 1 - same_prim <= 5)  // the first few, to see where they lie
        std::printf("  primid differs at (%zu, %zu): cpu %d vulkan %d, depth %.9g / %.9g\n", i % settings.width,
                    i / settings.width, int(a.aov[i].primid), int(b.aov[i].primid), a.aov[i].depth, b.aov[i].depth);
    }
  }
  std::printf("ran on %s\n%s %ux%u spp %u: primid equal %.4f%%, beauty max abs diff %.3g (peak %.3g), RMSE %.3g, "
              "pixels off by >1e-3 peak: %zu of %zu; tiles cpu %zu vulkan %zu\n",
              b.stats.device.c_str(), label.c_str(), settings.width, settings.height, settings.spp,
              100.0 * double(same_prim) / double(n), max_diff, peak, rmse, off, n, a.stats.tiles, b.stats.tiles);
  EXPECT_GE(double(same_prim), 0.9999 * double(n));
  EXPECT_LE(rmse, 2e-3 * peak);
  EXPECT_LE(double(off), 1e-3 * double(n));
  // The per-stage record has the same shape and the same item counts on both backends.
  ASSERT_EQ(a.stats.passes.size(), b.stats.passes.size());
  for (std::size_t i = 0; i < a.stats.passes.size(); ++i) {
    EXPECT_EQ(a.stats.passes[i].pass, b.stats.passes[i].pass);
    const double ia = double(a.stats.passes[i].items), ib = double(b.stats.passes[i].items);
    EXPECT_NEAR(ib, ia, 1e-3 * ia + 1.0) << a.stats.passes[i].pass;
  }
  const std::size_t messages = vk::validation_message_count() - before;
  if (messages)
    for (const auto& m : vk::recent_validation_messages()) std::printf("validation: %s\n", m.c_str());
  EXPECT_EQ(messages, 0u);
}

}  // namespace raio::test
