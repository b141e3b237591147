// The 16-lane (AVX-512) and 8-lane (AVX2) shade stages (cpu/cpu_shade_lanes.h: shading.h's
// formulas on SIMD lane types) against the one-item stage bodies, bit for bit: film additions, every shadow slot, the AOV and
// the mirror rays, on scenes that reach every branch of the formulas (one and two point lights,
// a spot light with a range window, a directional light, specular lobes, vertex normals,
// mirrors at depth > 0 with throughput, ambient light, misses mixed with hits in every lane
// position, batches that are not a multiple of 16).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "cpu/cpu_intersect.h"
#include "cpu/cpu_shade.h"
#include "engine/camera_setup.h"
#include "engine/prepared_scene.h"
#include "kernels/shared/stages.h"
#include "scenes/scene_source.h"

namespace raio {
namespace {

struct Frame {
  PreparedScene prep;
  gpu::SceneView view;
  gpu::FrameParams fp{};
  gpu::Camera cam{};
  std::vector<gpu::RayItem> rays;
  std::vector<gpu::HitItem> hits;
};

Frame make_frame(const Scene& scene, std::uint32_t side, glm::vec3 ambient) {
  Frame f;
  f.prep = prepare_scene(scene, Accel::bvh);
  CameraDesc desc = scene.cameras.empty() ? auto_frame(scene.bounds) : scene.cameras.front();
  f.cam = make_camera(desc, side, side);
  const gpu::Camera& cam = f.cam;
  if (f.prep.lights.empty()) f.prep.lights.push_back(default_light(scene.bounds, cam));
  f.view = gpu::SceneView{f.prep.triangles.data(), f.prep.nodes.data(),
                          f.prep.normals.empty() ? nullptr : f.prep.normals.data(), f.prep.materials.data(),
                          f.prep.lights.data()};
  gpu::FrameParams& fp = f.fp;
  fp.width = fp.height = side;
  fp.spp = 1;
  fp.tile_pixels = side * side;
  fp.light_count = std::uint32_t(f.prep.lights.size());
  fp.triangle_count = std::uint32_t(f.prep.triangles.size());
  fp.node_count = std::uint32_t(f.prep.nodes.size());
  fp.flags = gpu::RAIO_FLAG_USE_BVH | gpu::RAIO_FLAG_WRITE_AOV |
             (f.prep.normals.empty() ? 0u : gpu::RAIO_FLAG_HAS_NORMALS);
  fp.max_depth = 4;
  fp.ambient = ambient;
  for (std::uint32_t i = 0; i < fp.tile_pixels; ++i) f.rays.push_back(gpu::raygen_item(fp, cam, i));
  f.hits.resize(f.rays.size());
  cpu::intersect_batch(f.view, fp, f.rays.data(), f.hits.data(), f.hits.size());
  return f;
}

struct Out {
  std::vector<glm::vec4> film;
  std::vector<gpu::AovItem> aov;
  std::vector<gpu::ShadowItem> shadows;
  std::vector<gpu::RayItem> next;
  std::size_t next_count = 0;
};

// Shades f.rays[lo, lo + n) with the given form into buffers pre-filled with the same noise
// (so a slot or pixel that one form writes and the other does not shows up).
Out shade(const Frame& f, int lanes, std::size_t batch) {
  Out o;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  o.film.resize(f.fp.tile_pixels);
  for (auto& p : o.film) p = glm::vec4(u(rng), u(rng), u(rng), u(rng));
  o.aov.resize(f.fp.tile_pixels);
  std::memset(o.aov.data(), 0x5a, o.aov.size() * sizeof(gpu::AovItem));
  o.shadows.resize(f.rays.size() * f.fp.light_count);
  std::memset(o.shadows.data(), 0x6b, o.shadows.size() * sizeof(gpu::ShadowItem));
  o.next.resize(f.rays.size());
  for (std::size_t lo = 0; lo < f.rays.size(); lo += batch) {
    std::size_t n = std::min(batch, f.rays.size() - lo);
    cpu::ShadeTargets t{o.film.data(), o.aov.data(), o.shadows.data() + lo * f.fp.light_count,
                        o.next.data() + o.next_count, &f.cam};
    o.next_count += cpu::shade_batch(f.view, f.fp, f.rays.data() + lo, f.hits.data() + lo, n, t, lanes);
  }
  return o;
}

template <class T>
std::size_t differ(const std::vector<T>& a, const std::vector<T>& b, std::size_t n) {
  std::size_t d = 0;
  for (std::size_t i = 0; i < n; ++i) d += std::memcmp(&a[i], &b[i], sizeof(T)) != 0;
  return d;
}

void compare(const Frame& f, const char* what) {
  std::vector<int> forms;
  if (cpu::cpu_has_avx2()) forms.push_back(8);
  if (cpu::cpu_has_avx512()) forms.push_back(16);
  if (forms.empty()) GTEST_SKIP() << "no AVX2: only the one-item form runs here";
  for (int lanes : forms)
    for (std::size_t batch : {std::size_t(2048), std::size_t(37)}) {
      Out a = shade(f, 1, batch), b = shade(f, lanes, batch);
      EXPECT_EQ(differ(a.film, b.film, a.film.size()), 0u) << what << " film, " << lanes << " lanes, batch " << batch;
      EXPECT_EQ(differ(a.aov, b.aov, a.aov.size()), 0u) << what << " aov, " << lanes << " lanes";
      EXPECT_EQ(differ(a.shadows, b.shadows, a.shadows.size()), 0u) << what << " shadow slots, " << lanes << " lanes";
      ASSERT_EQ(a.next_count, b.next_count) << what;
      EXPECT_EQ(differ(a.next, b.next, a.next_count), 0u) << what << " mirror rays, " << lanes << " lanes";
    }
}

TEST(CpuShade, PaperF9WithAmbientAndSpecular) {
  Frame f = make_frame(load_scene_spec("paper:f9"), 96, glm::vec3(0.3f));
  compare(f, "paper:f9");
}

TEST(CpuShade, MirrorRoomBounces) {
  Frame f = make_frame(load_scene_spec(std::string(RAIO_SOURCE_DIR) + "/scenes/mirror_room.gltf"), 96, glm::vec3(0));
  // Trace one bounce, then shade the mirror rays (depth 1, throughput from the mirror).
  Out o = shade(f, 1, 4096);
  ASSERT_GT(o.next_count, 100u);
  Frame g = f;
  g.rays.assign(o.next.begin(), o.next.begin() + std::ptrdiff_t(o.next_count));
  g.hits.resize(g.rays.size());
  cpu::intersect_batch(g.view, g.fp, g.rays.data(), g.hits.data(), g.hits.size());
  compare(f, "mirror room camera rays");
  compare(g, "mirror room bounce 1");
}

// Emissive materials (RAIO_FLAG_EMISSIVE: emission added to the ambient term, gathered per lane
// where a group mixes materials) and a sky colour for the misses (RAIO_FLAG_SKY).
TEST(CpuShade, EmissionAndSky) {
  Scene s = load_scene_spec("paper:f9");
  for (std::size_t i = 0; i < s.materials.size(); ++i) {
    s.materials[i].emissive_r = 0.1f * float(i % 3);
    s.materials[i].emissive_g = 0.7f;
    s.materials[i].emissive_b = i % 2 ? 2.5f : 0.0f;
  }
  Frame f = make_frame(s, 96, glm::vec3(0.2f));
  f.fp.flags |= gpu::RAIO_FLAG_EMISSIVE | gpu::RAIO_FLAG_SKY;
  f.view.sky.background = glm::vec3(0.25f, 0.5f, 1.0f);
  f.view.sky.environment = gpu::RAIO_NO_TEXTURE;
  // Misses must be in the frame for the sky to matter: aim a quarter of the rays away.
  for (std::size_t i = 0; i < f.rays.size(); i += 4) f.rays[i].dir = -f.rays[i].dir;
  cpu::intersect_batch(f.view, f.fp, f.rays.data(), f.hits.data(), f.hits.size());
  std::size_t misses = 0;
  for (const auto& h : f.hits) misses += h.prim == gpu::RAIO_NO_HIT;
  ASSERT_GT(misses, f.hits.size() / 8);
  ASSERT_LT(misses, f.hits.size() / 2);
  // The one-item form against hand-computed values on one hit and one miss, then every form
  // against the one-item form.
  Out o = shade(f, 1, 2048);
  std::mt19937 rng(3);  // shade()'s noise, again
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < f.rays.size(); ++i) {
    const glm::vec4 noise = glm::vec4(u(rng), u(rng), u(rng), u(rng));  // the same expression as shade()'s
    glm::vec3 add = f.view.sky.background;
    float coverage = 0.0f;  // the film's w counts camera rays that hit (--alpha)
    if (f.hits[i].prim != gpu::RAIO_NO_HIT) {
      const gpu::Material& m = f.prep.materials[f.prep.triangles[f.hits[i].prim].material];
      add = m.ambient * glm::vec3(0.2f) + glm::vec3(m.emissive_r, m.emissive_g, m.emissive_b);
      coverage = gpu::ray_bounce(f.rays[i]) == 0u ? 1.0f : 0.0f;
    }
    const bool bad = o.film[f.rays[i].pixel] != noise + glm::vec4(add, coverage);
    if (bad && wrong < 3)
      ADD_FAILURE() << "pixel " << i << (f.hits[i].prim == gpu::RAIO_NO_HIT ? " (miss)" : " (hit)") << ": "
                    << o.film[i].x - noise.x << " " << o.film[i].y - noise.y << " " << o.film[i].z - noise.z
                    << ", expected " << add.x << " " << add.y << " " << add.z;
    wrong += bad;
  }
  EXPECT_EQ(wrong, 0u);
  compare(f, "emission and sky");
}

TEST(CpuShade, TwoLightTerrain) {
  Frame f = make_frame(load_scene_spec("gen:terrain:20000"), 96, glm::vec3(0));
  compare(f, "gen:terrain");
}

// Vertex normals, a spot light with a range window, a directional light and a point light.
TEST(CpuShade, NormalsSpotRangeDirectional) {
  Scene s = load_scene_spec("gen:sphere:5000");
  s.normals.resize(s.triangles.size());
  const glm::vec3 c(0.0f, 1.2f, 0.0f);
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    const gpu::Triangle& t = s.triangles[i];
    // Radial normals, one of them zero on a few triangles (the ng fallback).
    s.normals[i] = {glm::normalize(t.v0 - c), glm::normalize(t.v1 - c), i % 97 == 0 ? glm::vec3(0) : glm::normalize(t.v2 - c)};
  }
  for (auto& m : s.materials) {
    m.specular = glm::vec3(0.4f, 0.2f, 0.0f);
    m.shininess = 12.0f;
  }
  gpu::Light spot{};
  spot.type = gpu::RAIO_LIGHT_SPOT;
  spot.position = {2.0f, 4.0f, 2.0f};
  spot.direction = glm::normalize(c - spot.position);
  spot.intensity = glm::vec3(30.0f);
  spot.range = 6.0f;
  spot.cos_inner = 0.97f;
  spot.cos_outer = 0.9f;
  gpu::Light sun{};
  sun.type = gpu::RAIO_LIGHT_DIRECTIONAL;
  sun.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.2f));
  sun.intensity = glm::vec3(1.5f, 1.4f, 1.2f);
  s.lights.push_back(spot);
  s.lights.push_back(sun);
  Frame f = make_frame(s, 96, glm::vec3(0.05f));
  ASSERT_TRUE(f.fp.flags & gpu::RAIO_FLAG_HAS_NORMALS);
  compare(f, "normals, spot, range, directional");
}

// raygen on lanes against raygen_item: pinhole and orthographic cameras, 1 and 4 spp (jitter),
// image widths below and not a multiple of the lane count (rows wrap inside a lane group), the
// whole image or a rectangular tile into a wider film, batch starts anywhere.
TEST(CpuShade, RaygenLanes) {
  std::vector<int> forms;
  if (cpu::cpu_has_avx2()) forms.push_back(8);
  if (cpu::cpu_has_avx512()) forms.push_back(16);
  if (forms.empty()) GTEST_SKIP() << "no AVX2: only the one-item form runs here";
  for (bool ortho : {false, true})
    for (std::uint32_t w : {5u, 37u, 64u}) {
      CameraDesc desc = auto_frame(Bounds{glm::vec3(-1), glm::vec3(1)});
      if (ortho) {
        desc.projection = CameraDesc::Projection::orthographic;
        desc.ymag = 1.5f;
      }
      gpu::Camera cam = make_camera(desc, w, 23);
      for (bool rect : {false, true})
      for (bool progressive : {false, true})  // a time-limited render's samples (rng.h's R2)
      for (std::uint32_t spp : {1u, 4u})
        for (std::uint32_t sample = 0; sample < spp; ++sample) {
          gpu::FrameParams fp{};
          fp.width = w;
          fp.height = 23;
          fp.spp = spp;
          fp.sample_index = sample;
          fp.seed = 7;
          if (progressive) fp.flags |= gpu::RAIO_FLAG_PROGRESSIVE;
          if (rect) {  // a tile inside the image, into a film wider than the tile
            fp.tile_x = 2;
            fp.tile_y = 3;
            fp.tile_width = w - 3;
            fp.tile_pixels = fp.tile_width * 19;
            fp.film_base = 7;
            fp.film_stride = w + 4;
          } else {  // the whole image as one tile
            fp.tile_pixels = w * 23;
          }
          const std::size_t n = fp.tile_pixels;
          std::vector<gpu::RayItem> ref(n), got(n);
          cpu::raygen_batch(fp, cam, 0, n, ref.data(), 1);
          for (int lanes : forms)
            for (std::uint32_t first : {0u, 1u, 17u}) {
              std::fill(got.begin(), got.end(), gpu::RayItem{});
              cpu::raygen_batch(fp, cam, first, n - first, got.data() + first, lanes);
              std::size_t differ = 0;
              for (std::size_t i = first; i < n; ++i)
                differ += std::memcmp(&got[i], &ref[i], sizeof(gpu::RayItem)) != 0;
              EXPECT_EQ(differ, 0u) << "width " << w << (ortho ? " ortho" : "") << (rect ? " tile" : "")
                                    << (progressive ? " progressive" : "") << ", spp " << spp << ", sample "
                                    << sample << ", lanes " << lanes << ", first " << first;
            }
        }
    }
}

}  // namespace
}  // namespace raio
