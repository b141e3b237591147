// Every shipped scene, and scenes built the way the loader tests build theirs (strips, fans,
// each index type, sparse and interleaved accessors, negative scale, orthographic cameras,
// every light type), render on both backends and agree (tests/support/cross_backend.h).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "engine/gltf_loader.h"
#include "support/cross_backend.h"
#include "support/gltf_writer.h"

using namespace raio;
using raio::test::GltfWriter;
using nlohmann::json;

namespace {

RenderSettings small(std::uint32_t spp = 1) {
  RenderSettings s;
  s.width = 96;
  s.height = 72;
  s.spp = spp;
  s.aov = true;
  return s;
}

Scene load(const GltfWriter& w, const std::string& name) { return load_gltf_text(w.gltf_text(), name, {}); }

// A ground quad (u8 indices) under a fan, a strip (u16) and an interleaved, u32-indexed mesh
// with normals mirrored by a negative scale; a sparse accessor lifts one ground vertex.
GltfWriter geometry_zoo() {
  GltfWriter w;
  std::vector<glm::vec3> ground = {{-3, 0, -3}, {3, 0, -3}, {3, 0, 3}, {-3, 0, 3}};
  int gpos = w.add_vec3(ground);
  json gprim = GltfWriter::primitive(gpos, 4, w.add_indices({0, 2, 1, 0, 3, 2}, raio::test::kUByte));
  // Sparse: vertex 1 moves up a little (replacing the ground's far-right corner).
  const std::vector<std::uint8_t> sparse_idx = {1, 0, 0, 0};
  const std::vector<glm::vec3> sparse_val = {{3, 0.2f, -3}};
  int iv = w.add_view(sparse_idx.data(), sparse_idx.size());
  int vv = w.add_view(sparse_val.data(), sizeof(glm::vec3));
  w.doc()["accessors"][std::size_t(gpos)]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", iv}, {"componentType", raio::test::kUByte}}},
      {"values", {{"bufferView", vv}}}};
  int gmat = w.add_material({{"pbrMetallicRoughness", {{"baseColorFactor", {0.7, 0.7, 0.7, 1}}, {"metallicFactor", 0}}}});
  gprim["material"] = gmat;

  std::vector<glm::vec3> fan = {{0, 1, 0}, {0.8f, 0.5f, 0}, {0.5f, 0.5f, 0.8f}, {-0.5f, 0.5f, 0.8f}, {-0.8f, 0.5f, 0}};
  json fprim = GltfWriter::primitive(w.add_vec3(fan), 6);
  fprim["material"] = w.add_material({{"pbrMetallicRoughness", {{"baseColorFactor", {0.9, 0.3, 0.1, 1}},
                                                                 {"metallicFactor", 1.0}, {"roughnessFactor", 0.0}}}});
  std::vector<glm::vec3> strip = {{-2, 0, 1}, {-2, 1, 1}, {-1, 0, 1.2f}, {-1, 1, 1.2f}, {0, 0, 1}, {0, 1, 1}};
  json sprim = GltfWriter::primitive(w.add_vec3(strip), 5, w.add_indices({0, 2, 1, 3, 4, 5}, raio::test::kUShort));
  sprim["material"] = gmat;

  // Interleaved position + normal (stride 24) of a tent, indexed with u32.
  std::vector<float> inter;
  const glm::vec3 tp[4] = {{1, 0, 0}, {2, 0, 0}, {1.5f, 0.8f, 0.3f}, {1.5f, 0, 0.8f}};
  for (const auto& p : tp) {
    const glm::vec3 n = glm::normalize(p - glm::vec3(1.5f, 0.2f, 0.3f));
    inter.insert(inter.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
  }
  int view = w.add_view(inter.data(), inter.size() * sizeof(float), 24);
  int ipos = w.add_accessor(view, raio::test::kFloat, 4, "VEC3", 0);
  int inrm = w.add_accessor(view, raio::test::kFloat, 4, "VEC3", 12);
  w.doc()["accessors"][std::size_t(ipos)]["min"] = {1, 0, 0};
  w.doc()["accessors"][std::size_t(ipos)]["max"] = {2, 0.8, 0.8};
  json tprim = GltfWriter::primitive(ipos, 4, w.add_indices({0, 1, 2, 1, 3, 2, 3, 0, 2}, raio::test::kUInt));
  tprim["attributes"]["NORMAL"] = inrm;

  json m1 = {{"primitives", json::array({gprim, fprim, sprim})}};
  w.doc()["meshes"].push_back(m1);
  w.add_node({{"mesh", int(w.doc()["meshes"].size()) - 1}});
  int tent = w.add_mesh(json::array({tprim}));
  w.add_node({{"mesh", tent}, {"scale", {-1, 1, 1}}});  // mirrored: winding must flip
  return w;
}

}  // namespace

TEST(ScenesCrossBackend, EveryShippedScene) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(RAIO_SOURCE_DIR) + "/scenes")) {
    if (e.path().extension() != ".gltf" && e.path().extension() != ".glb") continue;
    test::expect_backends_agree(e.path().filename().string(), load_gltf_file(e.path()), small(2));
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST(ScenesCrossBackend, MirrorBouncesAgree) {
  RenderSettings s = small(2);
  s.depth = 5;
  test::expect_backends_agree("mirror_room depth 5",
                              load_gltf_file(std::string(RAIO_SOURCE_DIR) + "/scenes/mirror_room.gltf"), s);
}

TEST(ScenesCrossBackend, LoaderGeometryZooPerspectiveAutoFramed) {
  GltfWriter w = geometry_zoo();
  Scene s = load(w, "zoo.gltf");
  EXPECT_FALSE(s.normals.empty());
  test::expect_backends_agree("zoo", s, small(2));
}

TEST(ScenesCrossBackend, OrthographicCameraAndEveryLightType) {
  GltfWriter w = geometry_zoo();
  int cam = w.add_camera({{"type", "orthographic"}, {"orthographic", {{"xmag", 3}, {"ymag", 2.25}, {"znear", 0}, {"zfar", 50}}}});
  // Looking down -Y from above: rotation -90 degrees about X takes local -Z to world -Y.
  const float h = std::sqrt(0.5f);
  w.add_node({{"camera", cam}, {"translation", {0, 8, 0}}, {"rotation", {-h, 0, 0, h}}});
  auto ext = [](int l) { return json{{"KHR_lights_punctual", {{"light", l}}}}; };
  int point = w.add_light({{"type", "point"}, {"intensity", 8}, {"range", 5}, {"color", {1, 0.9, 0.8}}});
  int spot = w.add_light({{"type", "spot"}, {"intensity", 12}, {"spot", {{"innerConeAngle", 0.3}, {"outerConeAngle", 0.6}}}});
  int sun = w.add_light({{"type", "directional"}, {"intensity", 0.5}});
  w.add_node({{"translation", {1, 2, 1}}, {"extensions", ext(point)}});
  w.add_node({{"translation", {-1, 3, 0}}, {"rotation", {-h, 0, 0, h}}, {"extensions", ext(spot)}});
  w.add_node({{"rotation", {-0.3, 0.2, 0, 0.93}}, {"extensions", ext(sun)}});
  Scene s = load(w, "zoo-ortho.gltf");
  ASSERT_EQ(s.lights.size(), 3u);
  RenderSettings rs = small(1);
  rs.accel = Accel::list;
  test::expect_backends_agree("zoo ortho, list", s, rs);
  rs.accel = Accel::bvh;
  rs.method = IntersectMethod::mt_epsilon;
  test::expect_backends_agree("zoo ortho, bvh, mt-epsilon", s, rs);
}
