// Writes the scene `raio render` would draw, as another renderer needs it: the triangles
// (one binary PLY per material, in world space, vertex normals where the scene has them),
// and scene.json with the camera (Raio's pinhole: eye, p0, du, dv, and the look-at form),
// the lights and the materials, all as the renderer resolves them (auto-framed camera and
// default light included). tools/bench_mitsuba.py reads it to race Mitsuba 3 on the same frame.
//
//   export_scene SCENE --width W --height H -o DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/error.h"
#include "engine/renderer.h"
#include "scenes/scene_source.h"

using namespace raio;

namespace {

nlohmann::json vec(const glm::vec3& v) { return {v.x, v.y, v.z}; }

// Triangles of one material as a binary little-endian PLY, three unshared vertices each
// (exact copies of the renderer's, so both trace the same surface).
void write_ply(const std::filesystem::path& path, const PreparedScene& p, std::uint32_t material) {
  std::vector<const gpu::Triangle*> tris;
  for (const auto& t : p.triangles)
    if (t.material == material) tris.push_back(&t);
  const bool normals = !p.normals.empty();
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(path.string(), "cannot write");
  f << "ply\nformat binary_little_endian 1.0\nelement vertex " << 3 * tris.size()
    << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) f << "property float nx\nproperty float ny\nproperty float nz\n";
  f << "element face " << tris.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const gpu::Triangle* t : tris) {
    const glm::vec3 v[3] = {t->v0, t->v1, t->v2};
    for (int k = 0; k < 3; ++k) {
      f.write(reinterpret_cast<const char*>(&v[k]), 12);
      if (normals) {
        const gpu::TriangleNormals& n = p.normals[t->id];
        const glm::vec3 nk = k == 0 ? n.n0 : k == 1 ? n.n1 : n.n2;
        f.write(reinterpret_cast<const char*>(&nk), 12);
      }
    }
  }
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const unsigned char three = 3;
    const std::int32_t idx[3] = {std::int32_t(3 * i), std::int32_t(3 * i + 1), std::int32_t(3 * i + 2)};
    f.write(reinterpret_cast<const char*>(&three), 1);
    f.write(reinterpret_cast<const char*>(idx), 12);
  }
  if (!f) throw Error(path.string(), "write failed");
}

int run(int argc, char** argv) {
  std::string spec, out;
  RenderSettings settings;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) throw Error(a, "needs a value");
      return std::string(argv[++i]);
    };
    if (a == "--width") settings.width = std::uint32_t(std::stoul(next()));
    else if (a == "--height") settings.height = std::uint32_t(std::stoul(next()));
    else if (a == "-o" || a == "--out") out = next();
    else if (a == "--help" || a == "-h") {
      std::printf("export_scene SCENE --width W --height H -o DIR\n"
                  "  writes DIR/scene.json and DIR/mesh_<material>.ply: the frame raio render draws\n");
      return 0;
    } else if (spec.empty()) spec = a;
    else throw Error(a, "unexpected argument");
  }
  if (spec.empty() || out.empty()) throw Error("export_scene", "usage: export_scene SCENE --width W --height H -o DIR");
  Scene scene = load_scene_spec(spec);
  settings.accel = Accel::list;  // no BVH needed: only the triangles and their materials
  RenderJob job = make_render_job(scene, settings);
  const PreparedScene& p = job.prepared;
  std::filesystem::create_directories(out);
  nlohmann::json j;
  j["source"] = spec;
  j["width"] = settings.width;
  j["height"] = settings.height;
  const gpu::Camera& c = job.camera;
  if (c.projection != gpu::RAIO_CAMERA_PERSPECTIVE) throw Error(spec, "only perspective cameras are exported");
  // Pixel (x, y) looks through p0 + du x + dv y; the image plane lies at distance 1 along
  // forward, so the vertical field of view is 2 atan(|dv| H / 2).
  const float half_h = 0.5f * glm::length(c.dv) * float(settings.height);
  j["camera"] = {{"eye", vec(c.eye)},
                 {"p0", vec(c.p0)},
                 {"du", vec(c.du)},
                 {"dv", vec(c.dv)},
                 {"forward", vec(c.forward)},
                 {"up", vec(-glm::normalize(c.dv))},
                 {"yfov_degrees", 2.0 * std::atan(double(half_h)) * 180.0 / 3.14159265358979}};
  for (const auto& l : p.lights) {
    const char* type = l.type == gpu::RAIO_LIGHT_POINT ? "point" : l.type == gpu::RAIO_LIGHT_SPOT ? "spot" : "directional";
    j["lights"].push_back({{"type", type},
                           {"position", vec(l.position)},
                           {"direction", vec(l.direction)},
                           {"intensity", vec(l.intensity)},
                           {"range", l.range}});
  }
  std::vector<std::size_t> count(p.materials.size(), 0);
  for (const auto& t : p.triangles) ++count[t.material];
  for (std::uint32_t m = 0; m < p.materials.size(); ++m) {
    const gpu::Material& mat = p.materials[m];
    nlohmann::json jm = {{"diffuse", vec(mat.diffuse)},
                         {"specular", vec(mat.specular)},
                         {"shininess", mat.shininess},
                         {"mirror", vec(mat.mirror)},
                         {"triangles", count[m]}};
    if (count[m] > 0) {
      std::string name = "mesh_" + std::to_string(m) + ".ply";
      write_ply(std::filesystem::path(out) / name, p, m);
      jm["ply"] = name;
    }
    j["materials"].push_back(jm);
  }
  j["triangles"] = p.triangles.size();
  j["vertex_normals"] = !p.normals.empty();
  std::ofstream f(std::filesystem::path(out) / "scene.json");
  f << j.dump(2) << "\n";
  if (!f) throw Error(out, "cannot write scene.json");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "export_scene: %s\n", e.what());
    return 1;
  }
}
