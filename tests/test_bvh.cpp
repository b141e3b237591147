// The BVH against the brute-force list (the paper's method, the oracle): identical closest hits
// (Triangle.id, t within 1e-6 relative) and identical occlusion on random and camera rays over
// generated meshes with degenerate and coincident triangles and one far from the origin; the
// CPU-only layout against the shared traversal; builder robustness and the depth bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "cpu/cpu_intersect.h"
#include "engine/bvh_build.h"
#include "engine/camera_setup.h"
#include "engine/error.h"
#include "engine/prepared_scene.h"
#include "kernels/shared/stages.h"
#include "scenes/generated_scenes.h"
#include "support/meshes.h"

namespace raio {
namespace {

gpu::SceneView view_of(const PreparedScene& p) {
  gpu::SceneView v;
  v.triangles = p.triangles.data();
  v.nodes = p.nodes.empty() ? nullptr : p.nodes.data();
  v.materials = p.materials.data();
  return v;
}

gpu::FrameParams params_of(const PreparedScene& p) {
  gpu::FrameParams fp{};
  fp.triangle_count = std::uint32_t(p.triangles.size());
  fp.node_count = std::uint32_t(p.nodes.size());
  fp.flags = p.uses_bvh ? gpu::RAIO_FLAG_USE_BVH : 0u;
  return fp;
}

struct Rays {
  std::vector<gpu::RayItem> closest;
  std::vector<gpu::ShadowItem> shadow;
};

glm::vec3 random_in(std::mt19937& rng, const Bounds& b, float grow) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  glm::vec3 c = b.center(), h = 0.5f * (b.hi - b.lo) * grow;
  return c + h * (2.0f * glm::vec3(u(rng), u(rng), u(rng)) - 1.0f);
}

// Half the rays point anywhere, half at a point inside the bounds (so most hit); shadow rays
// run between two random points, so about half are blocked.
Rays random_rays(const Bounds& b, std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g;
  Rays r;
  for (std::size_t i = 0; i < n; ++i) {
    gpu::RayItem ray{};
    ray.origin = random_in(rng, b, 1.5f);
    ray.dir = (i % 2) ? glm::normalize(glm::vec3(g(rng), g(rng), g(rng)))
                      : glm::normalize(random_in(rng, b, 0.8f) - ray.origin);
    ray.tmax = gpu::RAIO_FAR;
    r.closest.push_back(ray);
    gpu::ShadowItem s{};
    s.origin = random_in(rng, b, 1.2f);
    glm::vec3 to = random_in(rng, b, 1.2f) - s.origin;
    s.tmax = glm::length(to);
    s.dir = to / s.tmax;
    r.shadow.push_back(s);
  }
  return r;
}

// Camera rays of an auto-framed view (raygen as the renderer runs it), and the shadow rays of
// their list hits towards a point light above the camera.
Rays camera_rays(const Scene& scene, const PreparedScene& list, std::uint32_t w, std::uint32_t h) {
  gpu::Camera cam = make_camera(auto_frame(scene.bounds), w, h);
  gpu::FrameParams fp = params_of(list);
  fp.width = w;
  fp.height = h;
  fp.spp = 1;
  fp.tile_pixels = w * h;
  Rays r;
  r.closest.resize(std::size_t(w) * h);
  for (std::uint32_t i = 0; i < w * h; ++i) r.closest[i] = gpu::raygen_item(fp, cam, i);
  std::vector<gpu::HitItem> hits(r.closest.size());
  cpu::intersect_batch(view_of(list), fp, r.closest.data(), hits.data(), hits.size());
  glm::vec3 light = cam.eye + glm::vec3(0.0f, scene.bounds.radius(), 0.0f);
  for (std::size_t i = 0; i < hits.size(); ++i) {
    if (hits[i].prim == gpu::RAIO_NO_HIT) continue;
    const gpu::Triangle& t = list.triangles[hits[i].prim];
    glm::vec3 p = t.v0 * (1 - hits[i].u - hits[i].v) + t.v1 * hits[i].u + t.v2 * hits[i].v;
    glm::vec3 ng = glm::cross(t.v1 - t.v0, t.v2 - t.v0);
    float len = glm::length(ng);
    if (!(len > 0.0f)) continue;
    ng /= len;
    if (glm::dot(ng, r.closest[i].dir) > 0.0f) ng = -ng;
    gpu::ShadowItem s{};
    s.origin = gpu::offset_ray_origin(p, ng);
    glm::vec3 to = light - s.origin;
    s.tmax = glm::length(to) * 0.9999f;
    s.dir = glm::normalize(to);
    r.shadow.push_back(s);
  }
  return r;
}

struct Answers {
  std::vector<gpu::HitItem> hits;
  std::vector<std::uint8_t> occluded;
};

Answers trace(const PreparedScene& p, const Rays& r, const cpu::CpuAccel* accel = nullptr) {
  Answers a;
  a.hits.resize(r.closest.size());
  a.occluded.resize(r.shadow.size());
  gpu::SceneView v = view_of(p);
  gpu::FrameParams fp = params_of(p);
  constexpr std::size_t kBatch = 1024;
  tbb::parallel_for(std::size_t(0), (r.closest.size() + kBatch - 1) / kBatch, [&](std::size_t b) {
    std::size_t lo = b * kBatch, n = std::min(kBatch, r.closest.size() - lo);
    if (accel)
      cpu::intersect_batch(*accel, v, fp, r.closest.data() + lo, a.hits.data() + lo, n);
    else
      cpu::intersect_batch(v, fp, r.closest.data() + lo, a.hits.data() + lo, n);
  });
  tbb::parallel_for(std::size_t(0), (r.shadow.size() + kBatch - 1) / kBatch, [&](std::size_t b) {
    std::size_t lo = b * kBatch, n = std::min(kBatch, r.shadow.size() - lo);
    if (accel)
      cpu::occluded_batch(*accel, v, fp, r.shadow.data() + lo, a.occluded.data() + lo, n);
    else
      cpu::occluded_batch(v, fp, r.shadow.data() + lo, a.occluded.data() + lo, n);
  });
  return a;
}

// Counts disagreements; prints the first few.
std::size_t compare(const PreparedScene& pa, const Answers& a, const PreparedScene& pb,
                    const Answers& b, std::size_t& hits_seen, std::size_t& blocked_seen) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < a.hits.size(); ++i) {
    const gpu::HitItem &x = a.hits[i], &y = b.hits[i];
    bool hx = x.prim != gpu::RAIO_NO_HIT, hy = y.prim != gpu::RAIO_NO_HIT;
    bool same = hx == hy;
    if (same && hx) {
      hits_seen++;
      same = pa.triangles[x.prim].id == pb.triangles[y.prim].id &&
             std::abs(x.t - y.t) <= 1e-6f * std::abs(x.t);
    }
    if (!same && bad++ < 5)
      ADD_FAILURE() << "ray " << i << ": id " << (hx ? pa.triangles[x.prim].id : ~0u) << " t " << x.t
                    << " vs id " << (hy ? pb.triangles[y.prim].id : ~0u) << " t " << y.t;
  }
  for (std::size_t i = 0; i < a.occluded.size(); ++i) {
    blocked_seen += a.occluded[i];
    if (a.occluded[i] != b.occluded[i] && bad++ < 5)
      ADD_FAILURE() << "shadow ray " << i << ": " << int(a.occluded[i]) << " vs " << int(b.occluded[i]);
  }
  return bad;
}

std::vector<gpu::Triangle> concat(std::vector<gpu::Triangle> a, const std::vector<gpu::Triangle>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Walks the tree checking what traversal relies on: children inside parents, triangles inside
// their leaf, every triangle in exactly one leaf, leaf sizes and depth within the bounds.
void validate(const BvhBuildResult& r, std::span<const gpu::Triangle> tris) {
  ASSERT_FALSE(r.nodes.empty());
  std::vector<int> seen(tris.size(), 0);
  struct Item {
    std::uint32_t node, depth;
  };
  std::vector<Item> stack{{0, 0}};
  std::uint32_t max_depth = 0, leaves = 0;
  auto inside = [](glm::vec3 p, const gpu::BvhNode& n) {
    return glm::all(glm::greaterThanEqual(p, n.bmin)) && glm::all(glm::lessThanEqual(p, n.bmax));
  };
  while (!stack.empty()) {
    Item it = stack.back();
    stack.pop_back();
    const gpu::BvhNode& n = r.nodes[it.node];
    max_depth = std::max(max_depth, it.depth);
    if (n.count > 0) {
      ++leaves;
      ASSERT_LE(n.count, kBvhMaxLeaf);
      for (std::uint32_t k = n.child_or_first; k < n.child_or_first + n.count; ++k) {
        const gpu::Triangle& t = tris[r.order[k]];
        ASSERT_TRUE(inside(t.v0, n) && inside(t.v1, n) && inside(t.v2, n));
        ++seen[r.order[k]];
      }
      continue;
    }
    for (std::uint32_t c = n.child_or_first; c < n.child_or_first + 2; ++c) {
      ASSERT_LT(c, r.nodes.size());
      ASSERT_TRUE(inside(r.nodes[c].bmin, n) && inside(r.nodes[c].bmax, n));
      stack.push_back({c, it.depth + 1});
    }
  }
  for (int s : seen) ASSERT_EQ(s, 1);
  EXPECT_EQ(max_depth, r.stats.depth);
  EXPECT_EQ(leaves, r.stats.leaves);
  EXPECT_EQ(r.nodes.size(), r.stats.nodes);
  EXPECT_LE(r.stats.depth, kBvhMaxDepth);
  // Closest-hit holds at most depth nodes on its stack, any-hit depth + 1.
  EXPECT_LE(int(r.stats.depth) + 1, gpu::RAIO_BVH_STACK);
  EXPECT_TRUE(std::isfinite(r.stats.sah_cost));
}

// BVH vs list over one scene. Three scenes of 35000 random and 184 x 184 camera rays each give
// the >= 10^5 of each kind the issue asks for.
void check_against_list(const Scene& scene, std::size_t n_random, std::uint32_t cam_side) {
  PreparedScene list = prepare_scene(scene, Accel::list);
  PreparedScene bvh = prepare_scene(scene, Accel::bvh);
  ASSERT_TRUE(bvh.uses_bvh);
  ASSERT_FALSE(list.uses_bvh);
  Rays rays = random_rays(scene.bounds, n_random, 7);
  Rays cam = camera_rays(scene, list, cam_side, cam_side);
  for (const Rays* r : {&rays, &cam}) {
    std::size_t hits = 0, blocked = 0;
    Answers a = trace(list, *r), b = trace(bvh, *r);
    EXPECT_EQ(compare(list, a, bvh, b, hits, blocked), 0u);
    // The rays must exercise both outcomes, or the comparison proves little.
    EXPECT_GT(hits, r->closest.size() / 20);
    EXPECT_GT(blocked, r->shadow.size() / 50);
    EXPECT_LT(blocked, r->shadow.size());
  }
}

TEST(Bvh, MatchesListOnSphereWithNastySoup) {
  auto tris = concat(test::to_triangles(test::icosphere(3, 1.0f, glm::vec3(0))),
                     test::random_soup(1000, 1, glm::vec3(0), 2.5f, true));
  check_against_list(test::scene_of(tris), 35000, 184);
}

TEST(Bvh, MatchesListOnDegenerateAndCoincidentSoup) {
  check_against_list(test::scene_of(test::random_soup(2000, 2, glm::vec3(0.5f), 4.0f, true)), 35000, 184);
}

TEST(Bvh, MatchesListFarFromOrigin) {
  glm::vec3 far(1e5f, -1e5f, 1e5f);
  auto tris = concat(test::to_triangles(test::icosphere(3, 10.0f, far)),
                     test::random_soup(700, 3, far, 25.0f, true));
  check_against_list(test::scene_of(tris), 35000, 184);
}

// Robustness: the builder must terminate with a valid, bounded tree, and traversal must still
// agree with the list, on inputs that defeat a naive SAH split.
void check_builder_case(std::vector<gpu::Triangle> tris) {
  Scene scene = test::scene_of(std::move(tris));
  BvhBuildResult r = build_bvh(scene.triangles);
  validate(r, scene.triangles);
  Bounds b = scene.bounds;
  // Flat bounds would make random rays degenerate; give them some room.
  b.extend(b.center() + glm::vec3(1.0f));
  b.extend(b.center() - glm::vec3(1.0f));
  PreparedScene list = prepare_scene(scene, Accel::list), bvh = prepare_scene(scene, Accel::bvh);
  Rays rays = random_rays(b, 5000, 11);
  std::size_t hits = 0, blocked = 0;
  EXPECT_EQ(compare(list, trace(list, rays), bvh, trace(bvh, rays), hits, blocked), 0u);
}

TEST(BvhBuilder, AllTrianglesIdentical) {
  gpu::Triangle t{};
  t.v0 = {0, 0, 0};
  t.v1 = {1, 0, 0};
  t.v2 = {0, 1, 0.5f};
  check_builder_case(std::vector<gpu::Triangle>(5000, t));
}

TEST(BvhBuilder, AllCoplanarAxisFlat) {
  auto tris = test::random_soup(5000, 5, glm::vec3(0), 3.0f, false);
  for (auto& t : tris) t.v0.z = t.v1.z = t.v2.z = 2.0f;
  check_builder_case(tris);
}

TEST(BvhBuilder, AllPointsAtOnePlace) {
  gpu::Triangle t{};
  t.v0 = t.v1 = t.v2 = glm::vec3(3.0f, -1.0f, 2.0f);
  check_builder_case(std::vector<gpu::Triangle>(1000, t));
}

TEST(BvhBuilder, OneAndTwoTriangles) {
  auto tris = test::random_soup(2, 9, glm::vec3(0), 1.0f, false);
  check_builder_case({tris[0]});
  check_builder_case(tris);
}

TEST(BvhBuilder, DepthBoundedOnGeometricSpacing) {
  // Tiny triangles at x = 1.2^i: each SAH split peels off the far end, the worst case for
  // depth; the median fallback must keep the tree within the traversal stack.
  std::vector<gpu::Triangle> tris;
  for (int i = 0; i < 400; ++i) {
    gpu::Triangle t{};
    float x = std::pow(1.2f, float(i % 200)) * (i < 200 ? 1.0f : -1.0f);
    t.v0 = {x, 0, 0};
    t.v1 = {x, 1e-3f * std::abs(x), 0};
    t.v2 = {x, 0, 1e-3f * std::abs(x)};
    tris.push_back(t);
  }
  check_builder_case(tris);
}

TEST(BvhBuilder, StatsAndIdsOnGeneratedSphere) {
  Scene s = generate_scene("gen:sphere:20000");
  // Expected count from the tessellation formula 4 R (R - 1) + 2 ground triangles.
  EXPECT_NEAR(double(s.triangles.size()), 20000.0, 400.0);
  PreparedScene p = prepare_scene(s, Accel::auto_select);
  ASSERT_TRUE(p.uses_bvh);
  EXPECT_GT(p.bvh.nodes, 2 * s.triangles.size() / kBvhMaxLeaf - 1);
  EXPECT_EQ(p.bvh.nodes, 2 * p.bvh.leaves - 1);  // binary tree
  EXPECT_GT(p.bvh.sah_cost, 1.0);
  // Reordered triangles keep their load-order id: each id once, with its original vertices.
  std::vector<int> seen(s.triangles.size(), 0);
  for (const auto& t : p.triangles) {
    ASSERT_LT(t.id, s.triangles.size());
    ++seen[t.id];
    EXPECT_EQ(t.v0, s.triangles[t.id].v0);
    EXPECT_EQ(t.v2, s.triangles[t.id].v2);
  }
  for (int k : seen) ASSERT_EQ(k, 1);
  // Below the crossover auto keeps the list.
  Scene small = test::scene_of(test::random_soup(accel_crossover_triangles() - 1, 1, glm::vec3(0), 1, false));
  EXPECT_FALSE(prepare_scene(small, Accel::auto_select).uses_bvh);
}

// The builder's fast paths (parallel binning of nodes of 2^16+ triangles, sparse bins for small
// nodes, bounds carried from the bins and the partition) must not change a split: one thread and
// two give the same nodes, and the tree costs what the plain serial 32-bin sweep that preceded
// them built (SAH 4.904425994, 20865 nodes on gen:sphere:20000, recorded from that builder).
TEST(BvhBuilder, SameTreeForAnyThreadCountAndPlainSweepCost) {
  Scene big = generate_scene("gen:sphere:100000");
  auto build_with = [&](int threads) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    return build_bvh(big.triangles);
  };
  BvhBuildResult one = build_with(1), two = build_with(2);
  validate(two, big.triangles);
  ASSERT_EQ(one.nodes.size(), two.nodes.size());
  for (std::size_t i = 0; i < one.nodes.size(); ++i) {
    const gpu::BvhNode &a = one.nodes[i], &b = two.nodes[i];
    // == on floats: a reduction in another order may only flip the sign of a zero.
    ASSERT_TRUE(a.bmin == b.bmin && a.bmax == b.bmax && a.child_or_first == b.child_or_first &&
                a.count == b.count)
        << "node " << i;
  }
  Scene small = generate_scene("gen:sphere:20000");
  BvhBuildResult r = build_bvh(small.triangles);
  validate(r, small.triangles);
  EXPECT_NEAR(r.stats.sah_cost, 4.904425994, 1e-8);
  EXPECT_EQ(r.stats.nodes, 20865u);
}

TEST(GeneratedScenes, RejectBadSpecs) {
  EXPECT_TRUE(is_generated_scene("gen:sphere:10"));
  EXPECT_FALSE(is_generated_scene("paper:f9"));
  for (const char* bad : {"gen:sphere:", "gen:sphere:12x", "gen:cube:100", "gen:sphere:60000000",
                          "gen:sphere:0", "gen:sphere", "gen:sphere:-5"})
    EXPECT_THROW(generate_scene(bad), Error) << bad;
}

// The CPU-only layout against the shared traversal (itself checked against the list above),
// on meshes big enough for its wide nodes to matter: 4-wide (SSE2, single rays) and 8-wide
// (AVX2, packets of coherent rays and single rays otherwise), each on random, camera and
// one-octant random rays, and bit for bit (t, u, v, prim).
TEST(CpuAccel, MatchesSharedTraversal) {
  Scene big = generate_scene("gen:sphere:100000");
  auto soup = test::random_soup(20000, 4, glm::vec3(0, 1.2f, 0), 3.0f, true);
  for (auto& t : soup) {
    t.id = std::uint32_t(big.triangles.size());
    big.triangles.push_back(t);
  }
  glm::vec3 far(1e5f, 1e5f, -1e5f);
  for (const Scene& scene :
       {big, test::scene_of(concat(test::to_triangles(test::icosphere(5, 10.0f, far)),
                                   test::random_soup(5000, 6, far, 25.0f, true)))}) {
    PreparedScene p = prepare_scene(scene, Accel::bvh);
    Rays rays = random_rays(scene.bounds, 100000, 5);
    Rays cam = camera_rays(scene, p, 320, 320);
    // Random rays all in one octant: the packet path takes every group of them (it packs
    // same-octant neighbours), with lanes that go their own ways through the tree.
    Rays octant = random_rays(scene.bounds, 100000, 6);
    for (auto& r : octant.closest) r.dir = glm::abs(r.dir);
    for (auto& s : octant.shadow) s.dir = glm::abs(s.dir);
    const Rays* sets[3] = {&rays, &cam, &octant};
    Answers ref[3] = {trace(p, rays), trace(p, cam), trace(p, octant)};
    // Every SIMD path: SSE2 (4-wide) always, AVX2 (8-wide) and AVX-512 (16-ray packets) where
    // the CPU has them.
    for (int width : {4, 8, 16}) {
      if (width == 8 && !cpu::cpu_has_avx2()) continue;
      if (width == 16 && !cpu::cpu_has_avx512()) continue;
      cpu::CpuAccel accel = cpu::build_cpu_accel(p, width);
      ASSERT_EQ(accel.width(), width);
      for (int k = 0; k < 3; ++k) {
        const Rays* r = sets[k];
        std::size_t hits = 0, blocked = 0;
        Answers a = trace(p, *r, &accel);
        EXPECT_EQ(compare(p, ref[k], p, a, hits, blocked), 0u) << "width " << width;
        EXPECT_GT(hits, r->closest.size() / 20);
        EXPECT_GT(blocked, 0u);
        // Bit-identical, not just within tolerance: u, v and t are the same floats.
        std::size_t differ = 0;
        for (std::size_t i = 0; i < a.hits.size(); ++i)
          differ += std::memcmp(&a.hits[i], &ref[k].hits[i], sizeof(gpu::HitItem)) != 0;
        EXPECT_EQ(differ, 0u) << "width " << width;
      }
    }
  }
}

}  // namespace
}  // namespace raio
