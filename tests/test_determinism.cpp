// The image depends only on the scene and settings: bit-for-bit the same for 1 and 2 threads
// and for any tile size (the per-pixel sample sequence is counter-based).
#include <gtest/gtest.h>

#include <cstring>

#include "cpu/cpu_backend.h"
#include "scenes/builtin_scenes.h"
#include "support/render_helpers.h"

using namespace raio;

namespace {
Scene mirror_f9() {
  Scene s = load_builtin_scene("paper:f9");
  // Make every surface a partial mirror so reflection bounces and their queues are exercised.
  for (auto& m : s.materials) m.mirror = glm::vec3(0.3f);
  return s;
}
bool same_bits(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)) == 0;
}
}  // namespace

TEST(Determinism, SameImageForOneAndTwoThreads) {
  Scene s = mirror_f9();
  RenderSettings rs;
  rs.width = rs.height = 96;
  rs.spp = 4;
  rs.depth = 3;
  auto one = cpu::make_cpu_backend(1);
  auto two = cpu::make_cpu_backend(2);
  RenderResult a = test::render_with(s, *one, rs);
  RenderResult b = test::render_with(s, *two, rs);
  EXPECT_GT(a.stats.reflection_rays, 0u);
  EXPECT_TRUE(same_bits(a.image, b.image));
}

TEST(Determinism, SameImageForAnyTileSize) {
  Scene s = mirror_f9();
  RenderSettings rs;
  rs.width = 80;
  rs.height = 50;
  rs.spp = 2;
  auto cpu = cpu::make_cpu_backend(2);
  RenderResult whole = test::render_with(s, *cpu, rs);
  rs.max_tile_pixels = 777;  // not a divisor of anything: ragged last tile
  RenderResult tiled = test::render_with(s, *cpu, rs);
  // Tiles of at most 777 pixels that cover the 4000 pixels once.
  ASSERT_EQ(tiled.stats.devices.size(), 1u);
  std::size_t covered = 0;
  for (const TileRecord& t : tiled.stats.devices[0].log) {
    EXPECT_LE(t.tile.pixels(), 777u);
    covered += t.tile.pixels();
  }
  EXPECT_EQ(covered, 80u * 50u);
  EXPECT_GE(tiled.stats.tiles, (80u * 50u + 776u) / 777u);
  EXPECT_TRUE(same_bits(whole.image, tiled.image));
}

TEST(Determinism, SeedChangesOnlyJitteredRenders) {
  Scene s = load_builtin_scene("paper:f9");
  RenderSettings rs;
  rs.width = rs.height = 32;
  auto cpu = cpu::make_cpu_backend(2);
  RenderResult a = test::render_with(s, *cpu, rs);
  rs.seed = 7;
  RenderResult b = test::render_with(s, *cpu, rs);
  EXPECT_TRUE(same_bits(a.image, b.image)) << "1 spp samples pixel centres, whatever the seed";
  rs.spp = 4;
  RenderResult c = test::render_with(s, *cpu, rs);
  rs.seed = 0;
  RenderResult d = test::render_with(s, *cpu, rs);
  EXPECT_FALSE(same_bits(c.image, d.image));
}

TEST(Determinism, SameImageForAnyCpuBatchSize) {
  // The fused schedule (2048-pixel batches) and the plain stream schedule (one batch per tile)
  // run the same passes in the same per-pixel order.
  Scene s = mirror_f9();
  RenderSettings rs;
  rs.width = 70;
  rs.height = 40;
  rs.spp = 2;
  rs.depth = 2;
  auto fused = cpu::make_cpu_backend(2);
  auto stream = cpu::make_cpu_backend(1, 70 * 40);
  auto odd = cpu::make_cpu_backend(2, 333);
  RenderResult a = test::render_with(s, *fused, rs);
  EXPECT_TRUE(same_bits(a.image, test::render_with(s, *stream, rs).image));
  EXPECT_TRUE(same_bits(a.image, test::render_with(s, *odd, rs).image));
}
