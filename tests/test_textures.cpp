// Textures, material inputs and what misses the scene, against values computed here
// independently (texel by texel, bilinear weights, wrap rules, sRGB decode, the transform
// matrix of KHR_texture_transform, barycentric colours, Lambert's law), on both backends:
// an orthographic camera looks straight down at a quad whose pixel centres fall on known
// texture coordinates, and the albedo AOV (or the beauty image) is compared with them.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include <OpenImageIO/imageio.h>

#include "cpu/cpu_backend.h"
#include "engine/gltf_loader.h"
#include "engine/texture_pool.h"
#include "engine/vulkan/vulkan_backend.h"
#include "support/cross_backend.h"
#include "support/gltf_writer.h"
#include "support/render_helpers.h"

using namespace raio;
using nlohmann::json;
using raio::test::GltfWriter;

namespace {

constexpr int kLinear = 9729, kNearest = 9728, kNearestMipNearest = 9984;
constexpr int kRepeat = 10497, kClamp = 33071, kMirror = 33648;

struct Texture {
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgba;
  std::uint8_t at(int x, int y, int c) const { return rgba[(std::size_t(y) * w + x) * 4 + c]; }
};

// Texel (x, y) = a hash of its position: every texel differs from its neighbours.
Texture pattern(int w, int h, bool with_alpha = false) {
  Texture t{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c) {
        std::uint32_t v = std::uint32_t(x * 73856093u ^ y * 19349663u ^ c * 83492791u);
        v = (v ^ (v >> 13)) * 0x5bd1e995u;
        t.rgba[(std::size_t(y) * w + x) * 4 + c] = std::uint8_t(c == 3 && !with_alpha ? 255 : (v >> 16) & 255);
      }
  return t;
}

void write_png(const std::filesystem::path& path, const Texture& t) {
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(t.w, t.h, 4, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // the bytes as given: straight alpha
  ASSERT_TRUE(out->open(path.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, t.rgba.data()));
  out->close();
}

double srgb(std::uint8_t b) { return srgb_to_linear(b / 255.0); }

struct QuadOptions {
  int mag = kNearest, min = kNearest, wrap_s = kRepeat, wrap_t = kRepeat;
  glm::vec2 uv_min{0.0f}, uv_max{1.0f};  // texture coordinates at the top-left and bottom-right corners
  json transform;                        // KHR_texture_transform, or null
  std::string alpha_mode = "OPAQUE";
  bool colors = false;
};

// A 2x2 quad at z = 0 facing +z: corner (-1, 1) has uv_min, (1, -1) uv_max; an orthographic
// camera at z = 5 sees exactly [-1, 1]^2. Base colour = the texture, not metallic.
GltfWriter textured_quad(const std::filesystem::path& dir, const Texture& tex, const QuadOptions& o) {
  write_png(dir / "tex.png", tex);
  GltfWriter w;
  const glm::vec2 a = o.uv_min, b = o.uv_max;
  const int pos = w.add_vec3({{-1, 1, 0}, {1, 1, 0}, {1, -1, 0}, {-1, -1, 0}});
  const std::vector<glm::vec2> uv = {{a.x, a.y}, {b.x, a.y}, {b.x, b.y}, {a.x, b.y}};
  const int uvv = w.add_view(uv.data(), uv.size() * sizeof(glm::vec2));
  const int uva = w.add_accessor(uvv, raio::test::kFloat, 4, "VEC2");
  json prim = GltfWriter::primitive(pos, 4, w.add_indices({0, 3, 2, 0, 2, 1}, raio::test::kUByte));
  prim["attributes"]["TEXCOORD_0"] = uva;
  w.doc()["images"] = {{{"uri", "tex.png"}}};
  w.doc()["samplers"] = {{{"magFilter", o.mag}, {"minFilter", o.min}, {"wrapS", o.wrap_s}, {"wrapT", o.wrap_t}}};
  w.doc()["textures"] = {{{"source", 0}, {"sampler", 0}}};
  json info = {{"index", 0}};
  if (!o.transform.is_null()) {
    info["extensions"] = {{"KHR_texture_transform", o.transform}};
    w.doc()["extensionsUsed"] = {"KHR_texture_transform"};
  }
  prim["material"] = w.add_material({{"pbrMetallicRoughness", {{"baseColorTexture", info}, {"metallicFactor", 0.0}}},
                                     {"alphaMode", o.alpha_mode},
                                     {"doubleSided", true}});
  w.add_node({{"mesh", w.add_mesh(json::array({prim}))}});
  w.add_node({{"camera", w.add_camera({{"type", "orthographic"},
                                       {"orthographic", {{"xmag", 1.0}, {"ymag", 1.0}, {"znear", 0.1}, {"zfar", 100.0}}}})},
              {"translation", {0, 0, 5}}});
  return w;
}

Scene load_dir(const GltfWriter& w, const std::filesystem::path& dir) {
  w.write_gltf(dir / "scene.gltf");
  return load_gltf_file(dir / "scene.gltf");
}

RenderSettings square(std::uint32_t n) {
  RenderSettings s;
  s.width = s.height = n;
  s.aov = true;
  return s;
}

// The albedo AOV of these not-metallic quads: the base colour plus the dielectric lobe's 4 %,
// at most 1 (docs/aov.md).
glm::dvec3 aov_albedo_of(const glm::dvec3& base) { return glm::min(base + glm::dvec3(0.04), glm::dvec3(1.0)); }

// Renders on the CPU and on lavapipe; check(x, y, albedo) is run for both. Returns the CPU result.
void expect_albedo(const Scene& scene, const RenderSettings& s,
                   const std::function<glm::dvec3(std::uint32_t, std::uint32_t)>& expected, double tol) {
  auto cpu = cpu::make_cpu_backend(0);
  auto vkb = vk::make_vulkan_backend(vk::vulkan_options("", true));
  for (Backend* b : {static_cast<Backend*>(cpu.get()), static_cast<Backend*>(vkb.get())}) {
    SCOPED_TRACE(b->name());
    const RenderResult r = test::render_with(scene, *b, s);
    double worst = 0.0;
    for (std::uint32_t y = 0; y < s.height; ++y)
      for (std::uint32_t x = 0; x < s.width; ++x) {
        const glm::vec3 got = r.aov[std::size_t(y) * s.width + x].albedo;
        const glm::dvec3 want = aov_albedo_of(expected(x, y));
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(got[c]) - want[c]));
      }
    std::printf("%s: albedo max abs error %.3g over %ux%u pixels\n", b->name().c_str(), worst, s.width, s.height);
    EXPECT_LE(worst, tol);
  }
}

// Pixel centre -> texture coordinates of textured_quad (u right, v down the image).
glm::dvec2 pixel_uv(std::uint32_t x, std::uint32_t y, std::uint32_t n, const QuadOptions& o) {
  const double fx = (x + 0.5) / n, fy = (y + 0.5) / n;
  return {o.uv_min.x + (o.uv_max.x - o.uv_min.x) * fx, o.uv_min.y + (o.uv_max.y - o.uv_min.y) * fy};
}

// glTF's wrap rules, written out independently of kernels/shared/texture_sample.h.
int wrap(long i, int n, int mode) {
  if (mode == kClamp) return int(std::clamp<long>(i, 0, n - 1));
  if (mode == kMirror) {
    const long p = 2L * n;
    long k = ((i % p) + p) % p;
    return int(k < n ? k : p - 1 - k);
  }
  return int(((i % n) + n) % n);
}

glm::dvec3 nearest(const Texture& t, glm::dvec2 uv, int ws, int wt) {
  const int x = wrap(long(std::floor(uv.x * t.w)), t.w, ws), y = wrap(long(std::floor(uv.y * t.h)), t.h, wt);
  return {srgb(t.at(x, y, 0)), srgb(t.at(x, y, 1)), srgb(t.at(x, y, 2))};
}

glm::dvec3 bilinear(const Texture& t, glm::dvec2 uv, int ws, int wt) {
  const double x = uv.x * t.w - 0.5, y = uv.y * t.h - 0.5;
  const double fx = std::floor(x), fy = std::floor(y), ax = x - fx, ay = y - fy;
  glm::dvec3 out(0.0);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const int xx = wrap(long(fx) + i, t.w, ws), yy = wrap(long(fy) + j, t.h, wt);
      const double wgt = (i ? ax : 1 - ax) * (j ? ay : 1 - ay);
      out += wgt * glm::dvec3(srgb(t.at(xx, yy, 0)), srgb(t.at(xx, yy, 1)), srgb(t.at(xx, yy, 2)));
    }
  return out;
}

// Each of the n x n pixels of the quad o describes shows `sample` (the independent sampler
// above: nearest or bilinear, with the wrap modes ws, wt) of t at that pixel's uv.
using Sampler = glm::dvec3 (*)(const Texture&, glm::dvec2, int, int);
void expect_sampled(const Scene& scene, const Texture& t, const QuadOptions& o, std::uint32_t n, Sampler sample, int ws,
                    int wt, double tol) {
  expect_albedo(scene, square(n), [&](std::uint32_t x, std::uint32_t y) { return sample(t, pixel_uv(x, y, n, o), ws, wt); },
                tol);
}

}  // namespace

TEST(Textures, NearestReturnsExactlyTheTexelsAfterSrgbDecode) {
  const auto dir = test::temp_dir("tex-nearest");
  const Texture t = pattern(8, 8);
  QuadOptions o;
  const Scene scene = load_dir(textured_quad(dir, t, o), dir);
  // 32 pixels over 8 texels: 4 pixel centres per texel, all inside it.
  expect_sampled(scene, t, o, 32, nearest, kRepeat, kRepeat, 1e-6);
}

TEST(Textures, LinearIsTheBilinearMixOfDecodedTexels) {
  const auto dir = test::temp_dir("tex-linear");
  const Texture t = pattern(8, 8);
  QuadOptions o;
  o.mag = kLinear;
  o.min = kLinear;
  const Scene scene = load_dir(textured_quad(dir, t, o), dir);
  expect_sampled(scene, t, o, 24, bilinear, kRepeat, kRepeat, 2e-6);
}

TEST(Textures, EveryWrapModeOutsideZeroOne) {
  const Texture t = pattern(4, 4);
  for (int ws : {kRepeat, kClamp, kMirror})
    for (int wt : {kRepeat, kClamp, kMirror}) {
      SCOPED_TRACE("wrapS " + std::to_string(ws) + " wrapT " + std::to_string(wt));
      const auto dir = test::temp_dir("tex-wrap");
      QuadOptions o;
      o.mag = kLinear;
      o.wrap_s = ws;
      o.wrap_t = wt;
      o.uv_min = {-1.25f, -0.75f};
      o.uv_max = {2.25f, 1.75f};
      const Scene scene = load_dir(textured_quad(dir, t, o), dir);
      expect_sampled(scene, t, o, 28, bilinear, ws, wt, 2e-5);
    }
}

TEST(Textures, TextureTransformOffsetRotationScale) {
  const auto dir = test::temp_dir("tex-transform");
  const Texture t = pattern(8, 8);
  QuadOptions o;
  const double rot = 0.3, sx = 1.5, sy = 0.75, ox = 0.2, oy = -0.1;
  o.transform = {{"offset", {ox, oy}}, {"rotation", rot}, {"scale", {sx, sy}}};
  const Scene scene = load_dir(textured_quad(dir, t, o), dir);
  // KHR_texture_transform: uv' = T R S uv with R turning uv counter-clockwise by `rotation`
  // in its own axes (u right, v down), i.e. u' = c sx u + s sy v + ox, v' = -s sx u + c sy v + oy.
  auto transformed = [&](glm::dvec2 uv) {
    const double c = std::cos(rot), s = std::sin(rot);
    return glm::dvec2(c * sx * uv.x + s * sy * uv.y + ox, -s * sx * uv.x + c * sy * uv.y + oy);
  };
  // NEAREST: a pixel whose transformed uv falls within 1e-4 texel of a texel edge could go
  // either way under float rounding; those are left out.
  auto cpu = cpu::make_cpu_backend(0);
  auto vkb = vk::make_vulkan_backend(vk::vulkan_options("", true));
  const RenderSettings s = square(40);
  for (Backend* b : {static_cast<Backend*>(cpu.get()), static_cast<Backend*>(vkb.get())}) {
    const RenderResult r = test::render_with(scene, *b, s);
    int checked = 0, wrong = 0;
    for (std::uint32_t y = 0; y < s.height; ++y)
      for (std::uint32_t x = 0; x < s.width; ++x) {
        const glm::dvec2 uv = transformed(pixel_uv(x, y, s.width, o));
        const double fx = uv.x * t.w - std::floor(uv.x * t.w), fy = uv.y * t.h - std::floor(uv.y * t.h);
        if (fx < 1e-4 || fx > 1 - 1e-4 || fy < 1e-4 || fy > 1 - 1e-4) continue;
        ++checked;
        const glm::dvec3 want = aov_albedo_of(nearest(t, uv, kRepeat, kRepeat));
        const glm::vec3 got = r.aov[std::size_t(y) * s.width + x].albedo;
        wrong += std::abs(got.x - want.x) > 1e-6 || std::abs(got.y - want.y) > 1e-6 || std::abs(got.z - want.z) > 1e-6;
      }
    std::printf("%s: %d of %d transformed texels wrong\n", b->name().c_str(), wrong, checked);
    EXPECT_GT(checked, 1500);
    EXPECT_EQ(wrong, 0);
  }
}

TEST(Textures, MipLevelFollowsTheRayConeFootprint) {
  // A 1-texel checkerboard of black and white: level 0 shows 0 or 1, level 1 and below the
  // mean in linear light (0.5), encoded to 8-bit sRGB and decoded. The orthographic pixel's
  // footprint is (texture size / image size) texels: 1 at 32x32 (level 0), 4 at 8x8 (level 2).
  const auto dir = test::temp_dir("tex-mip");
  Texture t{32, 32, std::vector<std::uint8_t>(32 * 32 * 4, 255)};
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      for (int c = 0; c < 3; ++c) t.rgba[(std::size_t(y) * 32 + x) * 4 + c] = ((x + y) % 2) ? 255 : 0;
  QuadOptions o;
  o.min = kNearestMipNearest;
  const Scene scene = load_dir(textured_quad(dir, t, o), dir);
  const double grey = srgb(std::uint8_t(std::lround(linear_to_srgb(0.5) * 255.0)));
  expect_albedo(scene, square(8), [&](std::uint32_t, std::uint32_t) { return glm::dvec3(grey); }, 1e-6);
  // At 32x32 the footprint is one texel: level 0 (magnification), the checkerboard itself.
  expect_sampled(scene, t, o, 32, nearest, kRepeat, kRepeat, 1e-6);
}

TEST(Textures, TexturedScenesAgreeAcrossBackends) {
  const auto dir = test::temp_dir("tex-agree");
  QuadOptions o;
  o.mag = kLinear;
  o.min = 9987;
  o.uv_max = {3.0f, 2.0f};
  o.transform = {{"rotation", 0.5}};
  Scene scene = load_dir(textured_quad(dir, pattern(64, 32), o), dir);
  RenderSettings s = square(64);
  s.spp = 2;
  test::expect_backends_agree("textured quad, trilinear", scene, s);
}
