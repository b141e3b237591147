// Vertex colours, emission, alpha cut-outs (camera and shadow rays), back-face culling,
// instancing, background and environment, tone mapping: against closed forms, on both
// backends (lavapipe).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <OpenImageIO/imageio.h>

#include "cpu/cpu_backend.h"
#include "engine/display_transform.h"
#include "engine/gltf_loader.h"
#include "engine/sky_setup.h"
#include "engine/texture_pool.h"
#include "engine/vulkan/vulkan_backend.h"
#include "shared/tonemap.h"
#include "support/cross_backend.h"
#include "support/gltf_writer.h"
#include "support/render_helpers.h"

using namespace raio;
using nlohmann::json;
using raio::test::GltfWriter;

namespace {
constexpr double kPi = 3.14159265358979;

json ortho_camera(GltfWriter& w, double half, glm::vec3 at = {0, 0, 5}) {
  return {{"camera", w.add_camera({{"type", "orthographic"},
                                    {"orthographic", {{"xmag", half}, {"ymag", half}, {"znear", 0.1}, {"zfar", 100.0}}}})},
          {"translation", {at.x, at.y, at.z}}};
}

// Both backends, the same settings; fn checks each result.
template <class Fn>
void on_both(const Scene& scene, const RenderSettings& s, Fn fn) {
  auto cpu = cpu::make_cpu_backend(0);
  auto vkb = vk::make_vulkan_backend(vk::vulkan_options("", true));
  for (Backend* b : {static_cast<Backend*>(cpu.get()), static_cast<Backend*>(vkb.get())}) {
    SCOPED_TRACE(b->name());
    fn(test::render_with(scene, *b, s), b->name());
  }
}

RenderSettings square(std::uint32_t n) {
  RenderSettings s;
  s.width = s.height = n;
  s.aov = true;
  return s;
}

}  // namespace

TEST(MaterialInputs, VertexColoursMultiplyBaseColour) {
  // One triangle, COLOR_0 red/green/blue, float VEC3 and normalized UNSIGNED_BYTE VEC4; the
  // diffuse albedo at a pixel is its barycentrics (base colour 1, not metallic).
  for (bool bytes : {false, true}) {
    SCOPED_TRACE(bytes ? "unorm8 vec4" : "float vec3");
    GltfWriter w;
    const int pos = w.add_vec3({{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}});
    json prim = GltfWriter::primitive(pos);
    if (bytes) {
      const std::vector<std::uint8_t> c = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255};
      prim["attributes"]["COLOR_0"] = w.add_accessor(w.add_view(c.data(), c.size()), raio::test::kUByte, 3, "VEC4");
      w.doc()["accessors"].back()["normalized"] = true;
    } else {
      prim["attributes"]["COLOR_0"] = w.add_vec3({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
    }
    prim["material"] = w.add_material({{"pbrMetallicRoughness", {{"metallicFactor", 0.0}}}});
    w.add_node({{"mesh", w.add_mesh(json::array({prim}))}});
    w.add_node(ortho_camera(w, 1.0));
    const Scene scene = load_gltf_text(w.gltf_text(), "colours", {});
    ASSERT_EQ(scene.colors.size(), 1u);
    on_both(scene, square(32), [&](const RenderResult& r, const std::string&) {
      double worst = 0.0;
      int hits = 0;
      for (std::uint32_t y = 0; y < 32; ++y)
        for (std::uint32_t x = 0; x < 32; ++x) {
          const gpu::AovItem& a = r.aov[y * 32 + x];
          if (a.primid == gpu::RAIO_NO_HIT) continue;
          ++hits;
          const double px = -1 + (x + 0.5) / 16.0, py = 1 - (y + 0.5) / 16.0;
          const glm::dvec3 bary((-px - py) / 2.0, (px + 1) / 2.0, (py + 1) / 2.0);  // weights of v0, v1, v2
          // The AOV's albedo is the whole reflectance: diffuse plus the dielectric lobe's 4 %.
          for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(double(a.albedo[c]) - std::min(bary[c] + 0.04, 1.0)));
        }
      EXPECT_GT(hits, 400);
      EXPECT_LE(worst, 2e-6);
    });
  }
}

TEST(MaterialInputs, EmissiveQuadHasItsExactRadiance) {
  // emissiveFactor x KHR_materials_emissive_strength, black and without specular: the camera
  // sees exactly the emission, the light adds nothing.
  GltfWriter w;
  const int pos = w.add_vec3({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}});
  json prim = GltfWriter::primitive(pos, 4, w.add_indices({0, 1, 2, 0, 2, 3}, raio::test::kUByte));
  prim["material"] = w.add_material({{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 0.0}}},
                                     {"emissiveFactor", {0.25, 0.5, 1.0}},
                                     {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}}}},
                                     {"extras", {{"raio", {{"specular", {0, 0, 0}}}}}}});
  w.doc()["extensionsUsed"] = {"KHR_materials_emissive_strength"};
  w.add_node({{"mesh", w.add_mesh(json::array({prim}))}});
  w.add_node(ortho_camera(w, 2.0));
  const Scene scene = load_gltf_text(w.gltf_text(), "emissive", {});
  on_both(scene, square(16), [&](const RenderResult& r, const std::string&) {
    for (std::uint32_t y = 0; y < 16; ++y)
      for (std::uint32_t x = 0; x < 16; ++x) {
        const glm::vec3 px = r.image[y * 16 + x];
        const bool inside = x >= 4 && x < 12 && y >= 4 && y < 12;
        const glm::vec3 want = inside ? glm::vec3(1.0f, 2.0f, 4.0f) : glm::vec3(0.0f);
        ASSERT_EQ(px, want) << "pixel " << x << ", " << y;
      }
  });
}

namespace {

// A cut-out card between a point light and a ground plane, seen from above by an orthographic
// camera: the card's texture is opaque (alpha 255) in its left half and clear (0) in its right
// half, alphaMode MASK at 0.5. The card is narrower than the view, so camera rays see the
// ground through its clear half.
struct CutOut {
  Scene scene;
  float light_intensity = 40.0f;
  float light_height = 4.0f;
  float card_height = 1.0f;
};

CutOut cut_out_scene(const std::filesystem::path& dir, const std::string& mode) {
  const int tw = 8, th = 2;
  std::vector<std::uint8_t> px(tw * th * 4, 200);
  for (int y = 0; y < th; ++y)
    for (int x = 0; x < tw; ++x) px[(y * tw + x) * 4 + 3] = x < tw / 2 ? 255 : 0;
  {
    auto out = OIIO::ImageOutput::create((dir / "card.png").string());
    OIIO::ImageSpec spec(tw, th, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    out->open((dir / "card.png").string(), spec);
    out->write_image(OIIO::TypeDesc::UINT8, px.data());
    out->close();
  }
  CutOut c;
  GltfWriter w;
  // Ground: z = 0, [-4, 4]^2, diffuse 0.5. Card: z = 1, x in [-1, 1], y in [-0.5, 0.5].
  const int gpos = w.add_vec3({{-4, -4, 0}, {4, -4, 0}, {4, 4, 0}, {-4, 4, 0}});
  json ground = GltfWriter::primitive(gpos, 4, w.add_indices({0, 1, 2, 0, 2, 3}, raio::test::kUByte));
  ground["material"] = w.add_material(
      {{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1}}, {"metallicFactor", 0.0}}},
       {"extras", {{"raio", {{"specular", {0, 0, 0}}}}}}});
  const int cpos = w.add_vec3({{-1, -0.5f, c.card_height}, {1, -0.5f, c.card_height}, {1, 0.5f, c.card_height},
                               {-1, 0.5f, c.card_height}});
  const std::vector<glm::vec2> uv = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  json card = GltfWriter::primitive(cpos, 4, w.add_indices({0, 1, 2, 0, 2, 3}, raio::test::kUByte));
  card["attributes"]["TEXCOORD_0"] = w.add_accessor(w.add_view(uv.data(), uv.size() * 8), raio::test::kFloat, 4, "VEC2");
  w.doc()["images"] = {{{"uri", "card.png"}}};
  w.doc()["samplers"] = {{{"magFilter", 9728}, {"minFilter", 9728}}};
  w.doc()["textures"] = {{{"source", 0}, {"sampler", 0}}};
  card["material"] = w.add_material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0}}},
                                     {"alphaMode", mode},
                                     {"alphaCutoff", 0.5},
                                     {"doubleSided", true}});
  w.add_node({{"mesh", w.add_mesh(json::array({ground, card}))}});
  w.add_node(ortho_camera(w, 2.0));
  w.add_node({{"extensions", {{"KHR_lights_punctual", {{"light", w.add_light({{"type", "point"}, {"intensity", c.light_intensity}})}}}}},
              {"translation", {0, 0, c.light_height}}});
  w.write_gltf(dir / "cut.gltf");
  c.scene = load_gltf_file(dir / "cut.gltf");
  return c;
}

}  // namespace

TEST(MaterialInputs, MaskCutOutLetsCameraAndShadowRaysThrough) {
  for (const std::string mode : {"MASK", "BLEND"}) {  // BLEND is documented as MASK at 0.5
    SCOPED_TRACE(mode);
    const auto dir = test::temp_dir("cutout");
    const CutOut c = cut_out_scene(dir, mode);
    const std::uint32_t n = 64;
    on_both(c.scene, square(n), [&](const RenderResult& r, const std::string&) {
      int opaque_card = 0, seen_through = 0, shadowed = 0, lit = 0;
      for (std::uint32_t y = 0; y < n; ++y)
        for (std::uint32_t x = 0; x < n; ++x) {
          const double px = -2 + 4 * (x + 0.5) / n, py = 2 - 4 * (y + 0.5) / n;
          const gpu::AovItem& a = r.aov[y * n + x];
          const glm::vec3 v = r.image[y * n + x];
          // Ground point (px, py, 0) under a point light at (0, 0, 4): Lambert, 0.5 / pi * I cos / d^2.
          const double d2 = px * px + py * py + 16.0, cosv = 4.0 / std::sqrt(d2);
          const double ground = 0.5 / kPi * 40.0 * cosv / d2;
          const bool on_card = std::abs(px) < 0.999 && std::abs(py) < 0.499;
          if (on_card && px < -0.01) {  // the card's opaque half: the card itself, depth 4
            EXPECT_NEAR(a.depth, 4.0f, 1e-4);
            ++opaque_card;
          } else if (on_card && px > 0.01) {  // clear half: the ground, lit through the card
            EXPECT_NEAR(a.depth, 5.0f, 1e-4);
            EXPECT_NEAR(v.x, ground, 1e-5 * ground + 1e-7);
            ++seen_through;
          } else if (a.depth > 4.5f) {
            // The ground point's shadow ray towards (0, 0, 4) crosses z = 1 at 3/4 of (px, py).
            const double sx = 0.75 * px, sy = 0.75 * py;
            const bool through_card = std::abs(sx) < 1 && std::abs(sy) < 0.5;
            if (through_card && sx < -0.02) {
              EXPECT_EQ(v.x, 0.0f);
              ++shadowed;
            } else if (!through_card || sx > 0.02) {
              EXPECT_NEAR(v.x, ground, 1e-5 * ground + 1e-7);
              ++lit;
            }
          }
        }
      EXPECT_GT(opaque_card, 100);
      EXPECT_GT(seen_through, 100);
      EXPECT_GT(shadowed, 50);
      EXPECT_GT(lit, 1000);
    });
  }
}

TEST(MaterialInputs, SingleSidedOpenSurfaceIsInvisibleFromBehind) {
  // A quad facing away from the camera: single-sided it is culled (the ground behind shows);
  // double-sided it is seen. Its back still casts a shadow either way.
  for (bool double_sided : {false, true}) {
    GltfWriter w;
    const int gpos = w.add_vec3({{-4, -4, 0}, {4, -4, 0}, {4, 4, 0}, {-4, 4, 0}});
    json ground = GltfWriter::primitive(gpos, 4, w.add_indices({0, 1, 2, 0, 2, 3}, raio::test::kUByte));
    ground["material"] = w.add_material({{"pbrMetallicRoughness", {{"metallicFactor", 0.0}}}, {"doubleSided", true}});
    // Wound clockwise seen from +z: its front faces -z.
    const int qpos = w.add_vec3({{-1, -1, 1}, {1, 1, 1}, {1, -1, 1}, {-1, 1, 1}});
    json quad = GltfWriter::primitive(qpos, 4, w.add_indices({0, 1, 2, 0, 3, 1}, raio::test::kUByte));
    quad["material"] = w.add_material({{"pbrMetallicRoughness", {{"metallicFactor", 0.0}}}, {"doubleSided", double_sided}});
    w.add_node({{"mesh", w.add_mesh(json::array({ground, quad}))}});
    w.add_node(ortho_camera(w, 2.0));
    const Scene scene = load_gltf_text(w.gltf_text(), "culling", {});
    on_both(scene, square(16), [&](const RenderResult& r, const std::string&) {
      const gpu::AovItem& centre = r.aov[8 * 16 + 8];
      EXPECT_NEAR(centre.depth, double_sided ? 4.0f : 5.0f, 1e-4);
    });
  }
}

TEST(MaterialInputs, InstancesAreCountedByPrimid) {
  // EXT_mesh_gpu_instancing: 125 instances of a 2-triangle quad in a 25 x 5 grid facing the
  // camera; every instance's triangles get their own primids.
  GltfWriter w;
  const int pos = w.add_vec3({{-0.3f, -0.3f, 0}, {0.3f, -0.3f, 0}, {0.3f, 0.3f, 0}, {-0.3f, 0.3f, 0}});
  json prim = GltfWriter::primitive(pos, 4, w.add_indices({0, 1, 2, 0, 2, 3}, raio::test::kUByte));
  std::vector<glm::vec3> t;
  for (int i = 0; i < 125; ++i) t.push_back({float(i % 25) - 12.0f, float(i / 25) - 2.0f, 0.0f});
  const int ta = w.add_vec3(t);
  w.doc()["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
  w.add_node({{"mesh", w.add_mesh(json::array({prim}))},
              {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", ta}}}}}}}});
  w.add_node({{"camera", w.add_camera({{"type", "orthographic"},
                                       {"orthographic", {{"xmag", 12.5}, {"ymag", 2.5}, {"znear", 0.1}, {"zfar", 100.0}}}})},
              {"translation", {0, 0, 5}}});
  const Scene scene = load_gltf_text(w.gltf_text(), "instances", {});
  EXPECT_EQ(scene.triangles.size(), 250u);
  RenderSettings s;
  s.width = 500;
  s.height = 100;
  s.aov = true;
  on_both(scene, s, [&](const RenderResult& r, const std::string&) {
    std::set<std::uint32_t> prims, instances;
    for (const auto& a : r.aov)
      if (a.primid != gpu::RAIO_NO_HIT) {
        prims.insert(a.primid);
        instances.insert(a.primid / 2);
      }
    EXPECT_EQ(prims.size(), 250u);
    EXPECT_EQ(instances.size(), 125u);
  });
}

TEST(MaterialInputs, BackgroundAndEnvironmentAreSeenByMissingRays) {
  GltfWriter w;
  const int pos = w.add_vec3({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}});
  w.add_node({{"mesh", w.add_mesh(json::array({GltfWriter::primitive(pos)}))}});
  w.add_node(ortho_camera(w, 2.0));
  const Scene scene = load_gltf_text(w.gltf_text(), "sky", {});
  RenderSettings s = square(16);
  s.background = {0.1f, 0.2f, 0.3f};
  on_both(scene, s, [&](const RenderResult& r, const std::string&) {
    EXPECT_EQ(r.image[0], glm::vec3(0.1f, 0.2f, 0.3f));  // a corner misses the triangle
  });
  // An environment that is a function of the direction's row only, constant per row: an
  // orthographic camera looking down -z sees the horizon row (v = 0.5) everywhere it misses;
  // rotated about +y, still the horizon (the rotation turns azimuth only).
  const auto dir = test::temp_dir("env");
  const int ew = 64, eh = 32;
  std::vector<float> px(std::size_t(ew) * eh * 3);
  for (int y = 0; y < eh; ++y)
    for (int x = 0; x < ew; ++x)
      for (int c = 0; c < 3; ++c) px[(std::size_t(y) * ew + x) * 3 + c] = float(y + 1) * (c + 1) * 0.01f;
  {
    auto out = OIIO::ImageOutput::create((dir / "env.exr").string());
    OIIO::ImageSpec spec(ew, eh, 3, OIIO::TypeDesc::FLOAT);
    out->open((dir / "env.exr").string(), spec);
    out->write_image(OIIO::TypeDesc::FLOAT, px.data());
    out->close();
  }
  s.environment = (dir / "env.exr").string();
  s.environment_scale = 2.0f;
  s.environment_rotation = 37.0f;
  s.ambient_from_environment = true;
  // The horizon lies between rows 15 and 16 (v = 0.5): bilinear gives their mean, 16.5 * 0.01.
  const glm::vec3 horizon = glm::vec3(0.165f, 0.33f, 0.495f) * 2.0f;
  on_both(scene, s, [&](const RenderResult& r, const std::string&) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.image[0][c], horizon[c], 1e-5);
  });
  // --ambient env: the mean over the sphere, rows weighted by solid angle (closed form here).
  PreparedScene p;
  const glm::vec3 mean = setup_sky(p, s);
  double num = 0.0, den = 0.0;
  for (int y = 0; y < eh; ++y) {
    const double wy = std::cos(kPi * y / eh) - std::cos(kPi * (y + 1) / eh);
    num += wy * (y + 1) * 0.01;
    den += wy;
  }
  EXPECT_NEAR(mean.x, 2.0 * num / den, 1e-5);
  EXPECT_NEAR(mean.z, 6.0 * num / den, 1e-5);
}

TEST(MaterialInputs, ToneMappingCurves) {
  // clamp is the identity on [0, 1]; PBR Neutral leaves colours below its knee (0.76) minus
  // the 0.04 toe offset untouched and maps any radiance into [0, 1]; AgX is monotone.
  EXPECT_EQ(gpu::tonemap(glm::vec3(0.3f, 0.5f, 0.9f), gpu::RAIO_TONEMAP_CLAMP), glm::vec3(0.3f, 0.5f, 0.9f));
  const glm::vec3 mid = gpu::tonemap(glm::vec3(0.3f, 0.5f, 0.6f), gpu::RAIO_TONEMAP_PBR_NEUTRAL);
  EXPECT_NEAR(mid.x, 0.26f, 1e-6);
  EXPECT_NEAR(mid.z, 0.56f, 1e-6);
  for (float v : {1.0f, 10.0f, 1000.0f}) {
    const glm::vec3 n = gpu::tonemap(glm::vec3(v), gpu::RAIO_TONEMAP_PBR_NEUTRAL);
    EXPECT_GT(n.x, 0.7f);
    EXPECT_LE(n.x, 1.0f);
  }
  float prev = -1.0f;
  for (float v = 0.001f; v < 100.0f; v *= 1.5f) {
    const float a = gpu::tonemap(glm::vec3(v), gpu::RAIO_TONEMAP_AGX).x;
    EXPECT_GE(a, prev);
    EXPECT_LE(a, 1.0f);
    prev = a;
  }
  // Exposure: +1 EV doubles radiance before the curve.
  std::vector<glm::vec3> img = {glm::vec3(0.2f)};
  apply_display_transform(img, {1.0f, gpu::RAIO_TONEMAP_CLAMP});
  EXPECT_FLOAT_EQ(img[0].x, 0.4f);
}
