// AOVs and alpha as a compositor or a denoiser reads them (docs/aov.md), on both backends:
// coverage against an analytic edge; every AOV of a 2-spp render against its two 1-spp
// renders at sample indices 0 and 1; albedo and normal through a perfect mirror against the
// surface it shows (and the sky it escapes to); a metal's albedo; camera z against depth times
// the ray's cosine to the view axis. Each render is checked bit for bit against the other backend
// (the Vulkan one under the validation layer, which must stay silent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "cpu/cpu_backend.h"
#include "engine/gltf_loader.h"
#include "engine/renderer.h"
#include "engine/vulkan/vulkan_backend.h"
#include "scenes/scene_source.h"
#include "support/gltf_writer.h"
#include "support/render_helpers.h"

namespace raio {
namespace {

struct Devices {
  std::unique_ptr<Backend> cpu = cpu::make_cpu_backend(2);
  std::unique_ptr<Backend> vk = vk::make_vulkan_backend(vk::vulkan_options("", true));  // no device: the test fails
  std::size_t validation_before = vk::validation_message_count();
  std::vector<Backend*> both() { return {cpu.get(), vk.get()}; }
  ~Devices() {
    const auto recent = vk::recent_validation_messages();
    EXPECT_EQ(vk::validation_message_count(), validation_before)
        << "Vulkan validation messages; the first kept: " << (recent.empty() ? std::string() : recent.front());
  }
};

void expect_same_bits(const RenderResult& a, const RenderResult& b) {
  ASSERT_EQ(a.image.size(), b.image.size());
  ASSERT_EQ(a.aov.size(), b.aov.size());
  EXPECT_EQ(std::memcmp(a.image.data(), b.image.data(), a.image.size() * sizeof(glm::vec3)), 0) << "beauty";
  for (std::size_t i = 0; i < a.aov.size(); ++i)
    ASSERT_EQ(std::memcmp(&a.aov[i], &b.aov[i], sizeof(gpu::AovItem)), 0) << "AOV of pixel " << i;
}

gpu::Material matte(glm::vec3 diffuse) {
  gpu::Material m = default_material();
  m.diffuse = diffuse;
  m.specular = glm::vec3(0.0f);
  m.mirror = glm::vec3(0.0f);
  m.ambient = glm::vec3(0.0f);
  return m;
}

void add_quad(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, std::uint32_t material) {
  add_triangle(s, a, b, c, material, nullptr);
  add_triangle(s, a, c, d, material, nullptr);
}

// An orthographic camera at the origin looking down -Z over x, y in [-1, 1].
CameraDesc ortho() {
  CameraDesc c;
  c.projection = CameraDesc::Projection::orthographic;
  c.xmag = c.ymag = 1.0f;
  return c;
}

RenderSettings settings(std::uint32_t w, std::uint32_t h, std::uint32_t spp) {
  RenderSettings s;
  s.width = w;
  s.height = h;
  s.spp = spp;
  s.aov = true;
  s.alpha = true;
  return s;
}

// A quad whose right edge lies half-way across pixel column 8 of 16: over the pixels' width
// of 2/16, columns 0-7 are covered, 8 half, 9-15 not (4 spp: 2 x 2 strata, so exactly half of
// column 8's samples lie left of the edge).
TEST(Aov, AlphaIsTheCoverageAndIgnoresTheBackground) {
  Devices d;
  Scene scene;
  scene.source = "half-covered column";
  scene.materials = {matte(glm::vec3(0.5f))};
  const float edge = -1.0f + 8.5f * (2.0f / 16.0f);
  add_quad(scene, {-3, -3, -5}, {edge, -3, -5}, {edge, 3, -5}, {-3, 3, -5}, 0);
  scene.cameras = {ortho()};
  RenderSettings rs = settings(16, 16, 4);
  RenderResult first;
  for (float background : {0.0f, 0.75f}) {
    rs.background = glm::vec3(background);
    for (Backend* b : d.both()) {
      const RenderResult r = test::render_with(scene, *b, rs);
      ASSERT_EQ(r.aov.size(), 256u);
      for (std::uint32_t y = 0; y < 16; ++y)
        for (std::uint32_t x = 0; x < 16; ++x) {
          const float want = x < 8 ? 1.0f : x == 8 ? 0.5f : 0.0f;
          ASSERT_EQ(r.aov[y * 16 + x].alpha, want) << b->name() << " pixel " << x << "," << y;
        }
      if (first.aov.empty()) first = r;
      for (std::size_t i = 0; i < r.aov.size(); ++i) ASSERT_EQ(r.aov[i].alpha, first.aov[i].alpha);
    }
  }
}

// An alpha-masked cut-out is a miss: a card whose COLOR_0 alpha falls from 1 at x = -1 to 0 at
// x = 1 (cutoff 0.5) covers only its left half; nothing lies behind it.
TEST(Aov, AlphaMaskedCutOutsAreMisses) {
  Devices d;
  using nlohmann::json;
  test::GltfWriter w;
  const int pos = w.add_vec3({{-1, -0.5f, 0}, {1, -0.5f, 0}, {1, 0.5f, 0}, {-1, 0.5f, 0}});
  const std::vector<float> colors = {1, 1, 1, 1, 1, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1, 1};
  json card = test::GltfWriter::primitive(pos, 4, w.add_indices({0, 1, 2, 0, 2, 3}, test::kUByte));
  card["attributes"]["COLOR_0"] =
      w.add_accessor(w.add_view(colors.data(), colors.size() * sizeof(float)), test::kFloat, 4, "VEC4");
  card["material"] = w.add_material({{"pbrMetallicRoughness", {{"metallicFactor", 0.0}}},
                                     {"alphaMode", "MASK"},
                                     {"alphaCutoff", 0.5},
                                     {"doubleSided", true}});
  w.add_node({{"mesh", w.add_mesh(json::array({card}))}});
  w.add_node({{"camera", w.add_camera({{"type", "orthographic"},
                                       {"orthographic", {{"xmag", 2.0}, {"ymag", 2.0}, {"znear", 0.1}, {"zfar", 100.0}}}})},
              {"translation", {0, 0, 5}}});
  const Scene scene = load_gltf_text(w.gltf_text(), "cut-out card", {});
  RenderSettings rs = settings(32, 32, 1);
  rs.background = glm::vec3(0.3f);
  std::vector<RenderResult> results;
  for (Backend* b : d.both()) {
    const RenderResult r = test::render_with(scene, *b, rs);
    std::size_t covered = 0;
    for (std::uint32_t y = 0; y < 32; ++y)
      for (std::uint32_t x = 0; x < 32; ++x) {
        const double px = -2 + 4 * (x + 0.5) / 32, py = 2 - 4 * (y + 0.5) / 32;
        const bool on_card = std::abs(px) < 1 && std::abs(py) < 0.5;
        const gpu::AovItem& a = r.aov[y * 32 + x];
        EXPECT_EQ(a.alpha, on_card && px < 0 ? 1.0f : 0.0f) << b->name() << " " << x << "," << y;
        covered += a.alpha == 1.0f;
      }
    EXPECT_EQ(covered, 8u * 8u) << "the card's opaque half: 8 columns by 8 rows";
    results.push_back(r);
  }
  expect_same_bits(results[0], results[1]);
}

// Samples [first, first + n) of the whole image on one device, straight from its film: the
// AOV means of those samples alone.
std::vector<gpu::AovItem> samples_of(const RenderJob& job, Backend& backend, std::uint32_t first, std::uint32_t n,
                                     std::vector<glm::vec4>* film = nullptr) {
  const PixelRect region{0, 0, job.settings.width, job.settings.height};
  const RenderGraph graph = graph_for(job, region.pixels(), region.pixels());
  HostFilm host;
  host.reset(region, true);
  FrameSetup setup;
  setup.graph = &graph;
  setup.fp = frame_params(job);
  setup.camera = job.camera;
  setup.host = &host;
  backend.begin_frame(setup);
  std::vector<PassTime> times;
  const PixelRect tiles[] = {region};
  backend.render_tiles(tiles, first, n, times);
  backend.resolve(tiles);
  std::vector<gpu::AovItem> mean(region.pixels());
  for (std::size_t i = 0; i < mean.size(); ++i) mean[i] = aov_mean(host.sums[i], &host.aov[i], n);
  if (film) *film = host.sums;
  return mean;
}

// A 2-spp AOV is the mean of the 1-spp AOVs of samples 0 and 1 (the same rays: the sample
// index picks each one's stratum of the 2-spp grid): normal, albedo and alpha over both
// samples, depth and z over the samples that hit; primid is sample 0's. In the mirror room
// (mirrors, escapes through the open front) and through the renderer's own path.
TEST(Aov, TwoSamplesAreTheMeanOfTheirOneSampleRenders) {
  Devices d;
  const Scene scene = load_scene_spec(std::string(RAIO_SOURCE_DIR) + "/scenes/mirror_room.gltf");
  const RenderSettings rs = settings(48, 40, 2);
  const RenderJob job = make_render_job(scene, rs);
  std::vector<RenderResult> per_backend;
  for (Backend* b : d.both()) {
    b->load_scene(job.prepared);
    const std::vector<gpu::AovItem> s0 = samples_of(job, *b, 0, 1), s1 = samples_of(job, *b, 1, 1);
    const RenderResult two = render_frame(job, *b);
    ASSERT_EQ(two.aov.size(), s0.size());
    std::size_t partial = 0, escaped = 0;
    for (std::size_t i = 0; i < s0.size(); ++i) {
      const gpu::AovItem &a = s0[i], &c = s1[i], &m = two.aov[i];
      EXPECT_EQ(m.alpha, 0.5f * (a.alpha + c.alpha)) << i;
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(m.normal[k], 0.5f * (a.normal[k] + c.normal[k]), 1e-6f) << i;
        EXPECT_NEAR(m.albedo[k], 0.5f * (a.albedo[k] + c.albedo[k]), 1e-6f) << i;
      }
      const float hits = a.alpha + c.alpha;
      if (hits == 0.0f) {
        EXPECT_TRUE(std::isinf(m.depth) && std::isinf(m.z)) << i;
        ++escaped;
      } else {
        auto part = [](float v, float alpha) { return alpha > 0.0f ? v : 0.0f; };
        const float depth = (part(a.depth, a.alpha) + part(c.depth, c.alpha)) / hits;
        const float z = (part(a.z, a.alpha) + part(c.z, c.alpha)) / hits;
        EXPECT_NEAR(m.depth, depth, 1e-5f * depth) << i;
        EXPECT_NEAR(m.z, z, 1e-5f * std::abs(z)) << i;
        partial += hits == 1.0f;
      }
      EXPECT_EQ(m.primid, a.primid) << i;
    }
    EXPECT_GT(partial, 0u) << "the scene's edges are crossed by some pixels' samples only";
    EXPECT_GT(escaped, 0u) << "some pixels see out of the open room";
    per_backend.push_back(two);
  }
  expect_same_bits(per_backend[0], per_backend[1]);
}

// A perfect mirror (no diffuse, no lobe) at 45 degrees sends the camera's rays along +X to a
// matte wall that covers y < 0; above it they escape to the background. OIDN's rules: the
// albedo is the wall's times the mirror's reflectance, the normal the wall's (facing the
// mirror ray, -X); escaped, the background colour and no normal. Depth and z stay the camera
// ray's: the distance to the mirror.
TEST(Aov, AlbedoAndNormalThroughAMirrorAreThoseOfWhatItShows) {
  Devices d;
  const glm::vec3 wall(0.7f, 0.2f, 0.1f), background(0.25f, 0.5f, 0.75f);
  for (float reflectance : {1.0f, 0.8f}) {
    Scene scene;
    scene.source = "mirror at 45 degrees";
    gpu::Material mirror = matte(glm::vec3(0.0f));
    mirror.mirror = glm::vec3(reflectance);
    scene.materials = {mirror, matte(wall)};
    // The plane x + z = -5, facing the camera and +X.
    add_quad(scene, {-2, -2, -3}, {2, -2, -7}, {2, 2, -7}, {-2, 2, -3}, 0);
    add_quad(scene, {5, -3, -12}, {5, -3, 2}, {5, 0, 2}, {5, 0, -12}, 1);
    scene.cameras = {ortho()};
    RenderSettings rs = settings(16, 16, 1);
    rs.background = background;
    std::vector<RenderResult> results;
    for (Backend* b : d.both()) {
      const RenderResult r = test::render_with(scene, *b, rs);
      for (std::uint32_t y = 0; y < 16; ++y)
        for (std::uint32_t x = 0; x < 16; ++x) {
          const gpu::AovItem& a = r.aov[y * 16 + x];
          const float wx = -1.0f + (float(x) + 0.5f) * (2.0f / 16.0f);
          const bool on_wall = y >= 8;  // image rows grow downwards: y < 0 in the world
          const glm::vec3 albedo = on_wall ? reflectance * wall : reflectance * background;
          const glm::vec3 normal = on_wall ? glm::vec3(-1, 0, 0) : glm::vec3(0.0f);
          for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(a.albedo[k], albedo[k], 1e-6f) << b->name() << " " << x << "," << y;
            EXPECT_NEAR(a.normal[k], normal[k], 1e-6f) << b->name() << " " << x << "," << y;
          }
          EXPECT_NEAR(a.depth, 5.0f + wx, 1e-5f) << x << "," << y;
          EXPECT_NEAR(a.z, 5.0f + wx, 1e-5f) << x << "," << y;
          EXPECT_EQ(a.alpha, 1.0f);
          EXPECT_LT(a.primid, 2u) << "the mirror's own triangles";
        }
      results.push_back(r);
    }
    expect_same_bits(results[0], results[1]);
  }
}

// A rough metal (glTF metallic 1: no diffuse, the base colour as its lobe's weight) is not
// black in the albedo: OIDN asks for its specular colour. A surface with a small mirror part
// keeps its own albedo and normal (the mirror does not outweigh its diffuse part).
TEST(Aov, MetalsAndMostlyDiffuseMirrorsKeepTheirOwnAlbedo) {
  Devices d;
  const glm::vec3 gold(0.9f, 0.6f, 0.3f);
  gpu::Material metal = matte(glm::vec3(0.0f));
  metal.specular = gold;
  metal.shininess = 30.0f;
  gpu::Material glossy = matte(glm::vec3(0.5f, 0.4f, 0.3f));
  glossy.mirror = glm::vec3(0.2f);
  for (const gpu::Material& m : {metal, glossy}) {
    Scene scene;
    scene.source = "one material";
    scene.materials = {m};
    add_quad(scene, {-3, -3, -5}, {3, -3, -5}, {3, 3, -5}, {-3, 3, -5}, 0);
    scene.cameras = {ortho()};
    const glm::vec3 want = glm::min(m.diffuse + m.specular, glm::vec3(1.0f));
    std::vector<RenderResult> results;
    for (Backend* b : d.both()) {
      const RenderResult r = test::render_with(scene, *b, settings(8, 8, 2));
      for (const gpu::AovItem& a : r.aov) {
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.albedo[k], want[k], 1e-6f) << b->name();
        EXPECT_NEAR(a.normal.z, 1.0f, 1e-6f);
        EXPECT_NEAR(a.depth, 5.0f, 1e-5f);
      }
      results.push_back(r);
    }
    expect_same_bits(results[0], results[1]);
  }
}

// Camera-space z is the hit distance times the cosine between the pixel's ray and the view
// axis, per pixel (1 spp: the ray through the pixel's centre), on a pinhole camera.
TEST(Aov, CameraZIsDepthTimesTheCosineToTheViewAxis) {
  Devices d;
  const Scene scene = load_scene_spec("paper:f9");
  const RenderSettings rs = settings(96, 64, 1);
  const RenderJob job = make_render_job(scene, rs);
  const gpu::Camera& cam = job.camera;
  ASSERT_EQ(cam.projection, gpu::RAIO_CAMERA_PERSPECTIVE);
  std::vector<RenderResult> results;
  for (Backend* b : d.both()) {
    b->load_scene(job.prepared);
    const RenderResult r = render_frame(job, *b);
    std::size_t hits = 0;
    double worst = 0.0, min_cos = 1.0;
    for (std::uint32_t y = 0; y < rs.height; ++y)
      for (std::uint32_t x = 0; x < rs.width; ++x) {
        const gpu::AovItem& a = r.aov[y * rs.width + x];
        if (a.alpha == 0.0f) {
          EXPECT_TRUE(std::isinf(a.z));
          continue;
        }
        ++hits;
        const glm::dvec3 on_plane = glm::dvec3(cam.p0) + glm::dvec3(cam.du) * (x + 0.5) + glm::dvec3(cam.dv) * (y + 0.5);
        const glm::dvec3 dir = glm::normalize(on_plane - glm::dvec3(cam.eye));
        const double cosine = glm::dot(dir, glm::normalize(glm::dvec3(cam.forward)));
        min_cos = std::min(min_cos, cosine);
        worst = std::max(worst, std::abs(double(a.z) - double(a.depth) * cosine) / double(a.depth));
      }
    EXPECT_GT(hits, rs.width * rs.height / 2);
    EXPECT_LT(min_cos, 0.97) << "the view is wide enough for z and depth to differ";
    EXPECT_LT(worst, 1e-6) << b->name() << ": |z - depth cos| / depth";
    results.push_back(r);
  }
  expect_same_bits(results[0], results[1]);
}

}  // namespace
}  // namespace raio
