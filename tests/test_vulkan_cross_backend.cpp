// Both backends, one renderer, the same scenes: the Vulkan image must agree with the CPU
// image (the other backend is the oracle); see tests/support/cross_backend.h for the tolerance.
// Fails, never skips, when no Vulkan device exists.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "stability_cases.h"
#include "scenes/scene_source.h"
#include "support/cross_backend.h"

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

void compare(const Case& c) { test::expect_backends_agree(c.scene, load_scene_spec(c.scene), c.settings); }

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

// raygen hands queue slots out in 4x2 pixel blocks when a tile is whole pairs of rows of a
// width divisible by 4, else in pixel order (kernels/raygen.comp). Both orders, and block tiles
// that start past the first row, must give the CPU's image.
TEST(VulkanCrossBackend, PaperF9RowPairTiles) {
  Case c{"paper:f9", base(128, 96)};
  c.settings.max_tile_pixels = 2 * 128 * 10;  // five tiles of ten row pairs, the last partial
  compare(c);
}

// On lavapipe raygen deals a tile's row pairs over the device's thread ranges
// (kernels/raygen.comp deal_rows; LP_NUM_THREADS of them). Three threads over ten row pairs
// per tile leave a remainder row that keeps its place; the image must not change.
TEST(VulkanCrossBackend, PaperF9RowsDealtOverThreeLavapipeThreads) {
  const char* old = std::getenv("LP_NUM_THREADS");
  std::string saved = old ? old : "";
  setenv("LP_NUM_THREADS", "3", 1);
  Case c{"paper:f9", base(128, 96)};
  c.settings.max_tile_pixels = 2 * 128 * 10;
  compare(c);
  if (old)
    setenv("LP_NUM_THREADS", saved.c_str(), 1);
  else
    unsetenv("LP_NUM_THREADS");
}

TEST(VulkanCrossBackend, PaperF9WidthNotDivisibleByFour) { compare({"paper:f9", base(130, 66)}); }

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

// The known failure cases (apps/raio/profile/stability_cases.h: rays through shared edges and
// vertices, grazing rays, geometry far from the origin, shadow and mirror rays leaving a
// surface, degenerate and coplanar triangles) through both backends' traversals, with the BVH
// forced on so the lavapipe-shaped traversal (kernels/lane_traverse.glsl, its own box test and
// stack) is the one compared, and with the list: the hits must be the CPU's on every pixel.
TEST(VulkanCrossBackend, StabilityCasesBvhAndList) {
  for (Accel accel : {Accel::bvh, Accel::list}) {
    for (const StabilityCase& sc : stability_cases(48, 4)) {
      RenderSettings s = sc.settings;
      s.accel = accel;
      test::expect_backends_agree(sc.name + (accel == Accel::bvh ? " (bvh)" : " (list)"), sc.scene, s);
    }
  }
}

}  // namespace
}  // namespace raio
