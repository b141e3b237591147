#include "meshes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <random>
#include <utility>

namespace raio::test {

IndexedMesh icosphere(int subdivisions, float radius, glm::vec3 center) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<glm::vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                              {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                              {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p = glm::normalize(p);
  std::vector<glm::uvec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                               {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                               {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                               {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    // One midpoint vertex per edge, shared by both faces of the edge.
    std::map<std::pair<unsigned, unsigned>, unsigned> mid;
    auto midpoint = [&](unsigned a, unsigned b) {
      std::pair<unsigned, unsigned> key(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(glm::normalize(v[a] + v[b]));
      unsigned id = unsigned(v.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<glm::uvec3> next;
    next.reserve(f.size() * 4);
    for (auto tri : f) {
      unsigned a = midpoint(tri.x, tri.y), b = midpoint(tri.y, tri.z), c = midpoint(tri.z, tri.x);
      next.push_back({tri.x, a, c});
      next.push_back({tri.y, b, a});
      next.push_back({tri.z, c, b});
      next.push_back({a, b, c});
    }
    f = std::move(next);
  }
  IndexedMesh m;
  for (auto& p : v) m.vertices.push_back(center + radius * p);
  m.faces = std::move(f);
  return m;
}

IndexedMesh tessellated_cube(int n, float half_size, glm::vec3 center) {
  IndexedMesh m;
  // Vertices are keyed by their integer lattice position, so an edge shared by two faces of
  // the cube uses the same vertex indices (and bits) in both.
  std::map<std::tuple<int, int, int>, unsigned> ids;
  auto vertex = [&](glm::ivec3 q) {
    auto key = std::make_tuple(q.x, q.y, q.z);
    auto it = ids.find(key);
    if (it != ids.end()) return it->second;
    glm::vec3 p = center + half_size * (glm::vec3(q) * (2.0f / float(n)) - 1.0f);
    m.vertices.push_back(p);
    unsigned id = unsigned(m.vertices.size() - 1);
    ids.emplace(key, id);
    return id;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      int u = (axis + 1) % 3, w = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto at = [&](int a, int b) {
            glm::ivec3 q(0);
            q[axis] = side * n;
            q[u] = a;
            q[w] = b;
            return vertex(q);
          };
          unsigned p00 = at(i, j), p10 = at(i + 1, j), p11 = at(i + 1, j + 1), p01 = at(i, j + 1);
          // Outward winding: u x w points along +axis.
          if (side == 1) {
            m.faces.push_back({p00, p10, p11});
            m.faces.push_back({p00, p11, p01});
          } else {
            m.faces.push_back({p00, p11, p10});
            m.faces.push_back({p00, p01, p11});
          }
        }
    }
  return m;
}

std::vector<gpu::Triangle> to_triangles(const IndexedMesh& mesh, std::uint32_t first_id) {
  std::vector<gpu::Triangle> out;
  out.reserve(mesh.faces.size());
  for (auto f : mesh.faces) {
    gpu::Triangle t{};
    t.v0 = mesh.vertices[f.x];
    t.v1 = mesh.vertices[f.y];
    t.v2 = mesh.vertices[f.z];
    t.id = first_id + std::uint32_t(out.size());
    out.push_back(t);
  }
  return out;
}

std::vector<gpu::Triangle> random_soup(std::size_t n, std::uint32_t seed, glm::vec3 center,
                                       float extent, bool nasty) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::uniform_int_distribution<int> kind(0, 99);
  auto rnd = [&] { return glm::vec3(u(rng), u(rng), u(rng)); };
  std::vector<gpu::Triangle> out;
  out.reserve(n);
  float size = extent / 20.0f;
  for (std::size_t i = 0; i < n; ++i) {
    gpu::Triangle t{};
    glm::vec3 c = center + extent * rnd();
    t.v0 = c + size * rnd();
    t.v1 = c + size * rnd();
    t.v2 = c + size * rnd();
    int k = nasty ? kind(rng) : 99;
    if (k < 2) {
      t.v1 = t.v0;  // a point
      t.v2 = t.v0;
    } else if (k < 5) {
      t.v2 = t.v0 + 0.5f * (t.v1 - t.v0);  // a sliver on a line
    } else if (k < 10 && !out.empty()) {
      t = out[std::uniform_int_distribution<std::size_t>(0, out.size() - 1)(rng)];  // duplicate
    } else if (k < 15) {
      int a = k % 3;
      t.v1[a] = t.v0[a];
      t.v2[a] = t.v0[a];
    }
    t.id = std::uint32_t(i);
    out.push_back(t);
  }
  return out;
}

Scene scene_of(std::vector<gpu::Triangle> triangles) {
  Scene s;
  s.source = "test";
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    triangles[i].id = std::uint32_t(i);
    s.bounds.extend(triangles[i].v0);
    s.bounds.extend(triangles[i].v1);
    s.bounds.extend(triangles[i].v2);
  }
  s.triangles = std::move(triangles);
  s.materials.push_back(default_material());
  return s;
}

}  // namespace raio::test
