// The glTF loader against small files generated here. Every expectation is computed by hand
// from the glTF 2.0 specification (vertex order of each mode, node transform T*R*S, light
// direction = node -Z) or from the formulas in docs/materials.md, never by the loader itself.
#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "builtin_scenes.h"
#include "engine/error.h"
#include "engine/gltf_loader.h"
#include "support/gltf_writer.h"

using raio::Scene;
using raio::test::GltfWriter;
using raio::test::kUByte;
using raio::test::kUInt;
using raio::test::kUShort;
using nlohmann::json;

namespace {

constexpr float kTol = 1e-6f;

Scene load(const GltfWriter& w, const std::string& name = "test.gltf") {
  return raio::load_gltf_text(w.gltf_text(), name, {});
}

::testing::AssertionResult near(const glm::vec3& got, const glm::vec3& want, float tol = kTol) {
  if (glm::all(glm::lessThanEqual(glm::abs(got - want), glm::vec3(tol))))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got (" << got.x << ", " << got.y << ", " << got.z
                                       << "), want (" << want.x << ", " << want.y << ", "
                                       << want.z << ")";
}

void expect_triangle(const Scene& s, std::size_t i, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  ASSERT_LT(i, s.triangles.size());
  EXPECT_EQ(s.triangles[i].id, i);
  EXPECT_TRUE(near(s.triangles[i].v0, a)) << "triangle " << i << " v0";
  EXPECT_TRUE(near(s.triangles[i].v1, b)) << "triangle " << i << " v1";
  EXPECT_TRUE(near(s.triangles[i].v2, c)) << "triangle " << i << " v2";
}

glm::vec3 geometric_normal(const raio::gpu::Triangle& t) {
  return glm::normalize(glm::cross(t.v1 - t.v0, t.v2 - t.v0));
}

// One mesh, one root node, one primitive: the usual shape of a test file.
void single_primitive(GltfWriter& w, const json& prim, const json& node = json::object()) {
  json n = node;
  n["mesh"] = w.add_mesh(json::array({prim}));
  w.add_node(n);
}

const std::vector<glm::vec3> kQuad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

}  // namespace

TEST(GltfLoader, TrianglesNonIndexed) {
  GltfWriter w;
  std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 1}, {3, 0, 1}, {2, 1, 1}};
  single_primitive(w, GltfWriter::primitive(w.add_vec3(p)));
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 2u);
  expect_triangle(s, 0, p[0], p[1], p[2]);
  expect_triangle(s, 1, p[3], p[4], p[5]);
  EXPECT_TRUE(s.normals.empty());
  EXPECT_EQ(s.source, "test.gltf");
}

class IndexTypes : public ::testing::TestWithParam<int> {};

TEST_P(IndexTypes, IndexedQuad) {
  GltfWriter w;
  int pos = w.add_vec3(kQuad);
  int idx = w.add_indices({0, 1, 2, 0, 2, 3}, GetParam());
  single_primitive(w, GltfWriter::primitive(pos, 4, idx));
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 2u);
  expect_triangle(s, 0, kQuad[0], kQuad[1], kQuad[2]);
  expect_triangle(s, 1, kQuad[0], kQuad[2], kQuad[3]);
}
INSTANTIATE_TEST_SUITE_P(U8U16U32, IndexTypes, ::testing::Values(kUByte, kUShort, kUInt));

TEST(GltfLoader, TriangleStripKeepsWindingOnOddTriangles) {
  // glTF 2.0 3.7.2.1: strip triangle i is {v[i], v[i+1+i%2], v[i+2-i%2]}.
  GltfWriter w;
  std::vector<glm::vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}};
  single_primitive(w, GltfWriter::primitive(w.add_vec3(v), 5));
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 3u);
  expect_triangle(s, 0, v[0], v[1], v[2]);
  expect_triangle(s, 1, v[1], v[3], v[2]);
  expect_triangle(s, 2, v[2], v[3], v[4]);
  // This zig-zag lies in z = 0 with counter-clockwise first triangle: all face +z.
  for (const auto& t : s.triangles) EXPECT_TRUE(near(geometric_normal(t), {0, 0, 1}));
}

TEST(GltfLoader, TriangleStripIndexedEvenCount) {
  GltfWriter w;
  int pos = w.add_vec3(kQuad);
  int idx = w.add_indices({0, 1, 3, 2}, kUShort);  // the quad as a 2-triangle strip
  single_primitive(w, GltfWriter::primitive(pos, 5, idx));
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 2u);
  expect_triangle(s, 0, kQuad[0], kQuad[1], kQuad[3]);
  expect_triangle(s, 1, kQuad[1], kQuad[2], kQuad[3]);
  for (const auto& t : s.triangles) EXPECT_TRUE(near(geometric_normal(t), {0, 0, 1}));
}

TEST(GltfLoader, TriangleFan) {
  // Fan triangle i is {v[i+1], v[i+2], v[0]}.
  GltfWriter w;
  std::vector<glm::vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}};
  single_primitive(w, GltfWriter::primitive(w.add_vec3(v), 6));
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 2u);
  expect_triangle(s, 0, v[1], v[2], v[0]);
  expect_triangle(s, 1, v[2], v[3], v[0]);
  for (const auto& t : s.triangles) EXPECT_TRUE(near(geometric_normal(t), {0, 0, 1}));
}

TEST(GltfLoader, PointsAndLinesAreSkippedWithWarning) {
  GltfWriter w;
  int pos = w.add_vec3(kQuad);
  json prims = json::array({GltfWriter::primitive(pos, 0), GltfWriter::primitive(pos, 1),
                            GltfWriter::primitive(pos, 3), GltfWriter::primitive(pos, 6)});
  w.add_node({{"mesh", w.add_mesh(prims)}});
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 2u);  // the fan of 4 vertices only
  expect_triangle(s, 0, kQuad[1], kQuad[2], kQuad[0]);
  int warned = 0;
  for (const auto& msg : s.warnings)
    if (msg.find("POINTS") != std::string::npos || msg.find("LINE") != std::string::npos)
      ++warned;
  EXPECT_EQ(warned, 3);
}

TEST(GltfLoader, SparseAccessorReplacesListedElements) {
  GltfWriter w;
  int pos = w.add_vec3(kQuad);
  std::vector<std::uint16_t> sidx = {1, 3};
  std::vector<glm::vec3> sval = {{5, 0, 0}, {0, 7, 0}};
  int iv = w.add_view(sidx.data(), 4);
  int vv = w.add_view(sval.data(), sizeof(glm::vec3) * 2);
  w.doc()["accessors"][pos]["sparse"] = {
      {"count", 2},
      {"indices", {{"bufferView", iv}, {"componentType", kUShort}}},
      {"values", {{"bufferView", vv}}}};
  int idx = w.add_indices({0, 1, 2, 0, 2, 3}, kUByte);
  single_primitive(w, GltfWriter::primitive(pos, 4, idx));
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 2u);
  expect_triangle(s, 0, {0, 0, 0}, {5, 0, 0}, {1, 1, 0});
  expect_triangle(s, 1, {0, 0, 0}, {1, 1, 0}, {0, 7, 0});
}

TEST(GltfLoader, SparseAccessorWithoutBufferViewStartsFromZeros) {
  GltfWriter w;
  int pos = w.add_accessor(-1, raio::test::kFloat, 3, "VEC3");
  std::vector<std::uint8_t> sidx = {1, 2};
  std::vector<glm::vec3> sval = {{2, 0, 0}, {0, 3, 0}};
  int iv = w.add_view(sidx.data(), 2);
  int vv = w.add_view(sval.data(), sizeof(glm::vec3) * 2);
  w.doc()["accessors"][pos]["sparse"] = {
      {"count", 2},
      {"indices", {{"bufferView", iv}, {"componentType", kUByte}}},
      {"values", {{"bufferView", vv}}}};
  single_primitive(w, GltfWriter::primitive(pos));
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 1u);
  expect_triangle(s, 0, {0, 0, 0}, {2, 0, 0}, {0, 3, 0});
}

TEST(GltfLoader, InterleavedPositionsAndNormals) {
  // Per vertex: 4 bytes padding, position, normal, 4 bytes padding = 32-byte stride.
  struct Vertex {
    float pad0;
    glm::vec3 p, n;
    float pad1;
  };
  std::vector<Vertex> vs = {{9, {0, 0, 0}, {0, 0, 1}, 9},
                            {9, {2, 0, 0}, {0, 1, 0}, 9},
                            {9, {0, 2, 0}, {1, 0, 0}, 9}};
  static_assert(sizeof(Vertex) == 32);
  GltfWriter w;
  int view = w.add_view(vs.data(), vs.size() * sizeof(Vertex), sizeof(Vertex));
  int pos = w.add_accessor(view, raio::test::kFloat, 3, "VEC3", 4);
  int nrm = w.add_accessor(view, raio::test::kFloat, 3, "VEC3", 16);
  json prim = GltfWriter::primitive(pos);
  prim["attributes"]["NORMAL"] = nrm;
  single_primitive(w, prim);
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 1u);
  expect_triangle(s, 0, {0, 0, 0}, {2, 0, 0}, {0, 2, 0});
  ASSERT_EQ(s.normals.size(), 1u);
  EXPECT_TRUE(near(s.normals[0].n0, {0, 0, 1}));
  EXPECT_TRUE(near(s.normals[0].n1, {0, 1, 0}));
  EXPECT_TRUE(near(s.normals[0].n2, {1, 0, 0}));
}

TEST(GltfLoader, MatrixAndTrsGiveTheSameWorldPositions) {
  // T = (1,2,3), R = 90 degrees about +Z, S = (2,1,1). By hand, T*R*S maps
  // (1,0,0) -> (1,4,3), (0,1,0) -> (0,2,3), (0,0,1) -> (1,2,4).
  const float h = std::sqrt(0.5f);
  json trs = {{"translation", {1, 2, 3}}, {"rotation", {0, 0, h, h}}, {"scale", {2, 1, 1}}};
  json matrix = {{"matrix", {0, 2, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1}}};  // columns
  for (const json& node : {trs, matrix}) {
    GltfWriter w;
    single_primitive(w, GltfWriter::primitive(w.add_vec3({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}})),
                     node);
    Scene s = load(w);
    ASSERT_EQ(s.triangles.size(), 1u) << node.dump();
    expect_triangle(s, 0, {1, 4, 3}, {0, 2, 3}, {1, 2, 4});
  }
}

TEST(GltfLoader, HierarchyIsWalkedDepthFirstInWorldSpace) {
  // Scene roots [A, D]; A has children [B, C]. Load order must be A, B, C, D, and B (child of
  // A, translated 10 in x by A and 1 in y by itself) lands at +10 x, +1 y.
  GltfWriter w;
  int tri = w.add_mesh(json::array({GltfWriter::primitive(w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}))}));
  int b = w.add_node({{"mesh", tri}, {"translation", {0, 1, 0}}}, false);
  int c = w.add_node({{"mesh", tri}, {"translation", {0, 2, 0}}}, false);
  w.add_node({{"mesh", tri}, {"translation", {10, 0, 0}}, {"children", {b, c}}});
  w.add_node({{"mesh", tri}, {"translation", {0, 0, 5}}});
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 4u);
  expect_triangle(s, 0, {10, 0, 0}, {11, 0, 0}, {10, 1, 0});
  expect_triangle(s, 1, {10, 1, 0}, {11, 1, 0}, {10, 2, 0});
  expect_triangle(s, 2, {10, 2, 0}, {11, 2, 0}, {10, 3, 0});
  expect_triangle(s, 3, {0, 0, 5}, {1, 0, 5}, {0, 1, 5});
}

TEST(GltfLoader, DefaultSceneIsTheOneLoaded) {
  GltfWriter w;
  int tri = w.add_mesh(json::array({GltfWriter::primitive(w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}))}));
  w.add_node({{"mesh", tri}});                                  // in scene 0
  int other = w.add_node({{"mesh", tri}, {"translation", {0, 0, 7}}}, false);
  w.doc()["scenes"].push_back({{"nodes", {other}}});
  w.doc()["scene"] = 1;
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 1u);
  expect_triangle(s, 0, {0, 0, 7}, {1, 0, 7}, {0, 1, 7});
}

TEST(GltfLoader, WithoutScenesEveryParentlessNodeIsShown) {
  // Roots are nodes 1 and 2 (node 0 is node 2's child); walked in index order: 1, 2, 0.
  GltfWriter w;
  int tri = w.add_mesh(json::array({GltfWriter::primitive(w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}))}));
  w.add_node({{"mesh", tri}, {"translation", {0, 0, 1}}}, false);
  w.add_node({{"mesh", tri}, {"translation", {0, 0, 2}}}, false);
  w.add_node({{"mesh", tri}, {"translation", {0, 0, 3}}, {"children", {0}}}, false);
  w.doc().erase("scenes");
  w.doc().erase("scene");
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 3u);
  EXPECT_FLOAT_EQ(s.triangles[0].v0.z, 2.0f);
  EXPECT_FLOAT_EQ(s.triangles[1].v0.z, 3.0f);
  EXPECT_FLOAT_EQ(s.triangles[2].v0.z, 4.0f);  // child of the node at z = 3
}

TEST(GltfLoader, RequiredLightsExtensionIsSupported) {
  GltfWriter w;
  single_primitive(w, GltfWriter::primitive(w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}})));
  int l = w.add_light({{"type", "point"}, {"intensity", 2}});
  w.add_node({{"extensions", {{"KHR_lights_punctual", {{"light", l}}}}}});
  w.doc()["extensionsRequired"] = {"KHR_lights_punctual"};
  Scene s = load(w);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_TRUE(near(s.lights[0].intensity, {2, 2, 2}));
}

TEST(GltfLoader, NegativeScaleFlipsWindingSoFacingIsKept) {
  // Mirroring x about the plane x = 0 maps a surface facing +z to one still facing +z; the
  // raw mirrored vertex order would face -z, so the loader must swap two vertices.
  GltfWriter w;
  int pos = w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  int nrm = w.add_vec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
  json prim = GltfWriter::primitive(pos);
  prim["attributes"]["NORMAL"] = nrm;
  single_primitive(w, prim, {{"scale", {-1, 1, 1}}});
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 1u);
  expect_triangle(s, 0, {0, 0, 0}, {0, 1, 0}, {-1, 0, 0});
  EXPECT_TRUE(near(geometric_normal(s.triangles[0]), {0, 0, 1}));
  ASSERT_EQ(s.normals.size(), 1u);
  EXPECT_TRUE(near(s.normals[0].n0, {0, 0, 1}));
}

TEST(GltfLoader, NormalsUseInverseTranspose) {
  // Scale (2,1,1): the inverse transpose is diag(1/2,1,1), so the normal (1,1,0)/sqrt2 of the
  // plane x + y = const becomes (1,2,0)/sqrt5, perpendicular to the stretched plane.
  GltfWriter w;
  const float r = std::sqrt(0.5f);
  int pos = w.add_vec3({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  int nrm = w.add_vec3({{r, r, 0}, {r, r, 0}, {r, r, 0}});
  json prim = GltfWriter::primitive(pos);
  prim["attributes"]["NORMAL"] = nrm;
  single_primitive(w, prim, {{"scale", {2, 1, 1}}});
  Scene s = load(w);
  ASSERT_EQ(s.normals.size(), 1u);
  const glm::vec3 want = glm::vec3(1, 2, 0) / std::sqrt(5.0f);
  EXPECT_TRUE(near(s.normals[0].n1, want));
  // Independent check: perpendicular to both in-plane directions of the stretched z-slice.
  const auto& t = s.triangles[0];
  EXPECT_NEAR(glm::dot(s.normals[0].n1, t.v1 - t.v0), 0.0f, 1e-6f);
}

TEST(GltfLoader, PrimitiveWithoutNormalsGetsFaceNormalsWhenOthersHaveThem) {
  GltfWriter w;
  int pos = w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  int nrm = w.add_vec3({{0, 1, 0}, {0, 1, 0}, {0, 1, 0}});
  json with = GltfWriter::primitive(pos);
  with["attributes"]["NORMAL"] = nrm;
  int pos2 = w.add_vec3({{0, 0, 0}, {0, 0, 1}, {1, 0, 0}});  // faces +y
  w.add_node({{"mesh", w.add_mesh(json::array({GltfWriter::primitive(pos2), with}))}});
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 2u);
  ASSERT_EQ(s.normals.size(), 2u);
  EXPECT_TRUE(near(s.normals[0].n0, {0, 1, 0}));  // face normal of the first
  EXPECT_TRUE(near(s.normals[0].n2, {0, 1, 0}));
  EXPECT_TRUE(near(s.normals[1].n1, {0, 1, 0}));  // given normals of the second
}

TEST(GltfLoader, Cameras) {
  GltfWriter w;
  single_primitive(w, GltfWriter::primitive(w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}})));
  int persp = w.add_camera({{"type", "perspective"}, {"name", "p"},
                            {"perspective", {{"yfov", 0.5}, {"aspectRatio", 1.5}, {"znear", 0.1}}}});
  int ortho = w.add_camera({{"type", "orthographic"},
                            {"orthographic", {{"xmag", 2}, {"ymag", 3}, {"znear", 0}, {"zfar", 9}}}});
  const float h = std::sqrt(0.5f);
  w.add_node({{"camera", persp}, {"translation", {0, 0, 5}}});
  // Rotation 90 degrees about +Y: local -Z (the view direction) becomes world -X.
  int child = w.add_node({{"camera", ortho}, {"rotation", {0, h, 0, h}}}, false);
  w.add_node({{"translation", {1, 0, 0}}, {"children", {child}}});
  Scene s = load(w);
  ASSERT_EQ(s.cameras.size(), 2u);
  const auto& p = s.cameras[0];
  EXPECT_EQ(p.projection, raio::CameraDesc::Projection::perspective);
  EXPECT_FLOAT_EQ(p.yfov, 0.5f);
  EXPECT_FLOAT_EQ(p.aspect, 1.5f);
  EXPECT_EQ(p.name, "p");
  EXPECT_TRUE(near(glm::vec3(p.to_world[3]), {0, 0, 5}));
  const auto& o = s.cameras[1];
  EXPECT_EQ(o.projection, raio::CameraDesc::Projection::orthographic);
  EXPECT_FLOAT_EQ(o.xmag, 2.0f);
  EXPECT_FLOAT_EQ(o.ymag, 3.0f);
  EXPECT_TRUE(near(glm::vec3(o.to_world[3]), {1, 0, 0}));
  EXPECT_TRUE(near(glm::vec3(o.to_world * glm::vec4(0, 0, -1, 0)), {-1, 0, 0}));
  EXPECT_TRUE(near(glm::vec3(o.to_world * glm::vec4(0, 1, 0, 0)), {0, 1, 0}));
}

TEST(GltfLoader, PunctualLights) {
  GltfWriter w;
  single_primitive(w, GltfWriter::primitive(w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}})));
  int point = w.add_light({{"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 10}, {"range", 4}});
  int spot = w.add_light({{"type", "spot"}, {"intensity", 3},
                          {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.5}}}});
  int sun = w.add_light({{"type", "directional"}, {"intensity", 2}, {"range", 9}});
  auto ext = [](int l) { return json{{"KHR_lights_punctual", {{"light", l}}}}; };
  const float h = std::sqrt(0.5f);
  w.add_node({{"translation", {1, 2, 3}}, {"extensions", ext(point)}});
  // 90 degrees about +X takes local -Z to world +Y: the spot shines up.
  w.add_node({{"translation", {0, -1, 0}}, {"rotation", {h, 0, 0, h}}, {"extensions", ext(spot)}});
  w.add_node({{"extensions", ext(sun)}});
  Scene s = load(w);
  ASSERT_EQ(s.lights.size(), 3u);
  const auto& p = s.lights[0];
  EXPECT_EQ(p.type, raio::gpu::RAIO_LIGHT_POINT);
  EXPECT_TRUE(near(p.intensity, {10, 5, 2.5}));  // candela: intensity times colour
  EXPECT_TRUE(near(p.position, {1, 2, 3}));
  EXPECT_FLOAT_EQ(p.range, 4.0f);
  const auto& sp = s.lights[1];
  EXPECT_EQ(sp.type, raio::gpu::RAIO_LIGHT_SPOT);
  EXPECT_TRUE(near(sp.intensity, {3, 3, 3}));  // colour defaults to white
  EXPECT_TRUE(near(sp.position, {0, -1, 0}));
  EXPECT_TRUE(near(sp.direction, {0, 1, 0}));
  EXPECT_FLOAT_EQ(sp.range, 0.0f);  // absent: infinite
  EXPECT_NEAR(sp.cos_inner, std::cos(0.2), 1e-7);
  EXPECT_NEAR(sp.cos_outer, std::cos(0.5), 1e-7);
  const auto& d = s.lights[2];
  EXPECT_EQ(d.type, raio::gpu::RAIO_LIGHT_DIRECTIONAL);
  EXPECT_TRUE(near(d.intensity, {2, 2, 2}));  // lux
  EXPECT_TRUE(near(d.direction, {0, 0, -1}));
  EXPECT_FLOAT_EQ(d.range, 0.0f);  // the extension defines no range for directional lights
}

TEST(GltfLoader, MaterialsFollowDocsMaterialsMd) {
  GltfWriter w;
  int pos = w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  int plastic = w.add_material({{"pbrMetallicRoughness",
                                 {{"baseColorFactor", {0.8, 0.6, 0.4, 1}},
                                  {"metallicFactor", 0.25}, {"roughnessFactor", 0.5}}}});
  int mirror = w.add_material({{"pbrMetallicRoughness",
                                {{"baseColorFactor", {0.9, 0.8, 0.7, 1}},
                                 {"metallicFactor", 1}, {"roughnessFactor", 0}}}});
  int phong = w.add_material({{"extras", {{"raio", {{"ambient", {0.1, 0.2, 0.3}},
                                                    {"diffuse", {0.4, 0.5, 0.6}},
                                                    {"specular", {0.7, 0.8, 0.9}},
                                                    {"shininess", 20},
                                                    {"mirror", {0.05, 0.06, 0.07}}}}}}});
  json prims = json::array();
  for (int m : {plastic, mirror, phong, -1}) {
    json p = GltfWriter::primitive(pos);
    if (m >= 0) p["material"] = m;
    prims.push_back(p);
  }
  w.add_node({{"mesh", w.add_mesh(prims)}});
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 4u);
  ASSERT_EQ(s.materials.size(), 4u);  // three given plus the default, appended once
  // diffuse = base (1 - m); specular = 0.04 + (base - 0.04) m; alpha = r^2 = 0.25,
  // shininess = 2/alpha^2 - 2 = 30; no mirror above roughness 0.05.
  const auto& a = s.materials[s.triangles[0].material];
  EXPECT_TRUE(near(a.diffuse, {0.6f, 0.45f, 0.3f}));
  EXPECT_TRUE(near(a.specular, {0.23f, 0.18f, 0.13f}));
  EXPECT_NEAR(a.shininess, 30.0f, 1e-4f);
  EXPECT_TRUE(near(a.mirror, {0, 0, 0}));
  EXPECT_TRUE(near(a.ambient, a.diffuse + a.specular));  // no mirror: the lobe's weight too
  // A smooth metal: no diffuse, mirror = base, shininess clamped to 10000.
  const auto& b = s.materials[s.triangles[1].material];
  EXPECT_TRUE(near(b.diffuse, {0, 0, 0}));
  EXPECT_TRUE(near(b.mirror, {0.9f, 0.8f, 0.7f}));
  EXPECT_TRUE(near(b.specular, {0.9f, 0.8f, 0.7f}));
  EXPECT_FLOAT_EQ(b.shininess, 10000.0f);
  EXPECT_TRUE(near(b.ambient, {0, 0, 0}));  // a mirror's reflection is traced, not ambient
  // extras.raio overrides every field exactly.
  const auto& c = s.materials[s.triangles[2].material];
  EXPECT_TRUE(near(c.ambient, {0.1f, 0.2f, 0.3f}));
  EXPECT_TRUE(near(c.diffuse, {0.4f, 0.5f, 0.6f}));
  EXPECT_TRUE(near(c.specular, {0.7f, 0.8f, 0.9f}));
  EXPECT_FLOAT_EQ(c.shininess, 20.0f);
  EXPECT_TRUE(near(c.mirror, {0.05f, 0.06f, 0.07f}));
  const auto& d = s.materials[s.triangles[3].material];
  const auto def = raio::default_material();
  EXPECT_EQ(s.triangles[3].material, 3u);
  EXPECT_TRUE(near(d.diffuse, def.diffuse));
  EXPECT_EQ(d.shininess, def.shininess);
}

TEST(GltfLoader, MissingImageIsOneWarningAndFactorsStay) {
  GltfWriter w;
  int pos = w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  w.doc()["images"] = {{{"uri", "missing.png"}}};
  w.doc()["textures"] = {{{"source", 0}}};
  int m1 = w.add_material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
  int m2 = w.add_material({{"normalTexture", {{"index", 0}}}});
  json p1 = GltfWriter::primitive(pos), p2 = GltfWriter::primitive(pos);
  p1["material"] = m1;
  p2["material"] = m2;
  w.add_node({{"mesh", w.add_mesh(json::array({p1, p2}))}});
  Scene s = load(w);
  int warned = 0;
  for (const auto& msg : s.warnings)
    warned += msg.find("image 0") != std::string::npos && msg.find("missing.png") != std::string::npos;
  EXPECT_EQ(warned, 1);
  // Both materials keep their factors: no texture bound, nothing varies per hit.
  ASSERT_EQ(s.shading_materials.size(), 0u);
  EXPECT_TRUE(s.textures.refs.empty());
  for (const auto& t : s.triangles) EXPECT_EQ(t.flags & raio::gpu::RAIO_TRI_VARYING, 0u);
}

TEST(GltfLoader, DegenerateAndNonFiniteTrianglesAreDroppedAndCounted) {
  GltfWriter w;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0},     // good
                              {0, 0, 0}, {1, 1, 1}, {2, 2, 2},     // collinear
                              {nan, 0, 0}, {1, 0, 0}, {0, 1, 0},   // NaN
                              {0, 0, 0}, {inf, 0, 0}, {0, 1, 0},   // Inf
                              {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};    // good
  single_primitive(w, GltfWriter::primitive(w.add_vec3(p)));
  Scene s = load(w);
  ASSERT_EQ(s.triangles.size(), 2u);
  expect_triangle(s, 0, p[0], p[1], p[2]);
  expect_triangle(s, 1, p[12], p[13], p[14]);  // ids stay dense
  EXPECT_EQ(s.dropped_degenerate, 1u);
  EXPECT_EQ(s.dropped_nonfinite, 2u);
}

namespace {
// A file touching most features, for the container round trips.
GltfWriter feature_file() {
  GltfWriter w;
  int pos = w.add_vec3(kQuad);
  int nrm = w.add_vec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
  int idx = w.add_indices({0, 1, 2, 0, 2, 3}, kUShort);
  json prim = GltfWriter::primitive(pos, 4, idx);
  prim["attributes"]["NORMAL"] = nrm;
  prim["material"] = w.add_material({{"pbrMetallicRoughness", {{"metallicFactor", 0}}}});
  int fan = w.add_indices({0, 1, 2, 3}, kUByte);
  w.add_node({{"mesh", w.add_mesh(json::array({prim, GltfWriter::primitive(pos, 6, fan)}))},
              {"scale", {1, 2, -1}}});
  w.add_node({{"camera", w.add_camera({{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}}}})},
              {"translation", {0, 0, 4}}});
  w.add_node({{"extensions", {{"KHR_lights_punctual", {{"light", w.add_light({{"type", "point"}})}}}}},
              {"translation", {0, 3, 0}}});
  return w;
}

void expect_same(const Scene& a, const Scene& b) {
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.triangles.size(); ++i) {
    EXPECT_EQ(a.triangles[i].v0, b.triangles[i].v0);
    EXPECT_EQ(a.triangles[i].v1, b.triangles[i].v1);
    EXPECT_EQ(a.triangles[i].v2, b.triangles[i].v2);
    EXPECT_EQ(a.triangles[i].material, b.triangles[i].material);
  }
  ASSERT_EQ(a.normals.size(), b.normals.size());
  for (std::size_t i = 0; i < a.normals.size(); ++i) EXPECT_EQ(a.normals[i].n0, b.normals[i].n0);
  ASSERT_EQ(a.materials.size(), b.materials.size());
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  ASSERT_EQ(a.lights.size(), b.lights.size());
  EXPECT_EQ(a.cameras[0].to_world, b.cameras[0].to_world);
  EXPECT_EQ(a.lights[0].position, b.lights[0].position);
}
}  // namespace

TEST(GltfLoader, GlbDataUriAndExternalBinLoadTheSame) {
  const auto dir = raio::test::fresh_temp_dir("gltf-roundtrip");
  GltfWriter w = feature_file();
  w.write_gltf(dir / "embedded.gltf");
  w.write_gltf(dir / "external.gltf", true);
  w.write_glb(dir / "binary.glb");
  w.write_glb(dir / "binary_named_gltf.gltf");  // the magic decides, not the name
  Scene a = raio::load_gltf_file(dir / "embedded.gltf");
  ASSERT_EQ(a.triangles.size(), 4u);
  ASSERT_EQ(a.normals.size(), 4u);
  // Scale (1,2,-1) has a negative determinant: the quad's first triangle (0,1,2) is swapped
  // to (0,2,1) and maps to (0,0,0), (1,2,0), (1,0,0); its normal (0,0,1) becomes (0,0,-1).
  expect_triangle(a, 0, {0, 0, 0}, {1, 2, 0}, {1, 0, 0});
  EXPECT_TRUE(near(a.normals[0].n0, {0, 0, -1}));
  EXPECT_TRUE(near(geometric_normal(a.triangles[0]), {0, 0, -1}));
  expect_same(a, raio::load_gltf_file(dir / "external.gltf"));
  expect_same(a, raio::load_gltf_file(dir / "binary.glb"));
  expect_same(a, raio::load_gltf_file(dir / "binary_named_gltf.gltf"));
  expect_same(a, raio::load_gltf_text(w.gltf_text(), "mem", {}));
  std::filesystem::remove_all(dir);
}

namespace {
Scene load_source_scene(const char* name) {
  return raio::load_gltf_file(std::filesystem::path(RAIO_SOURCE_DIR) / "scenes" / name);
}
}  // namespace

// The files embedded as paper:f9 and paper:f8 (scenes/builtin_scenes.cpp loads the same text).
TEST(PaperScenes, F9Has22TrianglesAndOneLight) {
  Scene s = load_source_scene("paper_f9.gltf");
  EXPECT_EQ(s.triangles.size(), 22u);  // the paper, section 6: "22 triangles and one light"
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].type, raio::gpu::RAIO_LIGHT_POINT);
  EXPECT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.dropped_degenerate + s.dropped_nonfinite, 0u);
  EXPECT_TRUE(s.warnings.empty());
  // The room is 2 x 2 x 2; the light hangs under the ceiling, inside it.
  EXPECT_TRUE(near(s.bounds.lo, {-1, 0, -1}, 1e-6f));
  EXPECT_TRUE(near(s.bounds.hi, {1, 2, 1}, 1e-6f));
  EXPECT_LT(s.lights[0].position.y, 2.0f);
  // The box material carries the paper's Phong values through extras.raio.
  const auto& box = s.materials[s.triangles[21].material];
  EXPECT_FLOAT_EQ(box.shininess, 20.0f);
  EXPECT_GT(box.specular.x, 0.0f);
  // Every room wall faces the room's centre (0, 1, 0): inward winding.
  for (std::size_t i = 0; i < 10; ++i) {
    const auto& t = s.triangles[i];
    const glm::vec3 centre = (t.v0 + t.v1 + t.v2) / 3.0f;
    EXPECT_GT(glm::dot(geometric_normal(t), glm::vec3(0, 1, 0) - centre), 0.0f) << i;
  }
}

TEST(PaperScenes, F8HasOneTriangleFacingTheCamera) {
  Scene s = load_source_scene("paper_f8.gltf");
  ASSERT_EQ(s.triangles.size(), 1u);
  EXPECT_EQ(s.lights.size(), 1u);
  ASSERT_EQ(s.cameras.size(), 1u);
  const glm::vec3 eye(s.cameras[0].to_world[3]);
  const auto& t = s.triangles[0];
  EXPECT_GT(glm::dot(geometric_normal(t), eye - t.v0), 0.0f);
}

// The embedded copies (what `raio render paper:f9` uses) load like the files.
TEST(PaperScenes, BuiltinsAreEmbedded) {
  EXPECT_EQ(raio::builtin_scene_names(), (std::vector<std::string>{"paper:f8", "paper:f9"}));
  EXPECT_TRUE(raio::is_builtin_scene("paper:f9"));
  EXPECT_FALSE(raio::is_builtin_scene("scenes/paper_f9.gltf"));
  Scene f9 = raio::load_builtin_scene("paper:f9");
  EXPECT_EQ(f9.triangles.size(), 22u);
  EXPECT_EQ(f9.lights.size(), 1u);
  EXPECT_EQ(f9.source, "paper:f9");
  Scene f8 = raio::load_builtin_scene("paper:f8");
  EXPECT_EQ(f8.triangles.size(), 1u);
  EXPECT_EQ(f8.lights.size(), 1u);
  const Scene file = load_source_scene("paper_f9.gltf");
  for (std::size_t i = 0; i < file.triangles.size(); ++i)
    EXPECT_EQ(f9.triangles[i].v0, file.triangles[i].v0);
}
