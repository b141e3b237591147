// The CPU layout's traversals (SSE2 single rays, AVX2 8-ray packets, AVX-512 16-ray packets with
// frustum culling and the short watertight form) against the shared traversal, bit for bit
// (t, u, v, prim; occlusion), where packets are most likely to go wrong:
// - every stability case (rays through shared edges and vertices, grazing rays, far from the
//   origin, degenerate and coplanar triangles, self-intersection): camera rays and the shadow
//   rays of their hits;
// - packets with odd lanes: NaN and infinite directions and origins, zero-length and tiny
//   directions, tmax 0, negative, NaN and infinite, mixed octants, batches that are not a
//   multiple of the packet, single-lane batches;
// - rays straight through lattice vertices with signed-zero direction components (where the
//   short form's sheared coordinates are exactly zero and the general form must decide);
// - the renderer's shadow slots of two lights (stride 2) with empty slots between;
// - hit filters (issue 15): single-sided triangles (camera and mirror rays skip their backs,
//   shadow rays do not) and alpha cut-outs, in whole scenes and mixed with plain triangles,
//   hit from the front, from behind, grazing and through shared edges and vertices.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "cpu/cpu_intersect.h"
#include "engine/camera_setup.h"
#include "engine/gltf_loader.h"
#include "engine/prepared_scene.h"
#include "kernels/shared/stages.h"
#include "scenes/generated_scenes.h"
#include "stability_cases.h"
#include "support/meshes.h"
#include "support/tiled_scene.h"

namespace raio {
namespace {

gpu::SceneView view_of(const PreparedScene& p) { return cpu::scene_view(p); }

gpu::FrameParams params_of(const PreparedScene& p, std::uint32_t lights = 0) {
  gpu::FrameParams fp{};
  fp.triangle_count = std::uint32_t(p.triangles.size());
  fp.node_count = std::uint32_t(p.nodes.size());
  fp.flags = (p.uses_bvh ? gpu::RAIO_FLAG_USE_BVH : 0u) | scene_feature_flags(p);
  fp.light_count = lights;
  return fp;
}

std::vector<int> widths() {
  std::vector<int> w = {4};
  if (cpu::cpu_has_avx2()) w.push_back(8);
  if (cpu::cpu_has_avx512()) w.push_back(16);
  return w;
}

// Every width against the shared traversal; batches cut at `batch` rays (not a multiple of
// any packet) so that packets end mid-batch. Returns the number of rays that hit.
std::size_t check_closest(const PreparedScene& p, const std::vector<gpu::RayItem>& rays, const char* what,
                          std::size_t batch = 1000) {
  gpu::SceneView v = view_of(p);
  gpu::FrameParams fp = params_of(p);
  std::vector<gpu::HitItem> ref(rays.size()), got(rays.size());
  cpu::intersect_batch(v, fp, rays.data(), ref.data(), rays.size());
  std::size_t hits = 0;
  for (const auto& h : ref) hits += h.prim != gpu::RAIO_NO_HIT;
  for (int width : widths()) {
    cpu::CpuAccel accel = cpu::build_cpu_accel(p, width);
    if (!accel.data) continue;  // one-leaf trees run the shared traversal itself
    for (std::size_t lo = 0; lo < rays.size(); lo += batch) {
      std::size_t n = std::min(batch, rays.size() - lo);
      cpu::intersect_batch(accel, v, fp, rays.data() + lo, got.data() + lo, n);
    }
    std::size_t differ = 0, first = rays.size();
    for (std::size_t i = 0; i < rays.size(); ++i)
      if (std::memcmp(&got[i], &ref[i], sizeof(gpu::HitItem)) != 0) {
        ++differ;
        first = std::min(first, i);
      }
    EXPECT_EQ(differ, 0u) << what << ", width " << width << ", first ray " << first;
  }
  return hits;
}

std::size_t check_occluded(const PreparedScene& p, const std::vector<gpu::ShadowItem>& shadows, std::uint32_t lights,
                           const char* what, std::size_t batch_rays = 500) {
  gpu::SceneView v = view_of(p);
  gpu::FrameParams fp = params_of(p, lights);
  std::vector<std::uint8_t> ref(shadows.size()), got(shadows.size());
  std::size_t tested = cpu::occluded_batch(v, fp, shadows.data(), ref.data(), shadows.size());
  std::size_t blocked = 0;
  for (auto o : ref) blocked += o;
  const std::size_t batch = batch_rays * std::max<std::uint32_t>(lights, 1);
  for (int width : widths()) {
    cpu::CpuAccel accel = cpu::build_cpu_accel(p, width);
    if (!accel.data) continue;
    std::size_t t = 0;
    for (std::size_t lo = 0; lo < shadows.size(); lo += batch) {
      std::size_t n = std::min(batch, shadows.size() - lo);
      t += cpu::occluded_batch(accel, v, fp, shadows.data() + lo, got.data() + lo, n);
    }
    EXPECT_EQ(t, tested) << what << ", width " << width;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < shadows.size(); ++i) differ += got[i] != ref[i];
    EXPECT_EQ(differ, 0u) << what << ", width " << width;
  }
  return blocked;
}

// The frame both terrain tests trace: 160x120 camera rays over a BVH.
RenderJob terrain_job(const Scene& scene) {
  RenderSettings s;
  s.width = 160;
  s.height = 120;
  s.accel = Accel::bvh;
  return make_render_job(scene, s);
}

// Camera rays of a job as the renderer makes them, and the renderer's shadow slots of their
// hits (slot = ray * lights + light, empty slots included).
void frame_rays(const RenderJob& job, std::vector<gpu::RayItem>& rays, std::vector<gpu::ShadowItem>& shadows) {
  const PreparedScene& p = job.prepared;
  gpu::FrameParams fp = frame_params(job);
  fp.tile_pixels = fp.width * fp.height;
  rays.resize(fp.tile_pixels);
  for (std::uint32_t i = 0; i < fp.tile_pixels; ++i) rays[i] = gpu::raygen_item(fp, job.camera, i);
  std::vector<gpu::HitItem> hits(rays.size());
  gpu::SceneView v = view_of(p);
  cpu::intersect_batch(v, fp, rays.data(), hits.data(), hits.size());
  shadows.assign(rays.size() * fp.light_count, gpu::ShadowItem{});
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (hits[i].prim == gpu::RAIO_NO_HIT) continue;
    gpu::SurfacePoint s = gpu::surface_at(v, fp, rays[i], hits[i]);
    for (std::uint32_t l = 0; l < fp.light_count; ++l) shadows[i * fp.light_count + l] = gpu::shadow_item(v, rays[i], s, l);
  }
}

TEST(CpuPackets, StabilityCases) {
  for (const StabilityCase& sc : stability_cases(64, 4)) {
    RenderSettings s = sc.settings;
    s.accel = Accel::bvh;
    RenderJob job = make_render_job(sc.scene, s);
    std::vector<gpu::RayItem> rays;
    std::vector<gpu::ShadowItem> shadows;
    frame_rays(job, rays, shadows);
    check_closest(job.prepared, rays, sc.name.c_str());
    check_occluded(job.prepared, shadows, std::uint32_t(job.prepared.lights.size()), sc.name.c_str());
  }
}

TEST(CpuPackets, TwoLightTerrainSlots) {
  Scene scene = generate_scene("gen:terrain:20000");
  RenderJob job = terrain_job(scene);
  std::vector<gpu::RayItem> rays;
  std::vector<gpu::ShadowItem> shadows;
  frame_rays(job, rays, shadows);
  ASSERT_EQ(job.prepared.lights.size(), 2u);
  EXPECT_GT(check_closest(job.prepared, rays, "terrain camera rays"), rays.size() / 2);
  std::size_t empty = 0;
  for (const auto& sh : shadows) empty += !(sh.tmax > 0.0f);
  EXPECT_GT(empty, 0u);  // slots of misses and of lights behind the surface
  EXPECT_GT(check_occluded(job.prepared, shadows, 2, "terrain shadow slots"), shadows.size() / 20);
  // The same slots read with another stride (a caller that does not follow the renderer's
  // layout) give the same answers.
  check_occluded(job.prepared, shadows, 0, "terrain shadow slots, stride 1");
}

// Camera rays with some lanes replaced by every kind of bad or odd value, in every position of
// a packet.
TEST(CpuPackets, OddLanes) {
  Scene scene = generate_scene("gen:sphere:20000");
  PreparedScene p = prepare_scene(scene, Accel::bvh);
  gpu::Camera cam = make_camera(scene.cameras.front(), 96, 96);
  gpu::FrameParams fp = params_of(p);
  fp.width = fp.height = 96;
  fp.spp = 1;
  fp.tile_pixels = 96 * 96;
  std::vector<gpu::RayItem> rays(fp.tile_pixels);
  for (std::uint32_t i = 0; i < fp.tile_pixels; ++i) rays[i] = gpu::raygen_item(fp, cam, i);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const glm::vec3 odd_dirs[] = {{nan, 0, -1},   {0, inf, -1},     {-inf, 0, 0},       {0, 0, 0},
                                {1e-40f, 0, 0}, {0, -1e-38f, 0},  {-0.0f, -0.0f, -1}, {0.0f, -0.0f, -1.0f},
                                {1, 1, 1},      {-1, 1, -1},      {nan, nan, nan},    {1e-30f, 1e-30f, -1e-30f}};
  const glm::vec3 odd_orgs[] = {{nan, 1, 4}, {inf, 1, 4}, {0, -inf, 4}, {1e30f, 1, 4}};
  const float odd_tmax[] = {0.0f, -1.0f, nan, inf, 1e-30f, 2.5f};
  std::mt19937 rng(7);
  std::size_t k = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (rng() % 5 != 0) continue;  // about one lane in five
    gpu::RayItem& r = rays[i];
    switch (k++ % 3) {
      case 0: r.dir = odd_dirs[rng() % std::size(odd_dirs)]; break;
      case 1: r.origin = odd_orgs[rng() % std::size(odd_orgs)]; break;
      default: r.tmax = odd_tmax[rng() % std::size(odd_tmax)]; break;
    }
  }
  EXPECT_GT(check_closest(p, rays, "odd lanes"), rays.size() / 4);
  // Batch sizes that leave every possible packet remainder, and single rays.
  for (std::size_t b : {1u, 7u, 15u, 17u, 33u}) check_closest(p, rays, "odd lanes, small batches", b);
  // The same odd rays as shadow rays (tmax > 0 only are traced; the rest must stay 0).
  std::vector<gpu::ShadowItem> sh(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    sh[i].origin = rays[i].origin;
    sh[i].dir = rays[i].dir;
    sh[i].tmax = std::isfinite(rays[i].tmax) && rays[i].tmax < 1e30f ? rays[i].tmax : 6.0f;
  }
  check_occluded(p, sh, 0, "odd shadow lanes");
  for (std::size_t b : {1u, 9u, 31u}) check_occluded(p, sh, 0, "odd shadow lanes, small batches", b);
}

// n x n unit cells in the z = 0 plane, two triangles each, every triangle with these flags.
std::vector<gpu::Triangle> lattice(int n, std::uint32_t flags) {
  std::vector<gpu::Triangle> tris;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      glm::vec3 a(i, j, 0), b(i + 1, j, 0), c(i, j + 1, 0), d(i + 1, j + 1, 0);
      tris.push_back(gpu::Triangle{a, 0, b, 0, d, flags});
      tris.push_back(gpu::Triangle{a, 0, d, 0, c, flags});
    }
  return tris;
}

// A lattice mesh in the z = 0 plane with rays straight down through its vertices, edge
// midpoints and cell centres, directions with every sign of zero in x and y: the sheared
// vertex coordinates are exactly zero, where only the general form knows the sign.
TEST(CpuPackets, RaysThroughLatticeVertices) {
  const int n = 24;
  std::vector<gpu::Triangle> tris = lattice(n, 0);
  Scene scene = test::scene_of(tris);
  PreparedScene p = prepare_scene(scene, Accel::bvh);
  std::vector<gpu::RayItem> rays;
  const glm::vec3 dirs[] = {{0.0f, 0.0f, -1.0f}, {-0.0f, 0.0f, -1.0f}, {0.0f, -0.0f, -1.0f}, {-0.0f, -0.0f, -1.0f},
                            {0.0f, 0.0f, 1.0f}};
  for (const glm::vec3& d : dirs)
    for (int j = 0; j <= 2 * n; ++j)
      for (int i = 0; i <= 2 * n; ++i) {
        gpu::RayItem r{};
        r.origin = glm::vec3(0.5f * float(i), 0.5f * float(j), d.z < 0.0f ? 3.0f : -3.0f);
        r.dir = d;
        r.tmax = gpu::RAIO_FAR;
        rays.push_back(r);
      }
  // Diagonal rays through vertices too: (1, 1, -1) from above a vertex lands on another.
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      gpu::RayItem r{};
      r.origin = glm::vec3(float(i) - 2.0f, float(j) - 2.0f, 2.0f);
      r.dir = glm::normalize(glm::vec3(1.0f, 1.0f, -1.0f));
      r.tmax = gpu::RAIO_FAR;
      rays.push_back(r);
    }
  EXPECT_GT(check_closest(p, rays, "lattice vertices"), rays.size() / 2);
  std::vector<gpu::ShadowItem> sh;
  for (const auto& r : rays) sh.push_back(gpu::ShadowItem{r.origin, 10.0f, r.dir, 0u, glm::vec3(1.0f), 0u});
  check_occluded(p, sh, 0, "lattice vertices (shadow)");
}

// The one place where the short form's sheared coordinate differs from the general form's in
// the sign of a zero: a vertex coordinate of -0.0 met exactly by a ray from an origin at +0.0
// (then v - o = -0.0, and the general dot product adds a +0.0 term that the short form has
// not). A fan around a vertex at (+-0, +-0, 0), rays straight down from (+-0, +-0, 3) with
// every sign of zero in the direction: u and v of the hit differ in their sign bit if the
// short form's result is kept.
TEST(CpuPackets, SignedZeroVertex) {
  const float zs[2] = {0.0f, -0.0f};
  for (float vx : zs)
    for (float vy : zs) {
      std::vector<gpu::Triangle> tris;
      const glm::vec3 c(vx, vy, 0.0f);
      const glm::vec3 ring[4] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
      for (int k = 0; k < 4; ++k) tris.push_back(gpu::Triangle{c, 0, ring[k], 0, ring[(k + 1) % 4], 0});
      // Elsewhere, so the tree has more than one leaf.
      for (int k = 0; k < 64; ++k) {
        glm::vec3 o(5.0f + float(k % 8), 5.0f + float(k / 8), 0.0f);
        tris.push_back(gpu::Triangle{o, 0, o + glm::vec3(0.5f, 0, 0), 0, o + glm::vec3(0, 0.5f, 0), 0});
      }
      PreparedScene p = prepare_scene(test::scene_of(tris), Accel::bvh);
      std::vector<gpu::RayItem> rays;
      for (float ox : zs)
        for (float oy : zs)
          for (float dx : zs)
            for (float dy : zs)
              for (int copy = 0; copy < 16; ++copy) {  // a whole packet of each
                gpu::RayItem r{};
                r.origin = glm::vec3(ox, oy, 3.0f);
                r.dir = glm::vec3(dx, dy, -1.0f);
                r.tmax = gpu::RAIO_FAR;
                rays.push_back(r);
              }
      EXPECT_EQ(check_closest(p, rays, "signed-zero vertex", 256), rays.size());
    }
}

// ---- Hit filters: single-sided (RAIO_TRI_CULL_BACK) and alpha-tested (RAIO_TRI_ALPHA_MASK) ----

Scene with_flags(Scene s, std::uint32_t flags, std::uint32_t every) {
  for (std::size_t i = 0; i < s.triangles.size(); ++i)
    if (i % every == 0) s.triangles[i].flags |= flags;
  return s;
}

std::vector<gpu::HitItem> shared_hits(const PreparedScene& p, const std::vector<gpu::RayItem>& rays) {
  std::vector<gpu::HitItem> h(rays.size());
  cpu::intersect_batch(view_of(p), params_of(p), rays.data(), h.data(), rays.size());
  return h;
}

std::vector<std::uint8_t> shared_occluded(const PreparedScene& p, const std::vector<gpu::ShadowItem>& sh) {
  std::vector<std::uint8_t> o(sh.size());
  cpu::occluded_batch(view_of(p), params_of(p), sh.data(), o.data(), sh.size());
  return o;
}

// Bundles of 16 rays from one origin towards one small region (so that packets form), from
// outside the scene's box and from among its triangles, every fourth bundle with incoherent
// directions instead; and shadow rays along the same lines, ending before or past the region.
void bundles(const Bounds& b, std::size_t count, std::uint32_t seed, std::vector<gpu::RayItem>& rays,
             std::vector<gpu::ShadowItem>& shadows) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const glm::vec3 ext = b.hi - b.lo;
  auto point = [&](float grow) {
    return b.lo - grow * ext + (1.0f + 2.0f * grow) * ext * glm::vec3(u01(rng), u01(rng), u01(rng));
  };
  for (std::size_t k = 0; k < count; ++k) {
    const glm::vec3 o = point(k % 2 ? 0.6f : 0.0f);
    const glm::vec3 target = point(0.0f);
    for (int l = 0; l < 16; ++l) {
      glm::vec3 t = target + 0.03f * ext * glm::vec3(u01(rng) - 0.5f, u01(rng) - 0.5f, u01(rng) - 0.5f);
      if (k % 4 == 3) t = o + glm::vec3(u01(rng) - 0.5f, u01(rng) - 0.5f, u01(rng) - 0.5f);
      gpu::RayItem r{};
      r.origin = o;
      r.dir = glm::normalize(t - o);
      r.tmax = gpu::RAIO_FAR;
      rays.push_back(r);
      const float len = glm::length(target - o) * (0.3f + 0.9f * u01(rng));
      shadows.push_back(gpu::ShadowItem{o, len, r.dir, 0u, glm::vec3(1.0f), 0u});
    }
  }
}

// The oracle against the definition of culling (independent of any traversal): a ray's closest
// hit in the single-sided scene is the plain scene's wherever that is not the back of a culled
// triangle, and elsewhere a farther one (or none); shadow rays see every back. Returns the rays
// whose hit was culled.
std::size_t check_culling(const PreparedScene& plain, const PreparedScene& culled, const std::vector<gpu::RayItem>& rays,
                          const std::vector<gpu::ShadowItem>& shadows, const char* what) {
  std::vector<std::uint32_t> flags(culled.triangles.size()), id_of(culled.triangles.size());
  for (std::size_t i = 0; i < culled.triangles.size(); ++i) flags[culled.triangles[i].id] = culled.triangles[i].flags;
  const auto hp = shared_hits(plain, rays), hc = shared_hits(culled, rays);
  auto id = [](const PreparedScene& p, const gpu::HitItem& h) {
    return h.prim == gpu::RAIO_NO_HIT ? gpu::RAIO_NO_HIT : p.triangles[h.prim].id;
  };
  std::size_t n_culled = 0, wrong = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    bool back = false;
    if (hp[i].prim != gpu::RAIO_NO_HIT) {
      const gpu::Triangle& t = plain.triangles[hp[i].prim];
      back = (flags[t.id] & gpu::RAIO_TRI_CULL_BACK) && glm::dot(glm::cross(t.v1 - t.v0, t.v2 - t.v0), rays[i].dir) > 0.0f;
    }
    if (back) {
      ++n_culled;
      wrong += id(culled, hc[i]) == id(plain, hp[i]) || hc[i].t < hp[i].t;
    } else {
      wrong += id(culled, hc[i]) != id(plain, hp[i]) || std::memcmp(&hc[i], &hp[i], 3 * sizeof(float)) != 0;
    }
  }
  EXPECT_EQ(wrong, 0u) << what;
  EXPECT_EQ(shared_occluded(plain, shadows), shared_occluded(culled, shadows)) << what;
  return n_culled;
}

// Closed meshes (a tessellated cube, a sphere) and a soup with degenerate and duplicate
// triangles, hit from outside and from inside, all single-sided and one triangle in three.
TEST(CpuPackets, SingleSidedMeshesFrontAndBack) {
  std::vector<gpu::Triangle> tris = test::to_triangles(test::tessellated_cube(6, 1.0f, glm::vec3(0.0f)));
  const auto sphere = test::to_triangles(test::icosphere(3, 0.8f, glm::vec3(2.5f, 0.0f, 0.0f)));
  const auto soup = test::random_soup(3000, 11, glm::vec3(0.0f, 2.5f, 0.0f), 3.0f, true);
  tris.insert(tris.end(), sphere.begin(), sphere.end());
  tris.insert(tris.end(), soup.begin(), soup.end());
  const Scene base = test::scene_of(tris);
  const PreparedScene plain = prepare_scene(base, Accel::bvh);
  std::vector<gpu::RayItem> rays;
  std::vector<gpu::ShadowItem> shadows;
  bundles(base.bounds, 600, 3, rays, shadows);
  for (std::uint32_t every : {1u, 3u}) {
    const std::string what = "single-sided meshes, every " + std::to_string(every);
    const PreparedScene p = prepare_scene(with_flags(base, gpu::RAIO_TRI_CULL_BACK, every), Accel::bvh);
    EXPECT_GT(check_culling(plain, p, rays, shadows, what.c_str()), rays.size() / 50) << what;
    EXPECT_GT(check_closest(p, rays, what.c_str()), rays.size() / 4);
    for (std::size_t b : {1u, 13u}) check_closest(p, std::vector<gpu::RayItem>(rays.begin(), rays.begin() + 400), what.c_str(), b);
    EXPECT_GT(check_occluded(p, shadows, 0, what.c_str()), shadows.size() / 10);
  }
}

// A camera's rays and its shadow slots (two lights) on a single-sided terrain, the scene most
// glTF assets are: packets over culled triangles.
TEST(CpuPackets, SingleSidedTerrainFrame) {
  Scene scene = with_flags(generate_scene("gen:terrain:20000"), gpu::RAIO_TRI_CULL_BACK, 1);
  RenderJob job = terrain_job(scene);
  std::vector<gpu::RayItem> rays;
  std::vector<gpu::ShadowItem> shadows;
  frame_rays(job, rays, shadows);
  ASSERT_TRUE(job.prepared.hit_filter);
  EXPECT_GT(check_closest(job.prepared, rays, "single-sided terrain"), rays.size() / 2);
  EXPECT_GT(check_occluded(job.prepared, shadows, 2, "single-sided terrain shadow slots"), shadows.size() / 20);
  // From below, through the terrain: every hit is a back face, so all are culled.
  std::vector<gpu::RayItem> up = rays;
  for (gpu::RayItem& r : up) r.dir.y = -r.dir.y;
  for (gpu::RayItem& r : up) r.origin.y = 2.0f * job.prepared.nodes[0].bmin.y - r.origin.y;
  const PreparedScene plain = prepare_scene(generate_scene("gen:terrain:20000"), Accel::bvh);
  std::vector<gpu::ShadowItem> none;
  EXPECT_GT(check_culling(plain, job.prepared, up, none, "terrain from below"), up.size() / 4);
  check_closest(job.prepared, up, "terrain from below");
}

// The lattice of RaysThroughLatticeVertices, single-sided (its front faces +z): rays down
// through vertices and edges hit, the same rays up from below are all culled, grazing rays at
// about 1e-3 to the plane from either side.
TEST(CpuPackets, SingleSidedLatticeEdgesVerticesGrazing) {
  const int n = 24;
  std::vector<gpu::Triangle> tris = lattice(n, gpu::RAIO_TRI_CULL_BACK);
  const PreparedScene p = prepare_scene(test::scene_of(tris), Accel::bvh);
  ASSERT_TRUE(p.hit_filter);
  std::vector<gpu::RayItem> down, up, grazing;
  for (float dz : {-1.0f, 1.0f})
    for (const glm::vec3 dxy : {glm::vec3(0.0f), glm::vec3(-0.0f, 0.0f, 0.0f), glm::vec3(0.3f, 0.2f, 0.0f)})
      for (int j = 0; j <= 2 * n; ++j)
        for (int i = 0; i <= 2 * n; ++i) {
          gpu::RayItem r{};
          r.dir = dxy + glm::vec3(0.0f, 0.0f, dz);
          r.origin = glm::vec3(0.5f * float(i), 0.5f * float(j), 0.0f) - 3.0f * r.dir;
          r.tmax = gpu::RAIO_FAR;
          (dz < 0.0f ? down : up).push_back(r);
        }
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  for (int k = 0; k < 4000; ++k) {
    const float side = k % 2 ? 1.0f : -1.0f;
    gpu::RayItem r{};
    r.origin = glm::vec3(-1.0f, float(n) * u01(rng), side * 1e-2f);
    r.dir = glm::normalize(glm::vec3(1.0f, 0.4f * (u01(rng) - 0.5f), -side * 1e-3f * (0.5f + u01(rng))));
    r.tmax = gpu::RAIO_FAR;
    grazing.push_back(r);
  }
  // All but a few aimed at the lattice's outer edge (the aim point rounds off it).
  EXPECT_GT(check_closest(p, down, "lattice from above"), down.size() * 9 / 10);
  EXPECT_EQ(check_closest(p, up, "lattice from below"), 0u);
  EXPECT_GT(check_closest(p, grazing, "grazing"), grazing.size() / 4);
  std::vector<gpu::ShadowItem> sh;
  for (const auto* set : {&up, &grazing})
    for (const auto& r : *set) sh.push_back(gpu::ShadowItem{r.origin, 40.0f, r.dir, 0u, glm::vec3(1.0f), 0u});
  EXPECT_GT(check_occluded(p, sh, 0, "lattice backs and grazing (shadow)"), up.size() / 2);
}

// BoxTextured with every third texel transparent and a MASK cutoff of 0.5 (test_hybrid's
// cut-out box), 6 x 6 x 6 copies: masked triangles everywhere, or one in 16 among single-sided or
// plain ones. Camera rays and shadow slots, and bundles from inside and outside.
TEST(CpuPackets, AlphaMaskedCutOuts) {
  Scene box = load_gltf_file(std::filesystem::path(RAIO_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / "khronos-BoxTextured.glb");
  for (gpu::ShadingMaterial& m : box.shading_materials) m.alpha_cutoff = 0.5f;
  for (const gpu::ShadingMaterial& m : box.shading_materials) {
    if (m.base_texture == gpu::RAIO_NO_TEXTURE) continue;
    const gpu::TextureRef& t = box.textures.refs[m.base_texture];
    const std::uint32_t texels = (t.size & 0xffffu) * (t.size >> 16);
    for (std::uint32_t k = 0; k < texels; k += 3) box.textures.words[t.offset + k] &= 0x00ffffffu;
  }
  const Scene grid = test::tiled(box, glm::ivec3(6), glm::vec3(1.5f));
  struct Case {
    const char* name;
    Scene scene;
  };
  std::vector<Case> cases;
  cases.push_back({"all masked, half single-sided",
                   with_flags(with_flags(grid, gpu::RAIO_TRI_ALPHA_MASK, 1), gpu::RAIO_TRI_CULL_BACK, 2)});
  cases.push_back({"one in 16 masked, the rest single-sided",
                   with_flags(with_flags(grid, gpu::RAIO_TRI_CULL_BACK, 1), gpu::RAIO_TRI_ALPHA_MASK, 16)});
  cases.push_back({"one in 16 masked among plain triangles", with_flags(grid, gpu::RAIO_TRI_ALPHA_MASK, 16)});
  const PreparedScene plain = prepare_scene(grid, Accel::bvh);
  for (const Case& c : cases) {
    RenderSettings s;
    s.width = 128;
    s.height = 96;
    s.accel = Accel::bvh;
    RenderJob job = make_render_job(c.scene, s);
    ASSERT_TRUE(job.prepared.hit_filter);
    std::vector<gpu::RayItem> rays;
    std::vector<gpu::ShadowItem> shadows;
    frame_rays(job, rays, shadows);
    const std::uint32_t lights = std::uint32_t(job.prepared.lights.size());
    std::vector<gpu::RayItem> rb;
    std::vector<gpu::ShadowItem> sb;
    bundles(c.scene.bounds, 400, 9, rb, sb);
    EXPECT_GT(check_closest(job.prepared, rays, c.name), rays.size() / 8);
    EXPECT_GT(check_closest(job.prepared, rb, c.name), rb.size() / 4);
    EXPECT_GT(check_occluded(job.prepared, shadows, lights, c.name), 0u);
    const std::size_t blocked = check_occluded(job.prepared, sb, 0, c.name);
    // The cut-outs let rays through that the opaque boxes stop.
    std::size_t through = 0;
    const auto hm = shared_hits(job.prepared, rb), hp = shared_hits(plain, rb);
    for (std::size_t i = 0; i < rb.size(); ++i) through += hm[i].t > hp[i].t;
    EXPECT_GT(through, rb.size() / 100) << c.name;
    std::size_t blocked_plain = 0;
    for (auto o : shared_occluded(plain, sb)) blocked_plain += o;
    EXPECT_LT(blocked, blocked_plain) << c.name;
  }
}

}  // namespace
}  // namespace raio
