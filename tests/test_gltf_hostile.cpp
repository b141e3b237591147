// Files written to hurt the loader (issue 14): each case here crashed, exhausted memory, read a
// file it had no business reading, or was silently accepted before the fix. The contract is
// the bad-input one: raio::Error with one line naming the file and the problem, nothing else.
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "engine/error.h"
#include "engine/gltf_loader.h"
#include "support/gltf_writer.h"

namespace fs = std::filesystem;
using nlohmann::json;
using raio::test::GltfWriter;

namespace {

class Hostile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = raio::test::fresh_temp_dir(
        std::string("hostile-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The error's one line names the file and holds every word of `words`.
  static void expect_error(const fs::path& file, std::initializer_list<std::string> words) {
    try {
      raio::Scene s = raio::load_gltf_file(file);
      ADD_FAILURE() << file << " loaded " << s.triangles.size() << " triangles; wanted an error";
    } catch (const raio::Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.where(), file.string()) << what;
      EXPECT_NE(what.find(file.filename().string()), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      for (const auto& w : words) EXPECT_NE(what.find(w), std::string::npos) << "wanted '" << w << "' in: " << what;
    }
  }
  fs::path write(const std::string& name, const std::string& text) const {
    raio::test::write_text(dir_ / name, text);
    return dir_ / name;
  }
  fs::path write(const std::string& name, const json& doc) const { return write(name, doc.dump()); }

  fs::path dir_;
};

GltfWriter triangle_file() {
  GltfWriter w;
  int pos = w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  w.add_node({{"mesh", w.add_mesh(json::array({GltfWriter::primitive(pos)}))}});
  return w;
}

// The document with its buffer as a data URI, for editing.
json triangle_doc() { return json::parse(triangle_file().gltf_text()); }

std::string nested_extras(std::size_t depth) {
  return "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(depth, '[') + std::string(depth, ']') + "}";
}

}  // namespace

// Item 1: tinygltf's value parser recursed once per level and overflowed the stack (exit 139).
TEST_F(Hostile, DeeplyNestedJsonIsRefusedBeforeAnyParserRecurses) {
  expect_error(write("deep.gltf", nested_extras(20000)), {"nested deeper than", "64"});
  // The same inside a GLB's JSON chunk.
  std::string text = "{\"asset\":{\"version\":\"2.0\"},\"x\":" + std::string(5000, '[') + std::string(5000, ']') + "}";
  while (text.size() % 4) text += ' ';
  std::vector<std::uint8_t> bytes = {'g', 'l', 'T', 'F', 2, 0, 0, 0};
  const std::uint32_t total = 20 + std::uint32_t(text.size());
  for (std::uint32_t v : {total, std::uint32_t(text.size())})
    for (int i = 0; i < 4; ++i) bytes.push_back(std::uint8_t(v >> (8 * i)));
  bytes.insert(bytes.end(), {'J', 'S', 'O', 'N'});
  bytes.insert(bytes.end(), text.begin(), text.end());
  raio::test::write_bytes(dir_ / "deep.glb", bytes);
  expect_error(dir_ / "deep.glb", {"nested deeper than"});
}

TEST_F(Hostile, NestingWithinTheLimitLoads) {
  json d = triangle_doc();
  json v = 1;
  for (int i = 0; i < 60; ++i) v = json::array({v});  // 60 + the root object + "extras" = 61 levels
  d["extras"] = v;
  EXPECT_EQ(raio::load_gltf_file(write("ok.gltf", d)).triangles.size(), 1u);
}

// Item 2: 40 nodes each listing the next twice made 2^40 paths; the walk took one per path.
TEST_F(Hostile, ChildListedTwiceIsRefused) {
  json d = triangle_doc();
  json nodes = json::array();
  for (int i = 0; i < 39; ++i) nodes.push_back({{"children", {i + 1, i + 1}}});
  nodes.push_back({{"mesh", 0}});
  d["nodes"] = nodes;
  d["scenes"] = {{{"nodes", {0}}}};
  const auto t0 = std::chrono::steady_clock::now();
  expect_error(write("bomb.gltf", d), {"node 1", "node 0", "twice"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

TEST_F(Hostile, NodeWithTwoParentsIsRefusedNamingBoth) {
  json d = triangle_doc();
  d["nodes"] = {{{"children", {2}}}, {{"children", {2}}}, {{"mesh", 0}}};
  d["scenes"] = {{{"nodes", {0, 1}}}};
  expect_error(write("two_parents.gltf", d), {"node 2", "two parents", "node 0", "node 1"});
}

TEST_F(Hostile, SceneRootWithAParentIsRefused) {
  json d = triangle_doc();
  d["nodes"] = {{{"children", {1}}}, {{"mesh", 0}}};
  d["scenes"] = {{{"nodes", {0, 1}}}};
  expect_error(write("root_child.gltf", d), {"node 1", "root", "node 0"});
}

TEST_F(Hostile, CycleOutsideTheSceneIsRefused) {
  json d = triangle_doc();
  d["nodes"] = {{{"mesh", 0}}, {{"children", {2}}}, {{"children", {1}}}};
  d["scenes"] = {{{"nodes", {0}}}};
  expect_error(write("cycle.gltf", d), {"cycle"});
}

// Item 10: the walk recursed per level; 1,023 levels overflowed a sanitizer build's stack and
// 1,025 were refused outright. A chain of 100,000 loads, its transforms composed in order.
TEST_F(Hostile, DeepNodeChainLoadsWithoutRecursion) {
  json d = triangle_doc();
  constexpr int n = 100000;
  json nodes = json::array();
  for (int i = 0; i < n - 1; ++i) nodes.push_back({{"children", {i + 1}}, {"translation", {0.001, 0, 0}}});
  nodes.push_back({{"mesh", 0}, {"translation", {0.001, 0, 0}}});
  d["nodes"] = nodes;
  d["scenes"] = {{{"nodes", {0}}}};
  raio::Scene s = raio::load_gltf_file(write("chain.gltf", d));
  ASSERT_EQ(s.triangles.size(), 1u);
  EXPECT_NEAR(s.triangles[0].v0.x, 100.0, 1e-4);  // n steps of 0.001
  EXPECT_NEAR(s.triangles[0].v1.x, 101.0, 1e-4);
}

// Item 9: a GLB whose buffer 0 has byteLength 0 threw std::out_of_range inside tinygltf, which
// reached the user as "vector::_M_range_check: ..." without the file's name.
TEST_F(Hostile, GlbWithZeroLengthBufferNamesTheFile) {
  GltfWriter w = triangle_file();
  std::vector<std::uint8_t> glb = w.glb_bytes();
  // Rewrite the JSON chunk with byteLength 0, padded to the same length.
  const std::uint32_t jlen = std::uint32_t(glb[12]) | std::uint32_t(glb[13]) << 8;
  std::string text(glb.begin() + 20, glb.begin() + 20 + jlen);
  json d = json::parse(text);
  d["buffers"][0]["byteLength"] = 0;
  std::string patched = d.dump();
  ASSERT_LE(patched.size(), text.size());
  patched.resize(text.size(), ' ');
  std::copy(patched.begin(), patched.end(), glb.begin() + 20);
  raio::test::write_bytes(dir_ / "empty_buffer.glb", glb);
  expect_error(dir_ / "empty_buffer.glb", {"buffer 0", "byteLength"});
}

// Item 11: tinygltf reads a negative (or fractional) byteOffset as absent, i.e. 0.
TEST_F(Hostile, NegativeOrFractionalOffsetsAreRefused) {
  json d = triangle_doc();
  d["accessors"][0]["byteOffset"] = -4;
  expect_error(write("neg_accessor.gltf", d), {"accessor 0", "byteOffset", "-4"});
  d = triangle_doc();
  d["bufferViews"][0]["byteOffset"] = -12;
  expect_error(write("neg_view.gltf", d), {"bufferView 0", "byteOffset"});
  d = triangle_doc();
  d["accessors"][0]["byteOffset"] = 2.5;
  expect_error(write("frac_accessor.gltf", d), {"accessor 0", "byteOffset"});
}

TEST_F(Hostile, AssetVersionOtherThan2IsRefused) {
  json d = triangle_doc();
  d["asset"]["version"] = "3.0";
  expect_error(write("v3.gltf", d), {"asset.version", "3.0"});
  d["asset"]["version"] = "1.0";
  expect_error(write("v1.gltf", d), {"asset.version", "1.0"});
  d["asset"]["version"] = "2.0";
  d["asset"]["minVersion"] = "2.1";
  expect_error(write("min21.gltf", d), {"minVersion", "2.1"});
  d["asset"]["version"] = "2.1";  // a newer minor version without minVersion: loads (glTF 2.0 sec. 3.2)
  d["asset"].erase("minVersion");
  EXPECT_EQ(raio::load_gltf_file(write("v21.gltf", d)).triangles.size(), 1u);
}

// Item 11: values that are finite doubles but overflow float rendered black or inf.
TEST_F(Hostile, ValuesOverflowingFloatAreRefused) {
  GltfWriter w = triangle_file();
  w.add_node({{"camera", w.add_camera({{"type", "perspective"},
                                       {"perspective", {{"yfov", 0.7}, {"znear", 0.1}, {"aspectRatio", 1e39}}}})}});
  expect_error(write("aspect.gltf", w.gltf_text()), {"camera 0", "aspectRatio", "float"});

  w = triangle_file();
  w.add_node({{"camera", w.add_camera({{"type", "orthographic"},
                                       {"orthographic", {{"xmag", 1e39}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}})}});
  expect_error(write("xmag.gltf", w.gltf_text()), {"camera 0", "xmag", "float"});

  w = triangle_file();
  w.add_node({{"camera", w.add_camera({{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}}}})},
              {"translation", {1e39, 0, 0}}});
  expect_error(write("camera_far.gltf", w.gltf_text()), {"camera 0", "float"});

  w = triangle_file();
  w.add_node({{"extensions", {{"KHR_lights_punctual", {{"light", w.add_light({{"type", "point"}, {"intensity", 1e39}})}}}}}});
  expect_error(write("intensity.gltf", w.gltf_text()), {"light 0", "intensity", "float"});

  w = triangle_file();
  w.add_node({{"extensions",
               {{"KHR_lights_punctual", {{"light", w.add_light({{"type", "point"}, {"color", {1e39, 1, 1}}})}}}}}});
  expect_error(write("color.gltf", w.gltf_text()), {"light 0", "color", "float"});

  w = triangle_file();
  // Each factor fits a float, their product does not.
  w.add_node({{"extensions", {{"KHR_lights_punctual",
                               {{"light", w.add_light({{"type", "point"}, {"color", {1e30, 1, 1}}, {"intensity", 1e30}})}}}}}});
  expect_error(write("product.gltf", w.gltf_text()), {"light 0", "float"});

  w = triangle_file();
  w.doc()["materials"] = {{{"extras", {{"raio", {{"diffuse", {1e39, 0, 0}}}}}}}};
  w.doc()["meshes"][0]["primitives"][0]["material"] = 0;
  expect_error(write("phong.gltf", w.gltf_text()), {"material 0", "diffuse", "float"});
}

// Item 11: a file whose triangles are all degenerate is a picture of nothing, not an error.
TEST_F(Hostile, OnlyDegenerateTrianglesLoadWithAWarning) {
  GltfWriter w;
  int pos = w.add_vec3({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});
  w.add_node({{"mesh", w.add_mesh(json::array({GltfWriter::primitive(pos)}))}});
  raio::Scene s = raio::load_gltf_file(write("degenerate.gltf", w.gltf_text()));
  EXPECT_TRUE(s.triangles.empty());
  EXPECT_EQ(s.dropped_degenerate, 1u);
  bool warned = false;
  for (const auto& m : s.warnings) warned |= m.find("background") != std::string::npos;
  EXPECT_TRUE(warned);
}

// Item 3: buffer URIs were read wherever they pointed; image URIs were opened at all.
class HostileUris : public Hostile {
 protected:
  void SetUp() override {
    Hostile::SetUp();
    fs::create_directories(dir_ / "asset");
    fs::create_directories(dir_ / "secret");
    raio::test::write_bytes(dir_ / "secret" / "secret.bin", triangle_file().bytes());
  }
  // triangle_file() with buffer 0 at `uri`.
  fs::path with_uri(const std::string& name, const std::string& uri) const {
    json d = triangle_doc();
    d["buffers"][0]["uri"] = uri;
    return write("asset/" + name, d);
  }
};

TEST_F(HostileUris, DotDotLeavingTheFolderIsRefused) {
  expect_error(with_uri("up.gltf", "../secret/secret.bin"), {"'../secret/secret.bin'", "outside", "--allow-external-uris"});
  expect_error(with_uri("deep_up.gltf", "../../../../etc/passwd"), {"'../../../../etc/passwd'", "outside"});
}

TEST_F(HostileUris, PercentEncodedDotDotIsRefused) {
  expect_error(with_uri("enc.gltf", "%2e%2e/secret/secret.bin"), {"%2e%2e/secret/secret.bin", "outside"});
  expect_error(with_uri("enc_slash.gltf", "..%2Fsecret%2Fsecret.bin"), {"outside"});
  expect_error(with_uri("enc_etc.gltf", "..%2f..%2f..%2f..%2f..%2fetc%2fpasswd"), {"outside"});
}

TEST_F(HostileUris, AbsolutePathsAndFileUrisAreRefused) {
  const std::string abs = (dir_ / "secret" / "secret.bin").string();
  expect_error(with_uri("abs.gltf", abs), {"'" + abs + "'", "absolute"});
  expect_error(with_uri("file.gltf", "file://" + abs), {"file:", "--allow-external-uris"});
  expect_error(with_uri("http.gltf", "http://example.com/x.bin"), {"http:", "not supported"});
}

TEST_F(HostileUris, SymlinkOutOfTheFolderIsRefused) {
  fs::create_symlink(dir_ / "secret" / "secret.bin", dir_ / "asset" / "link.bin");
  expect_error(with_uri("link.gltf", "link.bin"), {"'link.bin'", "outside"});
}

TEST_F(HostileUris, PathsInsideTheFolderLoad) {
  fs::create_directories(dir_ / "asset" / "bin");
  raio::test::write_bytes(dir_ / "asset" / "bin" / "my data.bin", triangle_file().bytes());
  EXPECT_EQ(raio::load_gltf_file(with_uri("sub.gltf", "bin/my%20data.bin")).triangles.size(), 1u);
  EXPECT_EQ(raio::load_gltf_file(with_uri("dotdot_inside.gltf", "bin/../bin/./my%20data.bin")).triangles.size(), 1u);
}

// Item 8: a folder as a buffer URI read as a file of absurd size ("out of memory").
TEST_F(HostileUris, FolderAsBufferUriSaysSo) {
  fs::create_directories(dir_ / "asset" / "sub");
  expect_error(with_uri("dir.gltf", "sub"), {"'sub'", "folder"});
  expect_error(with_uri("dot.gltf", "."), {"'.'", "folder"});
  expect_error(with_uri("empty.gltf", ""), {"buffer 0", "empty"});
  expect_error(with_uri("root.gltf", "/"), {"'/'"});
}

TEST_F(HostileUris, MissingBufferFileNamesIt) {
  expect_error(with_uri("missing.gltf", "nothing%20here.bin"), {"'nothing%20here.bin'", "not found"});
}

TEST_F(HostileUris, BufferFileOfTheWrongSizeIsRefusedBeforeReading) {
  raio::test::write_bytes(dir_ / "asset" / "short.bin", {1, 2, 3});
  expect_error(with_uri("short.gltf", "short.bin"), {"'short.bin'", "3 bytes", "byteLength 36"});
}

TEST_F(HostileUris, ImageFilesAreNeverOpened) {
  // A folder as an image: opening it as a file used to fail the load ("out of memory").
  json d = triangle_doc();
  d["images"] = {{{"uri", "."}}, {{"uri", "../secret/secret.bin"}}, {{"uri", "/dev/zero"}}};
  d["textures"] = {{{"source", 0}}};
  raio::Scene s = raio::load_gltf_file(write("asset/images.gltf", d));
  EXPECT_EQ(s.triangles.size(), 1u);
  for (const auto& m : s.warnings) EXPECT_EQ(m.find("File not found"), std::string::npos) << m;
}

TEST_F(HostileUris, AllowExternalUrisReadsOutsideTheFolder) {
  raio::GltfOptions allow;
  allow.allow_external_uris = true;
  const std::string abs = (dir_ / "secret" / "secret.bin").string();
  for (const std::string& uri : {std::string("../secret/secret.bin"), std::string("%2e%2e/secret/secret.bin"), abs,
                                 "file://" + abs, "file://localhost" + abs}) {
    SCOPED_TRACE(uri);
    EXPECT_EQ(raio::load_gltf_file(with_uri("allowed.gltf", uri), allow).triangles.size(), 1u);
  }
  // Still no folders, and no other hosts.
  try {
    raio::load_gltf_file(with_uri("allowed_dir.gltf", ".."), allow);
    ADD_FAILURE() << "a folder loaded";
  } catch (const raio::Error& e) {
    EXPECT_NE(std::string(e.what()).find("folder"), std::string::npos) << e.what();
  }
  try {
    raio::load_gltf_file(with_uri("allowed_host.gltf", "file://example.com" + abs), allow);
    ADD_FAILURE() << "a remote file: URI loaded";
  } catch (const raio::Error& e) {
    EXPECT_NE(std::string(e.what()).find("example.com"), std::string::npos) << e.what();
  }
}

TEST_F(HostileUris, GlbBuffersFollowTheSameRules) {
  // A GLB's second buffer, external: the same resolution as a .gltf's.
  GltfWriter w = triangle_file();
  std::vector<std::uint8_t> glb = w.glb_bytes();
  const std::uint32_t jlen = std::uint32_t(glb[12]) | std::uint32_t(glb[13]) << 8;
  json d = json::parse(std::string(glb.begin() + 20, glb.begin() + 20 + jlen));
  d["buffers"].push_back({{"byteLength", 36}, {"uri", "../secret/secret.bin"}});
  std::string text = d.dump();
  while (text.size() % 4) text += ' ';
  std::vector<std::uint8_t> bin(glb.begin() + 20 + jlen, glb.end());  // the BIN chunk with its header
  std::vector<std::uint8_t> out = {'g', 'l', 'T', 'F', 2, 0, 0, 0};
  const std::uint32_t total = 20 + std::uint32_t(text.size() + bin.size());
  for (std::uint32_t v : {total, std::uint32_t(text.size())})
    for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
  out.insert(out.end(), {'J', 'S', 'O', 'N'});
  out.insert(out.end(), text.begin(), text.end());
  out.insert(out.end(), bin.begin(), bin.end());
  raio::test::write_bytes(dir_ / "asset" / "two.glb", out);
  expect_error(dir_ / "asset" / "two.glb", {"buffer 1", "'../secret/secret.bin'", "outside"});
}

TEST_F(Hostile, AccessorCountOverTheLimitIsRefusedBeforeParsing) {
  json d = triangle_doc();
  d["accessors"][0]["count"] = 18446744073709551615ull;
  expect_error(write("count.gltf", d), {"accessor 0", "count", "268435456"});
}
