// The Vulkan executor against an independent oracle: a plain sequential C++ loop over the
// shared stage functions (kernels/shared/stages.h), written here from the frame's definition
// rather than taken from cpu/. A hand-made scene with two lights, a shadow caster and a mirror
// exercises every pass, the reflection queue (atomic appends, indirect dispatch), two tiles and
// several samples. Runs with validation (synchronization validation included) and fails on any
// message. Fails, never skips, when no Vulkan device exists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/frame_plan.h"
#include "engine/vulkan/context.h"
#include "engine/vulkan/vulkan_backend.h"
#include "shared/bindings.h"
#include "shared/stages.h"

namespace raio {
namespace {

using namespace gpu;

gpu::Triangle tri(glm::vec3 a, glm::vec3 b, glm::vec3 c, std::uint32_t id, std::uint32_t mat) {
  gpu::Triangle t{};
  t.v0 = a;
  t.v1 = b;
  t.v2 = c;
  t.id = id;
  t.material = mat;
  return t;
}

PreparedScene test_scene() {
  PreparedScene s;
  const float e = 3.0f;
  s.triangles = {tri({-e, 0, -e}, {-e, 0, e}, {e, 0, e}, 0, 0), tri({-e, 0, -e}, {e, 0, e}, {e, 0, -e}, 1, 0),
                 // A blocker above the floor: shadows of both lights.
                 tri({-0.8f, 1.0f, -0.5f}, {0.2f, 1.0f, 0.6f}, {0.6f, 1.2f, -0.6f}, 2, 2),
                 // A vertical mirror at the back: bounce rays hit the floor and the blocker.
                 tri({-2.5f, 0.0f, -2.0f}, {2.5f, 0.0f, -2.0f}, {0.0f, 2.5f, -2.4f}, 3, 1)};
  gpu::Material floor{};
  floor.diffuse = {0.7f, 0.7f, 0.6f};
  floor.specular = {0.2f, 0.2f, 0.2f};
  floor.shininess = 20.0f;
  floor.ambient = {1.0f, 1.0f, 1.0f};
  gpu::Material mirror{};
  mirror.diffuse = {0.05f, 0.05f, 0.05f};
  mirror.mirror = {0.8f, 0.85f, 0.9f};
  mirror.shininess = 1.0f;
  gpu::Material red{};
  red.diffuse = {0.8f, 0.1f, 0.1f};
  red.ambient = {0.5f, 0.5f, 0.5f};
  red.shininess = 1.0f;
  s.materials = {floor, mirror, red};
  gpu::Light point{};
  point.type = RAIO_LIGHT_POINT;
  point.position = {1.0f, 4.0f, 2.0f};
  point.intensity = {30.0f, 28.0f, 25.0f};
  gpu::Light sun{};
  sun.type = RAIO_LIGHT_DIRECTIONAL;
  sun.direction = glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f));
  sun.intensity = {1.5f, 1.5f, 1.7f};
  s.lights = {point, sun};
  return s;
}

gpu::Camera test_camera(std::uint32_t w, std::uint32_t h) {
  gpu::Camera c{};
  c.projection = RAIO_CAMERA_PERSPECTIVE;
  c.eye = {0.0f, 1.5f, 5.0f};
  const glm::vec3 fwd = glm::normalize(glm::vec3(0.0f, -0.25f, -1.0f));
  const glm::vec3 right = glm::normalize(glm::cross(fwd, glm::vec3(0, 1, 0)));
  const glm::vec3 up = glm::cross(right, fwd);
  const float hh = 0.5f, hw = hh * float(w) / float(h);
  c.forward = fwd;
  c.p0 = c.eye + fwd - right * hw + up * hh;
  c.du = right * (2.0f * hw / float(w));
  c.dv = -up * (2.0f * hh / float(h));
  return c;
}

struct Items {
  std::vector<std::uint64_t> rays;     // per bounce
  std::vector<std::uint64_t> shadows;  // tested, per bounce
};

// The frame by definition, one item at a time, for one tile and a run of samples.
void reference_tile(const PreparedScene& ps, const FramePlanOptions& o, const FrameParams& fp0, std::uint32_t samples,
                    const Camera& cam, std::vector<glm::vec4>& film, std::vector<AovItem>* aov, Items& items) {
  SceneView scene{ps.triangles.data(), ps.nodes.empty() ? nullptr : ps.nodes.data(), nullptr, ps.materials.data(),
                  ps.lights.empty() ? nullptr : ps.lights.data()};
  items.rays.assign(o.bounces + 1, 0);
  items.shadows.assign(o.bounces + 1, 0);
  for (std::uint32_t s = 0; s < samples; ++s) {
    FrameParams fp = fp0;
    fp.sample_index = fp0.sample_index + s;
    std::vector<RayItem> rays;
    for (std::uint32_t i = 0; i < fp.tile_pixels; ++i) rays.push_back(raygen_item(fp, cam, i));
    if (o.kind == FrameKind::ray_direction) {
      for (const auto& r : rays) film[r.pixel] += glm::vec4(direction_color(r), 0.0f);
      continue;
    }
    for (std::uint32_t b = 0; b <= o.bounces; ++b) {
      items.rays[b] += rays.size();
      std::vector<RayItem> next;
      std::vector<ShadowItem> shadows(rays.size() * fp.light_count);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const RayItem& r = rays[i];
        const std::size_t px = r.pixel;  // the film index
        const HitItem h = trace_closest(scene, fp, r.origin, r.dir, r.tmax);
        const bool want_aov = aov && aov_pending(r);
        if (h.prim == RAIO_NO_HIT) {
          if (want_aov) aov_add_escape(scene, (*aov)[px], fp, cam, r);
          continue;  // its shadow slots stay empty (tmax = 0)
        }
        const SurfacePoint sp = surface_at(scene, fp, r, h);
        film[px] += glm::vec4(shade_ambient(scene, fp, r, sp), film_coverage(r));
        for (std::uint32_t l = 0; l < fp.light_count; ++l) shadows[i * fp.light_count + l] = shadow_item(scene, r, sp, l);
        RayItem m;
        const bool reflected = b < o.bounces && reflection_item(scene, fp, r, sp, m);
        if (want_aov && aov_add_hit((*aov)[px], fp, cam, r, h, sp, reflected)) m.depth |= RAIO_DEPTH_AOV_PENDING;
        if (reflected) next.push_back(m);
      }
      for (std::size_t i = 0; i < rays.size(); ++i)
        for (std::uint32_t l = 0; l < fp.light_count; ++l) {
          const ShadowItem& sh = shadows[i * fp.light_count + l];
          if (sh.tmax <= 0.0f) continue;
          ++items.shadows[b];
          if (!trace_any(scene, fp, sh.origin, sh.dir, sh.tmax))
            film[rays[i].pixel] += glm::vec4(sh.radiance, 0.0f);
        }
      rays = std::move(next);
    }
  }
}

std::unique_ptr<Backend> make_backend() {
  // No try/catch: a missing device must fail the test, not skip it.
  auto b = vk::make_vulkan_backend(vk::vulkan_options("", true));
  std::printf("ran on %s\n", b->device().c_str());
  return b;
}

struct Frame {
  std::uint32_t w = 40, h = 30, spp = 1;
  std::uint32_t nx = 2, ny = 1;  // a grid of tiles, the last column and row ragged
  FrameKind kind = FrameKind::render;
  std::uint32_t bounces = 2;
  bool aov = true;
};

std::vector<PixelRect> grid(std::uint32_t w, std::uint32_t h, std::uint32_t nx, std::uint32_t ny) {
  std::vector<PixelRect> out;
  const std::uint32_t tw = w / nx, th = h / ny;
  for (std::uint32_t j = 0; j < ny; ++j)
    for (std::uint32_t i = 0; i < nx; ++i)
      out.push_back({i * tw, j * th, i + 1 == nx ? w - i * tw : tw, j + 1 == ny ? h - j * th : th});
  return out;
}

void check_frame(const Frame& f) {
  const std::size_t before = vk::validation_message_count();
  auto backend = make_backend();
  PreparedScene ps = test_scene();
  backend->load_scene(ps);
  const std::uint32_t pixels = f.w * f.h;
  const std::vector<PixelRect> tiles = grid(f.w, f.h, f.nx, f.ny);
  std::size_t largest = 0;
  for (const auto& t : tiles) largest = std::max(largest, t.pixels());
  FramePlanOptions o;
  o.kind = f.kind;
  o.tile_pixels = largest;
  o.film_pixels = pixels;
  o.light_count = std::uint32_t(ps.lights.size());
  o.bounces = f.bounces;
  o.aov = f.aov;
  o.triangles = ps.triangles.size();
  o.materials = ps.materials.size();
  const RenderGraph rg = build_frame_graph(o);
  const Camera cam = test_camera(f.w, f.h);

  FrameParams fp{};
  fp.width = f.w;
  fp.height = f.h;
  fp.spp = f.spp;
  fp.seed = 7;
  fp.max_depth = f.bounces;
  fp.light_count = o.light_count;
  fp.triangle_count = std::uint32_t(ps.triangles.size());
  fp.flags = f.aov ? RAIO_FLAG_WRITE_AOV : 0u;
  fp.ambient = {0.05f, 0.05f, 0.06f};
  HostFilm host;
  host.reset({0, 0, f.w, f.h}, f.aov);
  FrameSetup setup;
  setup.graph = &rg;
  setup.fp = fp;
  setup.camera = cam;
  setup.host = &host;
  backend->begin_frame(setup);

  std::vector<glm::vec4> film_ref(pixels, glm::vec4(0.0f));
  std::vector<AovItem> aov_ref(pixels);
  std::uint64_t vk_rays = 0, ref_rays = 0, vk_shadows = 0, ref_shadows = 0;
  for (const PixelRect& t : tiles) {
    std::vector<PassTime> times;
    // Two calls (sample 0, then the rest), the film staying on the device between them.
    backend->render_tiles({&t, 1}, 0, 1, times);
    if (f.spp > 1) backend->render_tiles({&t, 1}, 1, f.spp - 1, times);
    FrameParams tfp = fp;
    set_tile(tfp, host.region, t);
    Items items;
    reference_tile(ps, o, tfp, f.spp, cam, film_ref, f.aov ? &aov_ref : nullptr, items);
    for (const PassTime& pt : times) {
      EXPECT_GE(pt.ms, 0.0) << pt.pass;
      if (pt.stage == "intersect") vk_rays += pt.items;
      if (pt.stage == "occlude") vk_shadows += pt.items;
    }
    for (auto r : items.rays) ref_rays += r;
    for (auto r : items.shadows) ref_shadows += r;
  }
  const Transfers t0 = backend->transfers();
  backend->resolve(tiles);
  const Transfers t1 = backend->transfers();
  // The film crosses once, after every sample: one vec4 (and one AovItem) per pixel.
  const bool aov = f.aov && rg.graph.buffer_at(RAIO_BIND_AOV) != kNoBuffer;
  EXPECT_EQ(t1.to_host - t0.to_host, std::uint64_t(pixels) * (sizeof(glm::vec4) + (aov ? sizeof(AovItem) : 0)));

  double max_diff = 0.0, sum2 = 0.0;
  std::size_t aov_mismatch = 0;
  for (std::size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 4; ++c) {
      const double d = std::abs(double(host.sums[i][c]) - double(film_ref[i][c]));
      max_diff = std::max(max_diff, d);
      sum2 += d * d;
    }
    if (f.aov && host.aov[i].primid != aov_ref[i].primid) ++aov_mismatch;
  }
  const double rmse = std::sqrt(sum2 / (4.0 * pixels));
  std::printf("film vs sequential C++ oracle: max abs diff %.3g, RMSE %.3g; primid mismatches %zu of %u; "
              "rays %llu/%llu shadow rays %llu/%llu\n",
              max_diff, rmse, aov_mismatch, pixels, (unsigned long long)vk_rays, (unsigned long long)ref_rays,
              (unsigned long long)vk_shadows, (unsigned long long)ref_shadows);
  // Only FMA contraction in lavapipe's JIT separates the two; radiance here is O(1).
  EXPECT_LT(max_diff, 1e-3);
  EXPECT_LT(rmse, 1e-4);
  EXPECT_EQ(aov_mismatch, 0u);
  if (f.kind == FrameKind::render) {
    EXPECT_EQ(vk_rays, ref_rays);
    EXPECT_EQ(vk_shadows, ref_shadows);
    if (f.bounces > 0) {
      EXPECT_GT(ref_rays, std::uint64_t(pixels) * f.spp);  // the mirror sent bounce rays
    }
  }
  const std::size_t messages = vk::validation_message_count() - before;
  for (const auto& m : vk::recent_validation_messages()) std::printf("validation: %s\n", m.c_str());
  EXPECT_EQ(messages, 0u);
}

TEST(VulkanExecutor, RenderOneSampleTwoTiles) { check_frame({}); }

TEST(VulkanExecutor, RenderThreeSamplesSixTiles) {
  Frame f;
  f.spp = 3;
  f.nx = 3;
  f.ny = 2;
  check_frame(f);
}

TEST(VulkanExecutor, RenderNoBouncesNoAov) {
  Frame f;
  f.bounces = 0;
  f.aov = false;
  check_frame(f);
}

TEST(VulkanExecutor, RayDirectionGraph) {
  Frame f;
  f.kind = FrameKind::ray_direction;
  f.spp = 2;
  check_frame(f);
}

TEST(VulkanExecutor, FillGraphs) {
  for (FrameKind k : {FrameKind::fill_x, FrameKind::fill_y}) {
    const std::size_t before = vk::validation_message_count();
    auto backend = make_backend();
    backend->load_scene(test_scene());
    FramePlanOptions o;
    o.kind = k;
    o.tile_pixels = 300;
    o.film_pixels = 600;
    const RenderGraph rg = build_frame_graph(o);
    FrameParams fp{};
    fp.width = 20;
    fp.height = 30;
    fp.spp = 1;
    HostFilm host;
    host.reset({0, 0, 20, 30}, false);
    FrameSetup setup;
    setup.graph = &rg;
    setup.fp = fp;
    setup.camera = test_camera(20, 30);
    setup.host = &host;
    backend->begin_frame(setup);
    const PixelRect tile{5, 10, 15, 20};  // inside the image, off its corner
    std::vector<PassTime> times;
    backend->render_tiles({&tile, 1}, 0, 1, times);
    backend->resolve({&tile, 1});
    for (std::uint32_t y = 0; y < 30; ++y)
      for (std::uint32_t x = 0; x < 20; ++x) {
        const glm::vec3 want = tile.contains({x, y, 1, 1}) ? fill_color(fp, x, y, k == FrameKind::fill_x) : glm::vec3(0.0f);
        ASSERT_EQ(glm::vec3(host.sums[host.index(x, y)]), want) << x << "," << y;  // no arithmetic to round differently
      }
    ASSERT_EQ(times.size(), 1u);
    EXPECT_EQ(times[0].items, 300u);
    EXPECT_EQ(vk::validation_message_count() - before, 0u);
  }
}

// The counter the other tests rely on really counts: a deliberately invalid call (a buffer of
// size 0, VUID-VkBufferCreateInfo-size-00912) must raise it.
TEST(VulkanValidation, CountsADeliberateError) {
  vk::Context ctx("", true);
  const std::size_t before = vk::validation_message_count();
  VkBufferCreateInfo bci{};
  bci.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  bci.size = 0;
  bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer b = VK_NULL_HANDLE;
  if (vkCreateBuffer(ctx.device(), &bci, nullptr, &b) == VK_SUCCESS && b) vkDestroyBuffer(ctx.device(), b, nullptr);
  EXPECT_GT(vk::validation_message_count(), before);
}

}  // namespace
}  // namespace raio
