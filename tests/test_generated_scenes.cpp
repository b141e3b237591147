// gen:terrain:N, the benchmarks' two-light heightfield: the triangle count its grid formula
// gives, a closed surface over its square (a downward ray anywhere inside hits it, through the
// list and the BVH alike, also exactly at grid vertices and edge midpoints), every triangle
// facing up, one light high above and one grazing the hills, the same triangles every time
// (pinned by a hash of their bits, so benchmark figures of different sessions race the same
// scene), and one-line errors for bad specs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "cpu/cpu_intersect.h"
#include "engine/error.h"
#include "engine/prepared_scene.h"
#include "kernels/shared/traverse.h"
#include "scenes/generated_scenes.h"

namespace raio {
namespace {

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

TEST(GeneratedTerrain, CountFacingAndLights) {
  for (std::uint64_t n : {8ull, 2000ull, 100000ull}) {
    Scene s = generate_scene("gen:terrain:" + std::to_string(n));
    // k x k quads, k = round(sqrt(n / 2)), two triangles each, none dropped.
    auto k = std::uint64_t(std::llround(std::sqrt(double(n) / 2.0)));
    if (k < 2) k = 2;
    EXPECT_EQ(s.triangles.size(), 2 * k * k) << n;
    EXPECT_EQ(s.dropped_degenerate + s.dropped_nonfinite, 0u);
    for (const auto& t : s.triangles) {
      glm::vec3 ng = glm::cross(t.v1 - t.v0, t.v2 - t.v0);
      ASSERT_GT(ng.y, 0.0f) << "triangle " << t.id << " faces down";
    }
    ASSERT_EQ(s.lights.size(), 2u);
    ASSERT_EQ(s.cameras.size(), 1u);
    const glm::vec3 c = s.bounds.center();
    auto elevation = [&](const gpu::Light& l) {
      glm::vec3 d = l.position - c;
      return std::atan2(d.y, std::hypot(d.x, d.z)) * 180.0f / 3.14159265f;
    };
    EXPECT_GT(elevation(s.lights[0]), 30.0f);  // high
    EXPECT_LT(elevation(s.lights[1]), 6.0f);   // low: grazing the terrain from its edge
    EXPECT_GT(s.lights[1].position.y, s.bounds.lo.y);
    // The low light stands beyond the terrain, so every shadow ray towards it crosses hills.
    EXPECT_LT(s.lights[1].position.x, s.bounds.lo.x);
  }
}

TEST(GeneratedTerrain, SameTrianglesEveryTime) {
  Scene a = generate_scene("gen:terrain:2000"), b = generate_scene("gen:terrain:2000");
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  EXPECT_EQ(std::memcmp(a.triangles.data(), b.triangles.data(), a.triangles.size() * sizeof(gpu::Triangle)), 0);
  // Heights come from an integer lattice hash, floor and fabs only (no libm transcendental),
  // so these bits are the same on every machine; recorded when the scene was added.
  std::uint64_t h = fnv1a(a.triangles.data(), a.triangles.size() * sizeof(gpu::Triangle));
  EXPECT_EQ(h, 0x0b51680606bbb6e7ull) << std::hex << h;
}

TEST(GeneratedTerrain, ClosedOverItsSquare) {
  Scene s = generate_scene("gen:terrain:5000");
  for (Accel accel : {Accel::list, Accel::bvh}) {
    PreparedScene p = prepare_scene(s, accel);
    gpu::SceneView v;
    v.triangles = p.triangles.data();
    v.nodes = p.nodes.empty() ? nullptr : p.nodes.data();
    v.materials = p.materials.data();
    gpu::FrameParams fp{};
    fp.triangle_count = std::uint32_t(p.triangles.size());
    fp.flags = p.uses_bvh ? gpu::RAIO_FLAG_USE_BVH : 0u;
    std::vector<gpu::RayItem> rays;
    // Every vertex and edge midpoint of the grid (the places a non-watertight mesh leaks), and
    // points between, from above, straight down.
    const int k = 50, m = 2 * k;
    const float half = 10.0f;
    for (int j = 1; j < m; ++j)
      for (int i = 1; i < m; ++i) {
        gpu::RayItem r{};
        r.origin = {-half + 2.0f * half * float(i) / float(m), s.bounds.hi.y + 1.0f,
                    -half + 2.0f * half * float(j) / float(m)};
        r.dir = {0.0f, -1.0f, 0.0f};
        r.tmax = gpu::RAIO_FAR;
        rays.push_back(r);
      }
    std::vector<gpu::HitItem> hits(rays.size());
    cpu::intersect_batch(v, fp, rays.data(), hits.data(), hits.size());
    std::size_t missed = 0;
    for (const auto& h : hits) missed += h.prim == gpu::RAIO_NO_HIT;
    EXPECT_EQ(missed, 0u) << (accel == Accel::bvh ? "bvh" : "list");
  }
}

TEST(GeneratedTerrain, RejectsBadSpecs) {
  for (const char* bad : {"gen:terrain:", "gen:terrain:7", "gen:terrain:1e5", "gen:terrain:60000000",
                          "gen:terrain:-3", "gen:terrains:100"})
    EXPECT_THROW(generate_scene(bad), Error) << bad;
  try {
    generate_scene("gen:volcano:100");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("terrain"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace raio
