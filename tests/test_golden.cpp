// Golden images of the paper's scenes (tests/golden, accepted by eye; tools/update_golden.sh
// re-renders them). 8-bit sRGB values may differ by one level where rounding lands on a
// boundary; anything more means the renderer's output changed.
#include <gtest/gtest.h>

#include <cstdlib>

#include "cpu/cpu_backend.h"
#include "engine/image_io.h"
#include "scenes/builtin_scenes.h"
#include "support/render_helpers.h"

using namespace raio;

namespace {
void compare_golden(const std::string& spec, std::uint32_t size, std::uint32_t spp, const std::string& file) {
  Scene s = load_builtin_scene(spec);
  RenderSettings rs;
  rs.width = rs.height = size;
  rs.spp = spp;
  auto cpu = cpu::make_cpu_backend(2);
  RenderResult r = test::render_with(s, *cpu, rs);
  int w = 0, h = 0;
  std::vector<float> golden = read_image_rgb(std::string(RAIO_SOURCE_DIR) + "/tests/golden/" + file, w, h);
  ASSERT_EQ(std::uint32_t(w), size);
  ASSERT_EQ(std::uint32_t(h), size);
  int worst = 0;
  std::size_t off_by_one = 0;
  for (std::size_t i = 0; i < std::size_t(w) * std::size_t(h); ++i)
    for (int c = 0; c < 3; ++c) {
      const int a = linear_to_srgb8(r.image[i][c]);
      const int b = linear_to_srgb8(golden[i * 3 + std::size_t(c)]);
      worst = std::max(worst, std::abs(a - b));
      off_by_one += a != b;
    }
  EXPECT_LE(worst, 1) << spec;
  EXPECT_LE(off_by_one, std::size_t(w) * std::size_t(h) * 3 / 1000) << spec << ": more than 0.1% of values moved";
}
}  // namespace

TEST(Golden, PaperF9) { compare_golden("paper:f9", 128, 4, "paper_f9_128_4spp.png"); }
TEST(Golden, PaperF8) { compare_golden("paper:f8", 64, 1, "paper_f8_64.png"); }
