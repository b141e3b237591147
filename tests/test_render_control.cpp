// Renders that may stop early (engine/render_control.h): sample pass by sample pass over every
// tile, with the same sums as the tile-by-tile order, stopping only between whole passes; a
// time limit or a stop request leaves a complete image of fewer samples, equal bit for bit
// to the backend's own sum of that many samples over the whole image in one call. Time-limited
// samples are spread for every prefix (shared/rng.h progressive_offset): checked here too.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>

#include "cpu/cpu_backend.h"
#include "shared/rng.h"
#include "engine/renderer.h"
#include "scenes/builtin_scenes.h"

using namespace raio;

namespace {

RenderSettings settings(std::uint32_t spp, std::size_t tile) {
  RenderSettings rs;
  rs.width = 61;
  rs.height = 37;
  rs.spp = spp;
  rs.aov = true;
  rs.max_tile_pixels = tile;  // 61 x 37 = 2257 pixels: 5 tiles of 500
  return rs;
}

void expect_same(const RenderResult& a, const RenderResult& b) {
  ASSERT_EQ(a.image.size(), b.image.size());
  EXPECT_EQ(std::memcmp(a.image.data(), b.image.data(), a.image.size() * sizeof(glm::vec3)), 0);
  ASSERT_EQ(a.aov.size(), b.aov.size());
  EXPECT_EQ(std::memcmp(a.aov.data(), b.aov.data(), a.aov.size() * sizeof(gpu::AovItem)), 0);
}

// The first n samples' mean straight from the device: one tile of the whole image, one call.
std::vector<glm::vec3> direct(const RenderJob& job, Backend& backend, std::uint32_t n, bool progressive) {
  const PixelRect region{0, 0, job.settings.width, job.settings.height};
  const RenderGraph graph = graph_for(job, region.pixels(), region.pixels());
  HostFilm host;
  host.reset(region, job.settings.aov);
  FrameSetup setup;
  setup.graph = &graph;
  setup.fp = frame_params(job);
  if (progressive) setup.fp.flags |= gpu::RAIO_FLAG_PROGRESSIVE;
  setup.camera = job.camera;
  setup.host = &host;
  backend.begin_frame(setup);
  std::vector<PassTime> times;
  const PixelRect tiles[] = {region};
  backend.render_tiles(tiles, 0, n, times);
  backend.resolve(tiles);
  std::vector<glm::vec3> mean(region.pixels());
  for (std::size_t i = 0; i < mean.size(); ++i) mean[i] = glm::vec3(host.sums[i]) * (1.0f / float(n));
  return mean;
}

void expect_same(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)), 0);
}

}  // namespace

TEST(RenderControl, PassByPassOverTilesEqualsTileByTile) {
  const Scene scene = load_builtin_scene("paper:f9");
  auto cpu = cpu::make_cpu_backend(2);
  const RenderJob job = make_render_job(scene, settings(6, 500));
  cpu->load_scene(job.prepared);
  const RenderResult plain = render_frame(job, *cpu);
  const std::atomic<bool> never{false};
  RenderControl control;
  control.stop = &never;
  int sampled = 0;
  control.sampled = [&](const FrameStats& st) {
    ++sampled;
    EXPECT_EQ(st.spp, 6u);
    EXPECT_EQ(st.stopped, "");
    EXPECT_GT(st.frame_ms, 0.0);
    EXPECT_EQ(st.backend, "cpu");
  };
  std::vector<double> progress;
  const RenderResult stoppable = render_frame(job, *cpu, [&](double f) { progress.push_back(f); }, {}, control);
  EXPECT_EQ(sampled, 1);
  EXPECT_EQ(plain.stats.spp, 6u);
  EXPECT_EQ(stoppable.stats.spp, 6u);
  EXPECT_EQ(stoppable.stats.primary_rays, plain.stats.primary_rays);
  expect_same(stoppable, plain);
  ASSERT_FALSE(progress.empty());
  EXPECT_DOUBLE_EQ(progress.back(), 1.0);
  for (std::size_t i = 1; i < progress.size(); ++i) EXPECT_GT(progress[i], progress[i - 1]);
}

TEST(RenderControl, StopRequestEndsAfterTheFirstWholeCall) {
  const Scene scene = load_builtin_scene("paper:f9");
  auto cpu = cpu::make_cpu_backend(2);
  const RenderJob job = make_render_job(scene, settings(8, 500));
  cpu->load_scene(job.prepared);
  // Already asked: the first call still runs whole (without a time limit it is 4 passes).
  const std::atomic<bool> stop{true};
  RenderControl control;
  control.stop = &stop;
  std::size_t delivered = 0;
  bool sampled_first = false;
  control.sampled = [&](const FrameStats& st) {
    sampled_first = delivered == 0;
    EXPECT_EQ(st.spp, 4u);
    EXPECT_EQ(st.stopped, "interrupted");
  };
  std::vector<glm::vec3> streamed;
  const RenderResult r = render_frame(
      job, *cpu, {},
      [&](std::size_t first, std::span<const glm::vec3> px, std::span<const gpu::AovItem>) {
        EXPECT_EQ(first, streamed.size());
        streamed.insert(streamed.end(), px.begin(), px.end());
        ++delivered;
      },
      control);
  EXPECT_TRUE(sampled_first) << "metadata must be known before the first tile is written";
  EXPECT_GE(delivered, 5u);  // bands of at most 500 pixels
  EXPECT_EQ(r.stats.spp, 4u);
  EXPECT_EQ(r.stats.stopped, "interrupted");
  EXPECT_EQ(r.stats.primary_rays, 4u * 61u * 37u);
  // The mean over the samples reached (of the 8-spp sequence: its first strata).
  expect_same(streamed, direct(job, *cpu, 4, false));
}

TEST(RenderControl, TimeLimitStopsBetweenPassesAndOnlyWhenTheNextWouldNotFit) {
  const Scene scene = load_builtin_scene("paper:f9");
  auto cpu = cpu::make_cpu_backend(2);
  const RenderJob job = make_render_job(scene, settings(1u << 20, 1u << 20));
  cpu->load_scene(job.prepared);
  {
    RenderControl control;
    control.time_limit_s = 1e-9;  // shorter than any pass: exactly one
    const RenderResult r = render_frame(job, *cpu, {}, {}, control);
    EXPECT_EQ(r.stats.spp, 1u);
    EXPECT_EQ(r.stats.stopped, "time limit");
  }
  {
    RenderControl control;
    control.time_limit_s = 0.3;
    const RenderResult r = render_frame(job, *cpu, {}, {}, control);
    EXPECT_EQ(r.stats.stopped, "time limit");
    ASSERT_GT(r.stats.spp, 1u);
    const double pass_ms = r.stats.frame_ms / r.stats.spp;
    // Honoured within one sample pass (plus the scheduler's noise on a shared machine): it
    // neither ran on nor stopped while another pass would have fitted.
    EXPECT_LE(r.stats.frame_ms, 300.0 + pass_ms + 100.0) << r.stats.spp << " passes of " << pass_ms << " ms";
    EXPECT_GE(r.stats.frame_ms, 300.0 - 2.0 * pass_ms - 100.0) << r.stats.spp << " passes of " << pass_ms << " ms";
    expect_same(r.image, direct(job, *cpu, r.stats.spp, true));
  }
}

TEST(RenderControl, ProgressiveSamplesAreUnbiasedForEveryPrefix) {
  // Over many pixels, the first n offsets average to the pixel centre for every n, and each
  // prefix covers the pixel: at most one sample in any of n equal columns or rows, give or
  // take the rotation (R2's gaps are within a factor ~2 of even). The stratified sequence
  // sized for 64 spp fills the rows from the top: its prefixes are not unbiased.
  constexpr std::uint32_t kPixels = 4096;
  for (std::uint32_t n : {1u, 2u, 3u, 7u, 16u, 33u, 64u}) {
    double mx = 0, my = 0, sx = 0, sy = 0;
    for (std::uint32_t p = 0; p < kPixels; ++p)
      for (std::uint32_t i = 0; i < n; ++i) {
        const glm::vec2 o = gpu::progressive_offset(p, i, 7u);
        ASSERT_GE(o.x, 0.0f);
        ASSERT_LT(o.x, 1.0f);
        mx += o.x;
        my += o.y;
        std::uint32_t state = gpu::rng_seed(p, i, 7u);
        const glm::vec2 t = gpu::sample_offset(i, 64u, state);
        sx += t.x;
        sy += t.y;
      }
    const double count = double(kPixels) * n;
    // Each offset is uniform: the mean's standard error is sqrt(1/12 / count) <= 0.0045.
    EXPECT_NEAR(mx / count, 0.5, 0.02) << n;
    EXPECT_NEAR(my / count, 0.5, 0.02) << n;
    if (n <= 16) {
      EXPECT_LT(sy / count, 0.35) << n << ": stratified prefixes sit in the top rows";
    }
    (void)sx;
  }
  // Every prefix of one pixel's sequence is spread: no two of the first 16 closer than 0.1.
  for (std::uint32_t p = 0; p < 64; ++p)
    for (std::uint32_t i = 0; i < 16; ++i)
      for (std::uint32_t j = 0; j < i; ++j) {
        glm::vec2 d = glm::abs(gpu::progressive_offset(p, i, 0u) - gpu::progressive_offset(p, j, 0u));
        d = glm::min(d, glm::vec2(1.0f) - d);  // the rotation wraps around the pixel
        EXPECT_GT(glm::length(d), 0.1f) << p << ": " << i << ", " << j;
      }
}
