// Hostile or broken texture and compressed-mesh input: each is a one-line error naming the
// problem, or the documented fallback (a warning naming the image, the factor kept), never a
// crash or a half-written file.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>

#include "engine/error.h"
#include "engine/gltf_loader.h"
#include "support/gltf_writer.h"
#include "support/render_helpers.h"

using namespace raio;
using nlohmann::json;
using raio::test::GltfWriter;

namespace {

std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

void be32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(std::uint8_t(x >> s));
}

// A PNG whose header declares width x height (8-bit RGBA) and whose pixel data is one empty
// deflate block: a decoder that trusted the header would allocate width * height * 4 bytes.
std::vector<std::uint8_t> png_header_only(std::uint32_t width, std::uint32_t height) {
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  auto chunk = [&](const char* type, const std::vector<std::uint8_t>& data) {
    be32(png, std::uint32_t(data.size()));
    std::vector<std::uint8_t> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    png.insert(png.end(), body.begin(), body.end());
    be32(png, crc32(body.data(), body.size()));
  };
  std::vector<std::uint8_t> ihdr;
  be32(ihdr, width);
  be32(ihdr, height);
  ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});
  chunk("IHDR", ihdr);
  chunk("IDAT", {0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01});
  chunk("IEND", {});
  return png;
}

// A triangle whose material's base colour is texture 0 of image `image` (a data URI).
GltfWriter textured(const json& image, const json& sampler = json()) {
  GltfWriter w;
  const int pos = w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  const std::vector<glm::vec2> uv = {{0, 0}, {1, 0}, {0, 1}};
  json prim = GltfWriter::primitive(pos);
  prim["attributes"]["TEXCOORD_0"] = w.add_accessor(w.add_view(uv.data(), 24), raio::test::kFloat, 3, "VEC2");
  w.doc()["images"] = json::array({image});
  w.doc()["textures"] = {{{"source", 0}}};
  if (!sampler.is_null()) {
    w.doc()["samplers"] = json::array({sampler});
    w.doc()["textures"][0]["sampler"] = 0;
  }
  prim["material"] = w.add_material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}},
                                                               {"baseColorFactor", {0.2, 0.4, 0.6, 1}},
                                                               {"metallicFactor", 0.0}}}});
  w.add_node({{"mesh", w.add_mesh(json::array({prim}))}});
  return w;
}

json data_uri(const std::vector<std::uint8_t>& bytes, const char* mime = "image/png") {
  return {{"uri", std::string("data:") + mime + ";base64," + raio::test::base64(bytes)}};
}

std::string load_error(const GltfWriter& w) {
  try {
    load_gltf_text(w.gltf_text(), "bad.gltf", {});
  } catch (const Error& e) {
    return e.what();
  }
  return "(loaded)";
}

bool warned(const Scene& s, const std::string& part) {
  for (const auto& w : s.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

void expect_factor_only(const Scene& s) {
  EXPECT_TRUE(s.textures.refs.empty());
  for (const auto& t : s.triangles) EXPECT_EQ(t.flags & raio::gpu::RAIO_TRI_VARYING, 0u);
  ASSERT_FALSE(s.materials.empty());
  EXPECT_NEAR(s.materials[0].diffuse.x, 0.2f, 1e-6);  // the factor, the texture gone
}

}  // namespace

TEST(TextureBadInput, TextureIndexOutOfRangeIsAnError) {
  GltfWriter w = textured(data_uri(png_header_only(1, 1)));
  w.doc()["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = 5;
  const std::string e = load_error(w);
  EXPECT_NE(e.find("bad.gltf"), std::string::npos) << e;
  EXPECT_NE(e.find("names texture 5, which does not exist"), std::string::npos) << e;
}

TEST(TextureBadInput, ImageThatIsNotAnImageIsOneWarning) {
  const std::string text = "this is not an image at all";
  const Scene s = load_gltf_text(textured(data_uri({text.begin(), text.end()})).gltf_text(), "bad.gltf", {});
  EXPECT_TRUE(warned(s, "image 0 is not a PNG or JPEG image")) << (s.warnings.empty() ? "" : s.warnings[0]);
  expect_factor_only(s);
}

TEST(TextureBadInput, HugeDeclaredImageIsRefusedBeforeAllocation) {
  // 100000 x 100000 RGBA would be 40 GB; the header alone must refuse it.
  const Scene s = load_gltf_text(textured(data_uri(png_header_only(100000, 100000))).gltf_text(), "bad.gltf", {});
  EXPECT_TRUE(warned(s, "declares 100000x100000 texels")) << (s.warnings.empty() ? "" : s.warnings[0]);
  expect_factor_only(s);
}

TEST(TextureBadInput, TruncatedPngIsOneWarning) {
  std::vector<std::uint8_t> png = png_header_only(4, 4);  // header says 4x4, data holds nothing
  const Scene s = load_gltf_text(textured(data_uri(png)).gltf_text(), "bad.gltf", {});
  EXPECT_TRUE(warned(s, "image 0")) << (s.warnings.empty() ? "" : s.warnings[0]);
  expect_factor_only(s);
}

TEST(TextureBadInput, SamplerWithInvalidEnumsIsAnError) {
  for (const json& sampler : {json{{"wrapS", 1234}}, json{{"wrapT", -5}}, json{{"magFilter", 9984}}, json{{"minFilter", 1}}}) {
    const std::string e = load_error(textured(data_uri(png_header_only(1, 1)), sampler));
    EXPECT_NE(e.find("sampler 0"), std::string::npos) << e;
    EXPECT_NE(e.find("not a glTF"), std::string::npos) << e;
  }
}

TEST(TextureBadInput, Ktx2TextureIsAWarningAndTheFactor) {
  GltfWriter w = textured(data_uri(png_header_only(1, 1)));
  w.doc()["textures"][0] = {{"extensions", {{"KHR_texture_basisu", {{"source", 0}}}}}};
  w.doc()["extensionsUsed"] = {"KHR_texture_basisu"};
  const Scene s = load_gltf_text(w.gltf_text(), "bad.gltf", {});
  EXPECT_TRUE(warned(s, "KTX2 (KHR_texture_basisu), which is not supported"));
  expect_factor_only(s);
}

TEST(TextureBadInput, MissingImageFileAndOneOutsideTheFolderAreWarnings) {
  for (const std::string uri : {"missing.png", "../outside.png", "/etc/passwd"}) {
    const Scene s = load_gltf_text(textured({{"uri", uri}}).gltf_text(), "bad.gltf", test::temp_dir("tex-uri"));
    EXPECT_TRUE(warned(s, "image 0 uri '" + uri + "'")) << uri << ": " << (s.warnings.empty() ? "" : s.warnings[0]);
    expect_factor_only(s);
  }
}

TEST(TextureBadInput, BrokenDracoBufferIsAnError) {
  GltfWriter w;
  const std::vector<std::uint8_t> junk = {'D', 'R', 'A', 'C', 'O', 2, 2, 1, 1, 0, 0, 0, 9, 9, 9, 9, 9, 9};
  const int view = w.add_view(junk.data(), junk.size());
  w.doc()["accessors"] = {{{"componentType", raio::test::kFloat}, {"count", 3}, {"type", "VEC3"}},
                          {{"componentType", raio::test::kUShort}, {"count", 3}, {"type", "SCALAR"}}};
  json prim = {{"attributes", {{"POSITION", 0}}}, {"indices", 1},
               {"extensions", {{"KHR_draco_mesh_compression", {{"bufferView", view}, {"attributes", {{"POSITION", 0}}}}}}}};
  w.add_node({{"mesh", w.add_mesh(json::array({prim}))}});
  w.doc()["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  w.doc()["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  const std::string e = load_error(w);
  EXPECT_NE(e.find("bad.gltf"), std::string::npos) << e;
  EXPECT_NE(e.find("Draco"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  // The same through the CLI: one line, non-zero, no image written.
  const auto dir = test::temp_dir("draco-cli");
  w.write_gltf(dir / "bad.gltf");
  const auto r = test::run_raio("render " + (dir / "bad.gltf").string() + " -o " + (dir / "out.png").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.out.find("Draco"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
}

TEST(TextureBadInput, UnsupportedRequiredExtensionIsNamedBeforeAnythingElse) {
  // The index accessor is broken too (no bufferView, which tinygltf refuses): the extension
  // must be named, not the accessor.
  GltfWriter w;
  const int pos = w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  (void)pos;
  w.doc()["accessors"].push_back({{"componentType", raio::test::kUShort}, {"count", 3}, {"type", "SCALAR"}});
  w.add_node({{"mesh", w.add_mesh(json::array({{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}))}});
  w.doc()["extensionsRequired"] = {"KHR_mesh_spline"};
  const std::string e = load_error(w);
  EXPECT_NE(e.find("requires extension KHR_mesh_spline, which is not supported"), std::string::npos) << e;
}

TEST(TextureBadInput, SceneIndexOutOfRange) {
  GltfWriter w = textured(data_uri(png_header_only(1, 1)));
  GltfOptions o;
  o.scene = 3;
  try {
    load_gltf_text(w.gltf_text(), "bad.gltf", {}, o);
    FAIL() << "loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--scene 3 does not exist: the file has 1 scene(s)"), std::string::npos) << e.what();
  }
}
