// One frame over several devices at once. The oracle is the single-device frame: a hybrid frame
// must equal it bit for bit (beauty and every AOV) whichever device renders which tile, for any
// tile sizes and sample counts; every pixel is rendered and resolved exactly once; a region is
// the same pixels of the full frame; samples added over several calls (the preview) equal one
// call. Vulkan runs with validation on (lavapipe here) and a message fails the test.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <memory>

#include <OpenImageIO/imageio.h>

#include "cpu/cpu_backend.h"
#include "engine/error.h"
#include "engine/gltf_loader.h"
#include "engine/renderer.h"
#include "engine/tile_scheduler.h"
#include "engine/vulkan/vulkan_backend.h"
#include "scenes/builtin_scenes.h"
#include "support/render_helpers.h"
#include "support/tiled_scene.h"

namespace raio {
namespace {

// Forwards to another device and records the tiles it renders and resolves.
class Recording final : public Backend {
 public:
  Recording(Backend& inner, std::string id) : inner_(inner), id_(std::move(id)) {}
  std::string name() const override { return inner_.name(); }
  std::string id() const override { return id_; }
  std::string device() const override { return inner_.device(); }
  TileLimits tile_limits(std::uint32_t l) const override { return inner_.tile_limits(l); }
  bool film_in_host_memory() const override { return inner_.film_in_host_memory(); }
  void load_scene(const PreparedScene& s) override { inner_.load_scene(s); }
  void begin_frame(const FrameSetup& s) override { inner_.begin_frame(s); }
  void render_tiles(std::span<const PixelRect> tiles, std::uint32_t first, std::uint32_t n, std::vector<PassTime>& t,
                    const std::function<void(std::uint64_t)>& w) override {
    inner_.render_tiles(tiles, first, n, t, w);
    rendered.insert(rendered.end(), tiles.begin(), tiles.end());
  }
  void resolve(std::span<const PixelRect> tiles) override {
    inner_.resolve(tiles);
    resolved.insert(resolved.end(), tiles.begin(), tiles.end());
  }
  void upload(std::span<const PixelRect> tiles) override {
    inner_.upload(tiles);
    uploaded.insert(uploaded.end(), tiles.begin(), tiles.end());
  }
  Transfers transfers() const override { return inner_.transfers(); }
  std::vector<PixelRect> rendered, resolved, uploaded;

 private:
  Backend& inner_;
  std::string id_;
};

Scene mirror_f9() {
  Scene s = load_builtin_scene("paper:f9");
  for (auto& m : s.materials) m.mirror = glm::vec3(0.3f);  // bounce queues on every path
  return s;
}

RenderSettings settings(std::uint32_t w, std::uint32_t h, std::uint32_t spp) {
  RenderSettings s;
  s.width = w;
  s.height = h;
  s.spp = spp;
  s.depth = 3;
  s.aov = true;
  return s;
}

RenderResult on(const Scene& scene, const RenderSettings& rs, const std::vector<Backend*>& devices,
                SchedulerOptions options = {}) {
  RenderJob job = make_render_job(scene, rs);
  for (Backend* b : devices) b->load_scene(job.prepared);
  TileScheduler sched(devices, options);
  return render_frame(job, sched);
}

::testing::AssertionResult same_bits(const RenderResult& a, const RenderResult& b) {
  if (a.image.size() != b.image.size()) return ::testing::AssertionFailure() << "sizes differ";
  for (std::size_t i = 0; i < a.image.size(); ++i)
    if (std::memcmp(&a.image[i], &b.image[i], sizeof(glm::vec3)) != 0)
      return ::testing::AssertionFailure() << "beauty differs at pixel " << i;
  if (a.aov.size() != b.aov.size()) return ::testing::AssertionFailure() << "AOV sizes differ";
  for (std::size_t i = 0; i < a.aov.size(); ++i)
    if (std::memcmp(&a.aov[i], &b.aov[i], sizeof(gpu::AovItem)) != 0)
      return ::testing::AssertionFailure() << "AOV differs at pixel " << i;
  return ::testing::AssertionSuccess();
}

// How many times each pixel of the image appears in the rectangles.
std::vector<int> counts(std::uint32_t w, std::uint32_t h, const std::vector<const std::vector<PixelRect>*>& lists) {
  std::vector<int> c(std::size_t(w) * h, 0);
  for (const auto* l : lists)
    for (const PixelRect& t : *l)
      for (std::uint32_t y = t.y; y < t.y + t.h; ++y)
        for (std::uint32_t x = t.x; x < t.x + t.w; ++x) ++c[std::size_t(y) * w + x];
  return c;
}

struct Devices {
  std::unique_ptr<Backend> cpu = cpu::make_cpu_backend(1);
  std::unique_ptr<Backend> vk = vk::make_vulkan_backend(vk::vulkan_options("", true));  // no device: the test fails
  std::size_t validation_before = vk::validation_message_count();
  ~Devices() {
    const auto recent = vk::recent_validation_messages();
    EXPECT_EQ(vk::validation_message_count(), validation_before)
        << "Vulkan validation messages; the first kept: " << (recent.empty() ? std::string() : recent.front());
  }
};

TEST(Hybrid, RandomDealsEqualTheSingleDeviceFrameBitForBit) {
  Devices d;
  const Scene scene = mirror_f9();
  for (std::uint32_t spp : {1u, 3u}) {
    const RenderSettings rs = settings(72, 40, spp);
    const RenderResult want = on(scene, rs, {d.cpu.get()});
    EXPECT_GT(want.stats.reflection_rays, 0u);
    for (std::size_t cap : {std::size_t(0), std::size_t(900), std::size_t(211)})
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        RenderSettings r = rs;
        r.max_tile_pixels = cap;
        SchedulerOptions o;
        o.random_deal = seed;
        const RenderResult got = on(scene, r, {d.cpu.get(), d.vk.get()}, o);
        EXPECT_TRUE(same_bits(want, got)) << "spp " << spp << " cap " << cap << " seed " << seed;
        // The image's pixels went out once, from whichever film held them.
        const std::uint64_t pixels = 72 * 40;
        EXPECT_NEAR(got.stats.devices[0].share + got.stats.devices[1].share, 1.0, 1e-12);
        EXPECT_GE(got.stats.devices[1].transfers.to_host,
                  std::uint64_t(got.stats.devices[1].share * pixels + 0.5) * (sizeof(glm::vec4) + sizeof(gpu::AovItem)));
      }
  }
}

// The asset features (issue 11) on both devices at once: textures (bilinear, mipmapped by the
// ray cone), vertex colours, emission, alpha cut-outs for camera and shadow rays, back-face
// culling, a background and a rotated environment seen by a perspective camera's misses; each
// with random deals of tiles to the CPU and lavapipe, bit for bit against the CPU alone.
Scene corpus(const char* name) {
  return load_gltf_file(std::filesystem::path(RAIO_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / name);
}

// BoxTextured with every third texel of its base colour cleared and every triangle a MASK
// cut-out at 0.5 (half of them single-sided too): rays pass through the clear texels.
Scene cut_out_box() {
  Scene s = corpus("khronos-BoxTextured.glb");
  for (gpu::ShadingMaterial& m : s.shading_materials) m.alpha_cutoff = 0.5f;
  for (std::size_t i = 0; i < s.triangles.size(); ++i)
    s.triangles[i].flags |= gpu::RAIO_TRI_ALPHA_MASK | (i % 2 ? gpu::RAIO_TRI_CULL_BACK : 0u);
  for (const gpu::ShadingMaterial& m : s.shading_materials) {
    if (m.base_texture == gpu::RAIO_NO_TEXTURE) continue;
    const gpu::TextureRef& t = s.textures.refs[m.base_texture];
    const std::uint32_t texels = (t.size & 0xffffu) * (t.size >> 16);
    for (std::uint32_t k = 0; k < texels; k += 3) s.textures.words[t.offset + k] &= 0x00ffffffu;
  }
  return s;
}

std::filesystem::path environment_exr() {
  const auto dir = test::temp_dir("hybrid-env");
  const int w = 32, h = 16;
  std::vector<float> px(std::size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) px[(std::size_t(y) * w + x) * 3 + c] = 0.05f * float((x * 7 + y * 3 + c) % 11);
  const auto path = dir / "env.exr";
  auto out = OIIO::ImageOutput::create(path.string());
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  out->open(path.string(), spec);
  out->write_image(OIIO::TypeDesc::FLOAT, px.data());
  out->close();
  return path;
}

TEST(Hybrid, AssetFeaturesEqualTheSingleDeviceFrameBitForBit) {
  Devices d;
  const std::string env = environment_exr().string();
  struct Case {
    const char* name;
    Scene scene;
    bool sky;
  };
  std::vector<Case> cases;
  cases.push_back({"textured box", corpus("khronos-BoxTextured.glb"), false});
  cases.push_back({"texture settings", corpus("khronos-TextureSettingsTest.glb"), true});
  cases.push_back({"vertex colours", corpus("khronos-BoxVertexColors.glb"), false});
  cases.push_back({"emission", corpus("khronos-EmissiveStrengthTest.glb"), true});
  cases.push_back({"cut-outs", cut_out_box(), true});
  // Enough copies for a BVH of many leaves: the CPU's wide kernels filter the hits (issue 15).
  cases.push_back({"cut-out boxes", test::tiled(cut_out_box(), glm::ivec3(5, 4, 3), glm::vec3(1.4f)), false});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    RenderSettings rs = settings(80, 56, 2);
    rs.depth = 2;
    if (c.sky) {
      rs.environment = env;
      rs.environment_rotation = 37.0f;
      rs.environment_scale = 1.5f;
    } else {
      rs.background = {0.1f, 0.2f, 0.3f};
    }
    const RenderResult want = on(c.scene, rs, {d.cpu.get()});
    for (std::uint64_t seed : {5u, 6u}) {
      RenderSettings r = rs;
      r.max_tile_pixels = seed == 5 ? 0 : 333;
      SchedulerOptions o;
      o.random_deal = seed;
      EXPECT_TRUE(same_bits(want, on(c.scene, r, {d.cpu.get(), d.vk.get()}, o))) << "seed " << seed;
    }
    EXPECT_TRUE(same_bits(want, on(c.scene, rs, {d.vk.get()})));
  }
}

TEST(Hybrid, ThreadedFramesEqualTheSingleDeviceFrameAndCoverEveryPixelOnce) {
  Devices d;
  const Scene scene = mirror_f9();
  RenderSettings rs = settings(96, 64, 2);
  const RenderResult want = on(scene, rs, {d.vk.get()});
  rs.max_tile_pixels = 1000;  // many tiles, so both devices take some
  for (Balance b : {Balance::guided, Balance::slabs}) {
    Recording cpu(*d.cpu, "cpu"), vk(*d.vk, "vulkan:0");
    SchedulerOptions o;
    o.balance = b;
    const RenderResult got = on(scene, rs, {&cpu, &vk}, o);
    EXPECT_TRUE(same_bits(want, got)) << balance_name(b);
    const std::vector<int> rendered = counts(96, 64, {&cpu.rendered, &vk.rendered});
    const std::vector<int> resolved = counts(96, 64, {&cpu.resolved, &vk.resolved});
    for (std::size_t i = 0; i < rendered.size(); ++i) {
      ASSERT_EQ(rendered[i], 1) << "pixel " << i << " " << balance_name(b);
      ASSERT_EQ(resolved[i], 1) << "pixel " << i << " " << balance_name(b);
    }
    EXPECT_EQ(cpu.rendered.size() + vk.rendered.size(), got.stats.tiles);
    std::printf("%s: cpu %zu tiles (%.0f%%), vulkan %zu tiles (%.0f%%)\n", balance_name(b), cpu.rendered.size(),
                100 * got.stats.devices[0].share, vk.rendered.size(), 100 * got.stats.devices[1].share);
  }
}

TEST(Hybrid, RegionIsTheSamePixelsOfTheFullFrame) {
  Devices d;
  const Scene scene = mirror_f9();
  const RenderSettings full = settings(80, 60, 2);
  const RenderResult whole = on(scene, full, {d.cpu.get()});
  RenderSettings crop = full;
  crop.region = {13, 7, 50, 31};
  const std::vector<std::vector<Backend*>> sets = {{d.cpu.get()}, {d.vk.get()}, {d.cpu.get(), d.vk.get()}};
  for (const auto& devices : sets) {
    SchedulerOptions o;
    o.random_deal = 5;
    RenderSettings c = crop;
    c.max_tile_pixels = 300;
    const RenderResult part = on(scene, c, devices, o);
    ASSERT_EQ(part.width, 50u);
    ASSERT_EQ(part.height, 31u);
    EXPECT_EQ(part.region, crop.region);
    for (std::uint32_t y = 0; y < 31; ++y)
      for (std::uint32_t x = 0; x < 50; ++x) {
        const std::size_t a = std::size_t(y + 7) * 80 + (x + 13), b = std::size_t(y) * 50 + x;
        ASSERT_EQ(std::memcmp(&whole.image[a], &part.image[b], sizeof(glm::vec3)), 0) << x << "," << y;
        ASSERT_EQ(std::memcmp(&whole.aov[a], &part.aov[b], sizeof(gpu::AovItem)), 0) << x << "," << y;
      }
    // Only the region's pixels were rendered.
    EXPECT_EQ(part.stats.primary_rays, 50u * 31u * 2u);
  }
  crop.region = {70, 50, 20, 20};
  EXPECT_THROW(make_render_job(scene, crop), Error);
}

// The preview adds one sample per call; tiles keep their device from call to call, and a
// device that runs out takes (and uploads) others' tiles. The sums must be one call's.
TEST(Hybrid, SamplesOverSeveralCallsEqualOneCall) {
  Devices d;
  const Scene scene = mirror_f9();
  // AOVs are sums over samples too: a tile moving to another device mid-frame takes them along.
  RenderSettings rs = settings(64, 48, 4);
  const RenderResult want = on(scene, rs, {d.cpu.get()});
  RenderJob job = make_render_job(scene, rs);
  for (std::uint64_t seed : {0u, 7u, 8u}) {
    Recording cpu(*d.cpu, "cpu"), vk(*d.vk, "vulkan:0");
    cpu.load_scene(job.prepared);
    vk.load_scene(job.prepared);
    SchedulerOptions o;
    o.random_deal = seed;
    TileScheduler sched({&cpu, &vk}, o);
    HostFilm film;
    film.reset({0, 0, 64, 48}, true);
    FrameInput in;
    in.fp = frame_params(job);
    in.camera = job.camera;
    in.host = &film;
    in.max_tile_pixels = 400;
    in.graph = [&](std::size_t t, std::size_t f) { return graph_for(job, t, f); };
    sched.begin(in);
    for (std::uint32_t k = 0; k < 4; ++k) sched.render(k, 1);
    const float inv = 1.0f / 4.0f;
    for (std::size_t i = 0; i < want.image.size(); ++i) {
      const glm::vec3 got = glm::vec3(film.sums[i]) * inv;
      ASSERT_EQ(std::memcmp(&got, &want.image[i], sizeof got), 0) << "pixel " << i << " seed " << seed;
      const gpu::AovItem aov = aov_mean(film.sums[i], &film.aov[i], 4);
      ASSERT_EQ(std::memcmp(&aov, &want.aov[i], sizeof aov), 0) << "AOV of pixel " << i << " seed " << seed;
    }
    if (seed) {
      EXPECT_FALSE(vk.uploaded.empty()) << "random deals move tiles between devices";
    }
  }
}

}  // namespace
}  // namespace raio

namespace raio {
namespace {

// Two facing mirrors a camera looks between: every path bounces as deep as --depth allows.
Scene mirror_corridor() {
  Scene s;
  s.source = "mirror corridor";
  gpu::Material m = default_material();
  m.diffuse = glm::vec3(0.1f);
  m.specular = glm::vec3(0.0f);
  m.mirror = glm::vec3(0.9f);
  s.materials = {m};
  const float e = 400.0f;
  for (float z : {-1.0f, 1.0f}) {
    add_triangle(s, {-e, -e, z}, {e, -e, z}, {e, e, z}, 0, nullptr);
    add_triangle(s, {-e, -e, z}, {e, e, z}, {-e, e, z}, 0, nullptr);
  }
  gpu::Light l{};
  l.type = gpu::RAIO_LIGHT_POINT;
  l.position = {0.3f, 0.2f, 0.0f};
  l.intensity = glm::vec3(2.0f);
  s.lights = {l};
  CameraDesc c;
  c.yfov = 0.6f;
  // At z = 0.5 looking down -Z, turned a little about Y and X so paths drift along the mirrors.
  c.to_world = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, 0.5f)) *
               glm::rotate(glm::mat4(1.0f), 0.2f, glm::vec3(0, 1, 0)) *
               glm::rotate(glm::mat4(1.0f), 0.1f, glm::vec3(1, 0, 0));
  s.cameras = {c};
  return s;
}

// The depth limit has one owner (RAIO_MAX_DEPTH): --depth accepts it and the Vulkan counter
// buffer tracks it, so a path can bounce the whole way on every device (it failed mid-frame at
// bounce 31 before).
TEST(Hybrid, DeepestPathsRenderAlikeOnEveryDevice) {
  Devices d;
  const Scene scene = mirror_corridor();
  RenderSettings rs = settings(24, 16, 1);
  rs.depth = kMaxDepth;
  const RenderResult want = on(scene, rs, {d.cpu.get()});
  EXPECT_EQ(want.stats.reflection_rays, std::uint64_t(kMaxDepth) * 24 * 16);  // every path, every bounce
  EXPECT_TRUE(same_bits(want, on(scene, rs, {d.vk.get()})));
  SchedulerOptions o;
  o.random_deal = 3;
  RenderSettings r = rs;
  r.max_tile_pixels = 50;
  EXPECT_TRUE(same_bits(want, on(scene, r, {d.cpu.get(), d.vk.get()}, o)));
  rs.depth = kMaxDepth + 1;
  EXPECT_THROW(validate(rs), Error);
}

// The GPU profile (storage-buffer reads, no dispatch ranges) on lavapipe: the same image, and
// validation clean with the other binding layout.
TEST(Hybrid, GpuProfileRendersTheSameImage) {
  Devices d;
  vk::VulkanOptions o = vk::vulkan_options("", true);
  o.profile = "gpu";
  auto gpu_profile = vk::make_vulkan_backend(o);
  const Scene scene = mirror_f9();
  RenderSettings rs = settings(64, 48, 2);
  rs.max_tile_pixels = 700;
  const RenderResult want = on(scene, rs, {d.cpu.get()});
  EXPECT_TRUE(same_bits(want, on(scene, rs, {gpu_profile.get()})));
  EXPECT_TRUE(same_bits(want, on(scene, rs, {d.cpu.get(), gpu_profile.get()})));
}

SchedulerOptions fault(const std::string& device, std::size_t after, bool at_resolve = false, std::uint64_t deal = 0) {
  SchedulerOptions o;
  o.random_deal = deal;
  FaultInjection f;
  f.device = device;
  f.after_tiles = after;
  f.at_resolve = at_resolve;
  o.faults.push_back(f);
  return o;
}

// A device that fails mid-frame gives its unresolved tiles back; the others finish the frame,
// which is the same image, and the frame names the device in a warning.
TEST(Hybrid, AFailingDeviceLeavesTheFrameToTheOthers) {
  Devices d;
  const Scene scene = mirror_f9();
  RenderSettings rs = settings(80, 48, 2);
  const RenderResult want = on(scene, rs, {d.cpu.get()});
  rs.max_tile_pixels = 400;
  struct Case {
    std::string device;
    std::size_t after;
    bool at_resolve;
    std::uint64_t deal;
  };
  // Dealt frames, so which device holds which tile when the fault fires is the seed's (threaded
  // frames with a fault: tests/test_cli_devices.cpp, on a frame big enough for both devices).
  const Case cases[] = {{"vulkan:0", 0, false, 14}, {"vulkan:0", 0, true, 15}, {"cpu", 1, false, 16},
                        {"cpu", 3, false, 11},      {"vulkan:0", 4, false, 12}, {"vulkan:0", 2, true, 13}};
  for (const Case& c : cases) {
    // Each case its own devices: a failed device stays failed for its scheduler's life.
    auto cpu = cpu::make_cpu_backend(1);
    auto vkb = vk::make_vulkan_backend(vk::vulkan_options("", true));
    Recording rc(*cpu, "cpu"), rv(*vkb, vkb->id());
    const RenderResult got = on(scene, rs, {&rc, &rv}, fault(c.device, c.after, c.at_resolve, c.deal));
    SCOPED_TRACE(c.device + " after " + std::to_string(c.after) + (c.at_resolve ? " at resolve" : "") + " deal " +
                 std::to_string(c.deal));
    EXPECT_TRUE(same_bits(want, got));
    ASSERT_EQ(got.stats.warnings.size(), 1u);
    EXPECT_NE(got.stats.warnings[0].find("device " + c.device + " failed"), std::string::npos) << got.stats.warnings[0];
    const std::size_t failed = c.device == "cpu" ? 0 : 1;
    EXPECT_TRUE(got.stats.devices[failed].failed);
    EXPECT_DOUBLE_EQ(got.stats.devices[failed].share, 0.0);
    EXPECT_DOUBLE_EQ(got.stats.devices[1 - failed].share, 1.0);
    // Every pixel was delivered once, by the device that stayed.
    const std::vector<int> resolved = counts(80, 48, {failed ? &rc.resolved : &rv.resolved});
    for (std::size_t i = 0; i < resolved.size(); ++i) ASSERT_EQ(resolved[i], 1) << "pixel " << i;
  }
}

TEST(Hybrid, WhenEveryDeviceFailsTheFrameFails) {
  Devices d;
  const Scene scene = mirror_f9();
  RenderSettings rs = settings(40, 30, 1);
  SchedulerOptions o = fault("cpu", 1);
  FaultInjection f;
  f.device = d.vk->id();
  f.after_tiles = 0;
  o.faults.push_back(f);
  rs.max_tile_pixels = 200;
  try {
    on(scene, rs, {d.cpu.get(), d.vk.get()}, o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("every device failed"), std::string::npos) << what;
    EXPECT_NE(what.find("cpu: "), std::string::npos) << what;
    EXPECT_NE(what.find(d.vk->id() + ": "), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line";
  }
}

// In the preview's later samples the host film holds every pixel's sums, so a Vulkan device
// that fails halfway is replaced by uploading those sums to the others.
TEST(Hybrid, AFailureBetweenSamplesKeepsTheSums) {
  Devices d;
  const Scene scene = mirror_f9();
  RenderSettings rs = settings(64, 48, 3);
  rs.aov = false;
  const RenderResult want = on(scene, rs, {d.cpu.get()});
  RenderJob job = make_render_job(scene, rs);
  auto vkb = vk::make_vulkan_backend(vk::vulkan_options("", true));
  d.cpu->load_scene(job.prepared);
  vkb->load_scene(job.prepared);
  // Its fourth tile is in the second sample: 64x48 at 400-pixel tiles is 8+ tiles a sample.
  TileScheduler sched({d.cpu.get(), vkb.get()}, fault(vkb->id(), 3, false, 21));
  HostFilm film;
  film.reset({0, 0, 64, 48}, false);
  FrameInput in;
  in.fp = frame_params(job);
  in.camera = job.camera;
  in.host = &film;
  in.max_tile_pixels = 400;
  in.graph = [&](std::size_t t, std::size_t f) { return graph_for(job, t, f); };
  sched.begin(in);
  for (std::uint32_t k = 0; k < 3; ++k) EXPECT_FALSE(sched.render(k, 1).host_film_damaged);
  EXPECT_TRUE(sched.failed(1));
  for (std::size_t i = 0; i < want.image.size(); ++i) {
    const glm::vec3 got = glm::vec3(film.sums[i]) * (1.0f / 3.0f);
    ASSERT_EQ(std::memcmp(&got, &want.image[i], sizeof got), 0) << "pixel " << i;
  }
}

}  // namespace
}  // namespace raio

namespace raio {
namespace {

// A device whose film holds fewer pixels than the region: the renderer cuts the region into
// bands of rows that fit, one begin/render/resolve each, and the image is the same.
class SmallFilm final : public Backend {
 public:
  SmallFilm(Backend& inner, std::size_t film) : inner_(inner), film_(film) {}
  std::string name() const override { return inner_.name(); }
  std::string id() const override { return inner_.id(); }
  std::string device() const override { return inner_.device(); }
  TileLimits tile_limits(std::uint32_t l) const override {
    TileLimits t = inner_.tile_limits(l);
    t.max_film_pixels = film_;
    return t;
  }
  bool film_in_host_memory() const override { return inner_.film_in_host_memory(); }
  void load_scene(const PreparedScene& s) override { inner_.load_scene(s); }
  void begin_frame(const FrameSetup& s) override {
    EXPECT_LE(s.host->region.pixels(), film_);
    ++frames;
    inner_.begin_frame(s);
  }
  void render_tiles(std::span<const PixelRect> t, std::uint32_t f, std::uint32_t n, std::vector<PassTime>& p,
                    const std::function<void(std::uint64_t)>& w) override {
    inner_.render_tiles(t, f, n, p, w);
  }
  void resolve(std::span<const PixelRect> t) override { inner_.resolve(t); }
  void upload(std::span<const PixelRect> t) override { inner_.upload(t); }
  Transfers transfers() const override { return inner_.transfers(); }
  int frames = 0;

 private:
  Backend& inner_;
  std::size_t film_;
};

TEST(Hybrid, ARegionLargerThanAFilmIsRenderedInBands) {
  Devices d;
  const Scene scene = mirror_f9();
  const RenderSettings rs = settings(60, 40, 2);
  const RenderResult want = on(scene, rs, {d.cpu.get()});
  SmallFilm vk(*d.vk, 700);  // 11 rows of 60 pixels
  SchedulerOptions o;
  o.random_deal = 9;
  const RenderResult got = on(scene, rs, {d.cpu.get(), &vk}, o);
  EXPECT_TRUE(same_bits(want, got));
  EXPECT_EQ(vk.frames, 4);  // 40 rows in bands of 11
}

}  // namespace
}  // namespace raio
