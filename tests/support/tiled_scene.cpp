#include "tiled_scene.h"

namespace raio::test {

Scene tiled(const Scene& s, glm::ivec3 counts, glm::vec3 step) {
  Scene out = s;
  out.triangles.clear();
  out.normals.clear();
  out.uvs.clear();
  out.colors.clear();
  out.tangents.clear();
  out.cameras.clear();
  out.bounds = Bounds{};
  for (int k = 0; k < counts.z; ++k)
    for (int j = 0; j < counts.y; ++j)
      for (int i = 0; i < counts.x; ++i) {
        const glm::vec3 d = glm::vec3(float(i), float(j), float(k)) * step;
        for (const gpu::Triangle& t0 : s.triangles) {
          gpu::Triangle t = t0;
          t.id = std::uint32_t(out.triangles.size());
          t.v0 += d;
          t.v1 += d;
          t.v2 += d;
          for (const glm::vec3& v : {t.v0, t.v1, t.v2}) out.bounds.extend(v);
          out.triangles.push_back(t);
          if (!s.normals.empty()) out.normals.push_back(s.normals[t0.id]);
          if (!s.uvs.empty()) out.uvs.push_back(s.uvs[t0.id]);
          if (!s.colors.empty()) out.colors.push_back(s.colors[t0.id]);
          if (!s.tangents.empty()) out.tangents.push_back(s.tangents[t0.id]);
        }
      }
  return out;
}

}  // namespace raio::test
