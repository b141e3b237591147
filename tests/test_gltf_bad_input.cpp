// Bad input (issue 2, point 10): every broken file must raise raio::Error with one line that
// names the file and says what is wrong; never a crash, a hang or a partial scene. The
// expected word for each case is what a user needs to fix the file.
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "builtin_scenes.h"
#include "engine/error.h"
#include "engine/gltf_loader.h"
#include "support/gltf_writer.h"

using nlohmann::json;
using raio::test::GltfWriter;

namespace {

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = raio::test::fresh_temp_dir(
        std::string("bad-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Loads `file` and checks the error's one line holds the file name and `word`.
  void expect_error(const std::filesystem::path& file, const std::string& word) {
    try {
      raio::Scene s = raio::load_gltf_file(file);
      ADD_FAILURE() << file << " loaded " << s.triangles.size() << " triangles; wanted an error";
    } catch (const raio::Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file.filename().string()), std::string::npos) << what;
      EXPECT_NE(what.find(word), std::string::npos) << "wanted '" << word << "' in: " << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_EQ(e.where(), file.string());
    }
  }
  void expect_error(const GltfWriter& w, const std::string& name, const std::string& word) {
    const auto path = dir_ / name;
    w.write_gltf(path);
    expect_error(path, word);
  }

  std::filesystem::path dir_;
};

// One triangle, the smallest valid file; cases break one thing in it.
GltfWriter triangle_file() {
  GltfWriter w;
  int pos = w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  w.add_node({{"mesh", w.add_mesh(json::array({GltfWriter::primitive(pos)}))}});
  return w;
}

GltfWriter indexed_file(std::uint32_t bad_index) {
  GltfWriter w;
  int pos = w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  int idx = w.add_indices({0, 1, bad_index}, raio::test::kUShort);
  w.add_node({{"mesh", w.add_mesh(json::array({GltfWriter::primitive(pos, 4, idx)}))}});
  return w;
}

}  // namespace

TEST_F(BadInput, ValidFileLoads) {  // the baseline every case below breaks
  triangle_file().write_gltf(dir_ / "ok.gltf");
  EXPECT_EQ(raio::load_gltf_file(dir_ / "ok.gltf").triangles.size(), 1u);
}

TEST_F(BadInput, MissingFile) { expect_error(dir_ / "no_such_scene.gltf", "not found"); }

TEST_F(BadInput, Directory) {
  std::filesystem::create_directory(dir_ / "folder.gltf");
  expect_error(dir_ / "folder.gltf", "directory");
}

TEST_F(BadInput, EmptyFile) {
  raio::test::write_text(dir_ / "empty.gltf", "");
  expect_error(dir_ / "empty.gltf", "empty");
}

TEST_F(BadInput, MalformedJson) {
  const std::string text = triangle_file().gltf_text();
  raio::test::write_text(dir_ / "cut.gltf", text.substr(0, text.size() / 2));
  expect_error(dir_ / "cut.gltf", "malformed JSON");
}

TEST_F(BadInput, JsonThatIsNotAnObject) {
  raio::test::write_text(dir_ / "array.gltf", "[1, 2, 3]");
  expect_error(dir_ / "array.gltf", "not an object");
}

TEST_F(BadInput, MissingAssetVersion) {
  GltfWriter w = triangle_file();
  w.doc().erase("asset");
  expect_error(w, "no_asset.gltf", "asset");
}

TEST_F(BadInput, TruncatedGlb) {
  auto bytes = triangle_file().glb_bytes();
  bytes.resize(bytes.size() - 10);
  raio::test::write_bytes(dir_ / "short.glb", bytes);
  expect_error(dir_ / "short.glb", "truncated GLB");
}

TEST_F(BadInput, GlbCutInsideTheHeader) {
  auto bytes = triangle_file().glb_bytes();
  bytes.resize(14);
  raio::test::write_bytes(dir_ / "header.glb", bytes);
  expect_error(dir_ / "header.glb", "truncated GLB");
}

TEST_F(BadInput, GlbWithBrokenJsonChunk) {
  auto bytes = triangle_file().glb_bytes();
  bytes[20] = '#';  // first byte of the JSON chunk
  raio::test::write_bytes(dir_ / "badjson.glb", bytes);
  expect_error(dir_ / "badjson.glb", "malformed JSON");
}

TEST_F(BadInput, GlbNameWithoutMagic) {
  raio::test::write_text(dir_ / "text.glb", triangle_file().gltf_text());
  expect_error(dir_ / "text.glb", "magic");
}

TEST_F(BadInput, AccessorOutOfRange) {
  GltfWriter w = triangle_file();
  w.doc()["accessors"][0]["count"] = 4;  // the view holds 3 VEC3
  expect_error(w, "long_accessor.gltf", "out of range");
}

TEST_F(BadInput, AccessorWithAbsurdCount) {
  GltfWriter w = triangle_file();
  w.doc()["accessors"][0]["count"] = 1ull << 62;  // must not overflow or allocate
  expect_error(w, "huge_accessor.gltf", "out of range");
}

TEST_F(BadInput, AccessorOffsetPastView) {
  GltfWriter w = triangle_file();
  w.doc()["accessors"][0]["byteOffset"] = 4;
  expect_error(w, "offset_accessor.gltf", "out of range");
}

TEST_F(BadInput, IndexOutOfRange) {
  expect_error(indexed_file(7), "bad_index.gltf", "index 7 out of range");
}

TEST_F(BadInput, BufferViewPastBuffer) {
  GltfWriter w = triangle_file();
  w.doc()["bufferViews"][0]["byteLength"] = 400;
  expect_error(w, "long_view.gltf", "buffer too short");
}

TEST_F(BadInput, DataUriShorterThanByteLength) {
  GltfWriter w = triangle_file();
  json d = json::parse(w.gltf_text());
  d["buffers"][0]["byteLength"] = 4000;
  raio::test::write_text(dir_ / "short_uri.gltf", d.dump());
  expect_error(dir_ / "short_uri.gltf", "decode");
}

TEST_F(BadInput, MissingExternalBuffer) {
  triangle_file().write_gltf(dir_ / "external.gltf", true);
  std::filesystem::remove(dir_ / "external.bin");
  expect_error(dir_ / "external.gltf", "external.bin");
}

TEST_F(BadInput, UnknownRequiredExtension) {
  GltfWriter w = triangle_file();
  w.doc()["extensionsUsed"] = {"EXT_made_up"};
  w.doc()["extensionsRequired"] = {"EXT_made_up"};
  expect_error(w, "required_ext.gltf", "EXT_made_up");
}

TEST_F(BadInput, UnknownOptionalExtensionIsFine) {
  GltfWriter w = triangle_file();
  w.doc()["extensionsUsed"] = {"EXT_made_up"};
  w.write_gltf(dir_ / "optional_ext.gltf");
  EXPECT_EQ(raio::load_gltf_file(dir_ / "optional_ext.gltf").triangles.size(), 1u);
}

TEST_F(BadInput, QuantizedPositionsAreRejected) {
  GltfWriter w;
  std::vector<std::uint16_t> q = {0, 0, 0, 65535, 0, 0, 0, 65535, 0};
  int view = w.add_view(q.data(), q.size() * 2);
  int pos = w.add_accessor(view, raio::test::kUShort, 3, "VEC3");
  w.doc()["accessors"][pos]["normalized"] = true;
  w.add_node({{"mesh", w.add_mesh(json::array({GltfWriter::primitive(pos)}))}});
  expect_error(w, "quantized.gltf", "component type");
}

TEST_F(BadInput, NoTrianglesAfterLoading) {
  GltfWriter w = triangle_file();
  w.doc()["meshes"][0]["primitives"][0]["mode"] = 0;  // points only
  expect_error(w, "points_only.gltf", "no triangles");
}

// A file whose triangles are all degenerate loads with a warning (test_gltf_hostile.cpp).

TEST_F(BadInput, NodeCycle) {
  GltfWriter w = triangle_file();
  w.doc()["nodes"][0]["children"] = {0};
  expect_error(w, "cycle.gltf", "cycle");
}

TEST_F(BadInput, MeshIndexOutOfRange) {
  GltfWriter w = triangle_file();
  w.doc()["nodes"][0]["mesh"] = 3;
  expect_error(w, "bad_mesh.gltf", "mesh 3");
}

TEST_F(BadInput, MaterialIndexOutOfRange) {
  GltfWriter w = triangle_file();
  w.doc()["meshes"][0]["primitives"][0]["material"] = 5;
  expect_error(w, "bad_material.gltf", "material 5");
}

TEST_F(BadInput, SparseIndexOutOfRange) {
  GltfWriter w = triangle_file();
  std::vector<std::uint8_t> sidx = {9};
  std::vector<glm::vec3> sval = {{1, 1, 1}};
  int iv = w.add_view(sidx.data(), 1);
  int vv = w.add_view(sval.data(), 12);
  w.doc()["accessors"][0]["sparse"] = {{"count", 1},
                                       {"indices", {{"bufferView", iv}, {"componentType", raio::test::kUByte}}},
                                       {"values", {{"bufferView", vv}}}};
  expect_error(w, "sparse.gltf", "sparse");
}

TEST_F(BadInput, StrideSmallerThanElement) {
  GltfWriter w = triangle_file();
  w.doc()["bufferViews"][0]["byteStride"] = 8;
  expect_error(w, "stride.gltf", "byteStride");
}

TEST_F(BadInput, BadPhongExtras) {
  GltfWriter w = triangle_file();
  w.doc()["materials"] = {{{"extras", {{"raio", {{"diffuse", {1, 2}}}}}}}};
  w.doc()["meshes"][0]["primitives"][0]["material"] = 0;
  expect_error(w, "extras.gltf", "diffuse");
}

TEST_F(BadInput, LightIndexOutOfRange) {
  GltfWriter w = triangle_file();
  w.doc()["nodes"][0]["extensions"] = {{"KHR_lights_punctual", {{"light", 2}}}};
  expect_error(w, "bad_light.gltf", "light 2");
}

TEST(BuiltinScenes, UnknownNameListsTheValidOnes) {
  try {
    raio::load_builtin_scene("paper:f10");
    ADD_FAILURE() << "paper:f10 loaded";
  } catch (const raio::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("paper:f10"), std::string::npos) << what;
    EXPECT_NE(what.find("paper:f8"), std::string::npos) << what;
    EXPECT_NE(what.find("paper:f9"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}
