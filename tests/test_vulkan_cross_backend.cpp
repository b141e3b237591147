// Both backends, one renderer, the same scenes: the Vulkan image must agree with the CPU
// image (the other backend is the oracle). Primary hits must be identical (primitive-id AOV
// equal on >= 99.99% of pixels); beauty agrees within the tolerance below, and the test prints
// the figures. Validation (with synchronization validation) is on and any message fails.
// Fails, never skips, when no Vulkan device exists.
//
// Tolerance, and why: both backends run the same shared formulas with the same rounding
// (the CPU is built with -ffp-contract=off; the Vulkan host marks every float operation
// NoContraction and bindings.glsl swaps the approximate built-ins for GLM's formulas), so on
// lavapipe the images measured bit-identical (max abs diff 0). A GPU may still round pow() or
// sqrt() differently, which can flip a discrete decision (a shadow ray grazing an edge, a ray
// through a coplanar pair) and change that one pixel by a light's contribution. So: RMSE over
// all channels <= 2e-3 of the image's peak, and at most 0.1% of pixels differing by more than
// 1e-3 of the peak.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cpu/cpu_backend.h"
#include "engine/vulkan/vulkan_backend.h"
#include "scenes/scene_source.h"
#include "support/render_helpers.h"

namespace raio {
namespace {

struct Case {
  std::string scene;
  RenderSettings settings;
};

RenderSettings base(std::uint32_t w, std::uint32_t h) {
  RenderSettings s;
  s.width = w;
  s.height = h;
  s.aov = true;
  return s;
}

void compare(const Case& c) {
  SCOPED_TRACE(c.scene);
  const Scene scene = load_scene_spec(c.scene);
  const std::size_t before = vk::validation_message_count();
  auto vkb = vk::make_vulkan_backend({"", true});  // throws (test fails) without a device
  auto cpub = cpu::make_cpu_backend(0);
  const RenderResult a = test::render_with(scene, *cpub, c.settings);
  const RenderResult b = test::render_with(scene, *vkb, c.settings);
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
  if (c.settings.aov) {
    ASSERT_EQ(a.aov.size(), n);
    ASSERT_EQ(b.aov.size(), n);
    same_prim = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const bool same = a.aov[i].primid == b.aov[i].primid;
      same_prim += same;
      if (!same && i + 1 - same_prim <= 5)  // the first few, to see where they lie
        std::printf("  primid differs at (%zu, %zu): cpu %d vulkan %d, depth %.9g / %.9g\n", i % c.settings.width,
                    i / c.settings.width, int(a.aov[i].primid), int(b.aov[i].primid), a.aov[i].depth, b.aov[i].depth);
    }
  }
  std::printf("ran on %s\n%s %ux%u spp %u: primid equal %.4f%%, beauty max abs diff %.3g (peak %.3g), RMSE %.3g, "
              "pixels off by >1e-3 peak: %zu of %zu; tiles cpu %zu vulkan %zu\n",
              b.stats.device.c_str(), c.scene.c_str(), c.settings.width, c.settings.height, c.settings.spp,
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

TEST(VulkanCrossBackend, PaperF8) { compare({"paper:f8", base(128, 128)}); }

TEST(VulkanCrossBackend, PaperF9) { compare({"paper:f9", base(192, 160)}); }

TEST(VulkanCrossBackend, PaperF9FourSamplesSmallTiles) {
  Case c{"paper:f9", base(128, 96)};
  c.settings.spp = 4;
  c.settings.max_tile_pixels = 5000;  // several tiles, the last one partial
  compare(c);
}

TEST(VulkanCrossBackend, PaperF9MollerTrumboreEpsilon) {
  Case c{"paper:f9", base(128, 128)};
  c.settings.method = IntersectMethod::mt_epsilon;
  compare(c);
}

TEST(VulkanCrossBackend, GeneratedSphereBvh) { compare({"gen:sphere:20000", base(160, 160)}); }

TEST(VulkanCrossBackend, GeneratedSphereList) {
  Case c{"gen:sphere:300", base(128, 128)};
  c.settings.accel = Accel::list;
  compare(c);
}

TEST(VulkanCrossBackend, PaperGraphsF5F6F7) {
  for (FrameKind k : {FrameKind::fill_x, FrameKind::fill_y, FrameKind::ray_direction}) {
    Case c{"paper:f9", base(96, 64)};
    c.settings.kind = k;
    c.settings.aov = false;
    compare(c);
  }
}

}  // namespace
}  // namespace raio
