// Watertightness: rays aimed exactly at the shared vertices and edge midpoints of closed meshes
// must all hit, through the list and the BVH, with the watertight test (Woop et al. 2013).
// Expectations are geometric: a ray from inside a closed convex mesh hits it exactly once, at
// the aimed point; a ray from outside aimed at a point of the surface hits at or before it.
// The paper's Moller-Trumbore with absolute EPSILON is run on the same rays and its misses are
// counted and printed: on a small mesh (every determinant below EPSILON) it misses them all.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "cpu/cpu_intersect.h"
#include "engine/prepared_scene.h"
#include "kernels/shared/traverse.h"
#include "support/meshes.h"

namespace raio {
namespace {

struct Aim {
  glm::vec3 origin;
  glm::vec3 target;
  bool inside;
};

// Vertices and float edge midpoints of the mesh, from an interior point (off-centre so rays do
// not line up with the mesh's symmetry) and from outside points around it.
std::vector<Aim> aims(const test::IndexedMesh& m, glm::vec3 center, float radius) {
  std::vector<glm::vec3> targets = m.vertices;
  std::set<std::pair<unsigned, unsigned>> edges;
  for (auto f : m.faces)
    for (int k = 0; k < 3; ++k) {
      unsigned a = f[k], b = f[(k + 1) % 3];
      if (edges.insert({std::min(a, b), std::max(a, b)}).second)
        targets.push_back(0.5f * (m.vertices[a] + m.vertices[b]));
    }
  std::vector<Aim> out;
  glm::vec3 inner = center + radius * glm::vec3(0.013f, -0.021f, 0.034f);
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    out.push_back({inner, targets[i], true});
    // From outside, along the outward radial direction through the target (jittered): every
    // face around the target faces the origin, so the target is in view, not on a silhouette
    // where a rounded direction may legitimately pass beside the mesh.
    glm::vec3 jitter = 0.1f * radius * glm::vec3(g(rng), g(rng), g(rng));
    glm::vec3 far = targets[i] + 2.0f * radius * glm::normalize(targets[i] - center) + jitter;
    out.push_back({far, targets[i], false});
  }
  return out;
}

struct Counts {
  std::size_t rays = 0, misses = 0, wrong_t = 0;
};

Counts shoot(const PreparedScene& p, const std::vector<Aim>& aim, bool mt_epsilon) {
  gpu::SceneView v;
  v.triangles = p.triangles.data();
  v.nodes = p.nodes.empty() ? nullptr : p.nodes.data();
  gpu::FrameParams fp{};
  fp.triangle_count = std::uint32_t(p.triangles.size());
  fp.node_count = std::uint32_t(p.nodes.size());
  fp.flags = (p.uses_bvh ? gpu::RAIO_FLAG_USE_BVH : 0u) | (mt_epsilon ? gpu::RAIO_FLAG_MT_EPSILON : 0u);
  std::vector<gpu::RayItem> rays(aim.size());
  for (std::size_t i = 0; i < aim.size(); ++i) {
    rays[i] = gpu::RayItem{};
    rays[i].origin = aim[i].origin;
    rays[i].dir = glm::normalize(aim[i].target - aim[i].origin);
    rays[i].tmax = gpu::RAIO_FAR;
  }
  std::vector<gpu::HitItem> hits(rays.size());
  cpu::intersect_batch(v, fp, rays.data(), hits.data(), hits.size());
  Counts c;
  c.rays = rays.size();
  for (std::size_t i = 0; i < hits.size(); ++i) {
    float dist = glm::length(aim[i].target - aim[i].origin);
    if (hits[i].prim == gpu::RAIO_NO_HIT) {
      if (c.misses++ < 3 && !mt_epsilon)
        std::printf("miss: inside %d origin %.9g %.9g %.9g target %.9g %.9g %.9g\n", int(aim[i].inside), aim[i].origin.x, aim[i].origin.y, aim[i].origin.z, aim[i].target.x, aim[i].target.y, aim[i].target.z);
      continue;
    }
    // A convex mesh is hit first at the aimed point, from inside and from a point in front.
    if (!(std::abs(hits[i].t - dist) <= 1e-4f * dist)) {
      if (c.wrong_t++ < 3 && !mt_epsilon)
        std::printf("wrong t %.9g expected %.9g, inside %d\n", hits[i].t, dist, int(aim[i].inside));
    }
  }
  return c;
}

void check_mesh(const std::string& name, const test::IndexedMesh& m, glm::vec3 center, float radius,
                bool expect_mt_misses) {
  Scene scene = test::scene_of(test::to_triangles(m));
  std::vector<Aim> aim = aims(m, center, radius);
  std::size_t mt_misses = 0;
  for (Accel accel : {Accel::list, Accel::bvh}) {
    PreparedScene p = prepare_scene(scene, accel);
    Counts w = shoot(p, aim, false);
    EXPECT_EQ(w.misses, 0u) << name << (p.uses_bvh ? " bvh" : " list");
    EXPECT_EQ(w.wrong_t, 0u) << name << (p.uses_bvh ? " bvh" : " list");
    Counts mt = shoot(p, aim, true);
    std::printf("%-28s %-4s %zu rays at vertices/edges: watertight misses %zu, mt-epsilon misses %zu\n",
                name.c_str(), p.uses_bvh ? "bvh" : "list", w.rays, w.misses, mt.misses);
    // The method is chosen per ray, not per structure: both structures miss the same rays.
    if (accel == Accel::list) {
      mt_misses = mt.misses;
    } else {
      EXPECT_EQ(mt.misses, mt_misses) << name;
    }
  }
  if (expect_mt_misses) {
    EXPECT_GT(mt_misses, 0u) << name;
  }
}

TEST(Watertight, IcosphereVerticesAndEdges) {
  check_mesh("icosphere(4) r=1", test::icosphere(4, 1.0f, glm::vec3(0.3f, -0.2f, 0.1f)),
             glm::vec3(0.3f, -0.2f, 0.1f), 1.0f, false);
}

TEST(Watertight, TessellatedCubeVerticesAndEdges) {
  check_mesh("cube 12x12 half=1", test::tessellated_cube(12, 1.0f, glm::vec3(0.0f)), glm::vec3(0.0f), 1.0f,
             false);
}

TEST(Watertight, FarFromOrigin) {
  glm::vec3 c(1e4f, -2e4f, 5e3f);
  check_mesh("icosphere(3) r=50 at 1e4", test::icosphere(3, 50.0f, c), c, 50.0f, false);
}

TEST(Watertight, SmallMeshDefeatsMtEpsilon) {
  // Edges of about 0.003: every determinant is far below the paper's EPSILON = 0.001.
  check_mesh("icosphere(4) r=0.05", test::icosphere(4, 0.05f, glm::vec3(0.0f)), glm::vec3(0.0f), 0.05f,
             true);
}

}  // namespace
}  // namespace raio
