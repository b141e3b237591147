// Entry points of the glTF loader: read the file, tell .glb from .gltf, check what tinygltf
// does not (GLB framing, the JSON pre-scan of gltf_json_scan.cpp, buffer URIs, required
// extensions), run tinygltf on the checked files only, and turn every failure, tinygltf's
// exceptions included, into a one-line raio::Error naming the file.
#include "gltf_loader.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include <nlohmann/json.hpp>

#include "error.h"
#include "gltf_internal.h"

namespace raio {

namespace {

using gltf::fail;

// Extensions whose absence would change the picture; anything else marked required is an
// error, since ignoring it would render the wrong thing silently.
constexpr std::array<const char*, 6> supported_required = {
    "KHR_lights_punctual",         "KHR_mesh_quantization",  "KHR_draco_mesh_compression",
    "KHR_texture_transform",       "KHR_materials_emissive_strength", "EXT_mesh_gpu_instancing"};

// tinygltf quotes whole data URIs in its messages; a buffer's would be megabytes.
std::string shorten_data_uris(const std::string& text) {
  constexpr std::size_t keep = 48;
  std::string out;
  std::size_t at = 0;
  while (true) {
    std::size_t p = text.find("data:", at);
    if (p == std::string::npos) break;
    std::size_t end = text.find_first_of(" '\"\n", p);
    if (end == std::string::npos) end = text.size();
    out.append(text, at, p - at);
    if (end - p > keep)
      out += text.substr(p, keep) + "...(" + std::to_string(end - p) + " chars)";
    else
      out.append(text, p, end - p);
    at = end;
  }
  out.append(text, at, std::string::npos);
  return out;
}

// tinygltf's messages end lines with '\n' and may hold several; the CLI prints one line.
std::string one_line(const std::string& raw) {
  const std::string text = shorten_data_uris(raw);
  std::string out;
  bool pending = false;
  for (char ch : text) {
    if (ch == '\n' || ch == '\r') {
      pending = !out.empty();
      continue;
    }
    if (pending) out += "; ";
    pending = false;
    out += ch;
  }
  return out;
}

// tinygltf looks for every image file; those the loader refused are named once by grant_images
// or the texture binder instead.
bool is_image_lookup_note(const std::string& line) {
  return line.rfind("File not found : ", 0) == 0 || line.rfind("Failed to load external 'uri' for image", 0) == 0;
}

void add_warnings(const std::string& text, std::vector<std::string>& out) {
  std::string line;
  for (char ch : text + "\n") {
    if (ch == '\n' || ch == '\r') {
      if (!line.empty() && !is_image_lookup_note(line)) out.push_back(line);
      line.clear();
    } else {
      line += ch;
    }
  }
}

std::uint32_t le32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}

// GLB framing per glTF 2.0 section 4.4: a 12-byte header, then a JSON chunk first.
gltf::JsonFacts check_glb(std::span<const unsigned char> bytes) {
  if (bytes.size() < 20)
    fail("truncated GLB: " + std::to_string(bytes.size()) +
         " bytes, less than a header and one chunk header");
  const std::uint32_t version = le32(&bytes[4]);
  const std::uint32_t length = le32(&bytes[8]);
  if (version != 2) fail("GLB version " + std::to_string(version) + " is not supported (need 2)");
  if (length > bytes.size())
    fail("truncated GLB: header says " + std::to_string(length) + " bytes, file has " +
         std::to_string(bytes.size()));
  const std::uint32_t json_len = le32(&bytes[12]);
  if (std::memcmp(&bytes[16], "JSON", 4) != 0) fail("malformed GLB: first chunk is not JSON");
  if (std::uint64_t(json_len) + 20 > length)
    fail("truncated GLB: JSON chunk of " + std::to_string(json_len) + " bytes runs past the end");
  std::size_t at = 20 + std::size_t(json_len);
  at = (at + 3) & ~std::size_t{3};
  if (at + 8 <= length) {
    const std::uint32_t bin_len = le32(&bytes[at]);
    if (std::uint64_t(at) + 8 + bin_len > length)
      fail("truncated GLB: BIN chunk of " + std::to_string(bin_len) + " bytes runs past the end");
  }
  return gltf::scan_json(std::string_view(reinterpret_cast<const char*>(&bytes[20]), json_len));
}

// Run on the pre-scan, before tinygltf parses anything, so a file that needs an extension Raio
// lacks is named as such rather than failing later on what the extension changes (a Draco
// accessor without a bufferView, say).
void check_extensions(const gltf::JsonFacts& facts) {
  for (const std::string& ext : facts.extensions_required) {
    if (std::none_of(supported_required.begin(), supported_required.end(),
                     [&](const char* s) { return ext == s; }))
      fail("requires extension " + ext + ", which is not supported");
  }
}

Scene finish(bool ok, const std::string& err, const std::string& warn, const tinygltf::Model& model,
             const std::string& where, const gltf::JsonFacts& facts, const gltf::FileGrant& grant,
             const GltfOptions& options) {
  if (!ok) fail("invalid glTF: " + (err.empty() ? std::string("tinygltf failed") : one_line(err)));
  Scene scene;
  scene.source = where;
  add_warnings(warn, scene.warnings);
  gltf::BuildOptions bo;
  bo.scene = options.scene;
  bo.refused_images = grant.refused_images;
  bo.textures = options.textures;
  for (const std::string& e : facts.extensions_used) bo.quantized |= e == "KHR_mesh_quantization";
  for (const std::string& e : facts.extensions_required) bo.quantized |= e == "KHR_mesh_quantization";
  bo.max_triangles = std::min(options.max_triangles, kMaxTriangles);
  gltf::build_scene(model, scene, bo);
  return scene;
}

// tinygltf joins URIs to this string itself; "" would make them relative to the working folder.
std::string tinygltf_base(const std::filesystem::path& base_dir) {
  return base_dir.empty() ? std::string(".") : base_dir.string();
}

bool uses(const gltf::JsonFacts& facts, const char* ext) {
  return std::find(facts.extensions_used.begin(), facts.extensions_used.end(), ext) != facts.extensions_used.end() ||
         std::find(facts.extensions_required.begin(), facts.extensions_required.end(), ext) !=
             facts.extensions_required.end();
}

// tinygltf 2.7 insists that a primitive's index accessor has a bufferView, which a Draco
// primitive's need not (its indices are in the compressed data): drop those "indices" before
// tinygltf sees them. The JSON was already checked by scan_json (nesting, syntax).
std::string without_draco_indices(std::string_view text) {
  nlohmann::json doc = nlohmann::json::parse(text);
  if (doc.contains("meshes") && doc["meshes"].is_array())
    for (auto& mesh : doc["meshes"])
      if (mesh.is_object() && mesh.contains("primitives") && mesh["primitives"].is_array())
        for (auto& prim : mesh["primitives"])
          if (prim.is_object() && prim.contains("extensions") && prim["extensions"].is_object() &&
              prim["extensions"].contains("KHR_draco_mesh_compression"))
            prim.erase("indices");
  return doc.dump();
}

Scene parse_text(std::string_view text, const std::string& where,
                 const std::filesystem::path& base_dir, const GltfOptions& options) {
  if (text.size() > kMaxGltfFileBytes) fail("file too large (over 4 GiB)");
  const gltf::JsonFacts facts = gltf::scan_json(text);
  check_extensions(facts);
  gltf::FileGrant grant;
  const std::string base = tinygltf_base(base_dir);
  gltf::grant_buffers(facts, base_dir, base, false, options.allow_external_uris, grant);
  gltf::grant_images(facts, base_dir, base, options.allow_external_uris, grant);
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(gltf::keep_encoded_image, nullptr);
  loader.SetFsCallbacks(gltf::granted_fs(grant));
  tinygltf::Model model;
  std::string err, warn;
  std::string edited;
  if (uses(facts, "KHR_draco_mesh_compression")) {
    edited = without_draco_indices(text);
    text = edited;
  }
  const bool ok = loader.LoadASCIIFromString(&model, &err, &warn, text.data(),
                                             static_cast<unsigned int>(text.size()), base);
  return finish(ok, err, warn, model, where, facts, grant, options);
}

Scene parse_glb(std::span<const unsigned char> bytes, const std::string& where,
                const std::filesystem::path& base_dir, const GltfOptions& options) {
  if (bytes.size() > kMaxGltfFileBytes) fail("file too large (over 4 GiB)");
  const gltf::JsonFacts facts = check_glb(bytes);
  check_extensions(facts);
  gltf::FileGrant grant;
  const std::string base = tinygltf_base(base_dir);
  gltf::grant_buffers(facts, base_dir, base, true, options.allow_external_uris, grant);
  gltf::grant_images(facts, base_dir, base, options.allow_external_uris, grant);
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(gltf::keep_encoded_image, nullptr);
  loader.SetFsCallbacks(gltf::granted_fs(grant));
  tinygltf::Model model;
  std::string err, warn;
  std::vector<unsigned char> edited;
  if (uses(facts, "KHR_draco_mesh_compression")) {
    // The same edit inside the GLB: a new JSON chunk (space-padded to 4 bytes), the rest as it was.
    const std::uint32_t json_len = le32(&bytes[12]);
    std::string json = without_draco_indices(std::string_view(reinterpret_cast<const char*>(&bytes[20]), json_len));
    while (json.size() % 4) json += ' ';
    const std::size_t rest = (20 + std::size_t(json_len) + 3) & ~std::size_t{3};
    const std::size_t tail = le32(&bytes[8]) > rest ? le32(&bytes[8]) - rest : 0;
    edited.resize(20 + json.size() + tail);
    std::memcpy(edited.data(), bytes.data(), 12);
    auto put32 = [&](std::size_t at, std::uint32_t v) {
      for (int k = 0; k < 4; ++k) edited[at + std::size_t(k)] = static_cast<unsigned char>(v >> (8 * k));
    };
    put32(8, std::uint32_t(edited.size()));
    put32(12, std::uint32_t(json.size()));
    std::memcpy(&edited[16], "JSON", 4);
    std::memcpy(&edited[20], json.data(), json.size());
    if (tail) std::memcpy(&edited[20 + json.size()], &bytes[rest], tail);
    bytes = edited;
  }
  const bool ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                              static_cast<unsigned int>(bytes.size()), base);
  return finish(ok, err, warn, model, where, facts, grant, options);
}

Scene parse_bytes(std::span<const unsigned char> bytes, const std::string& where, const std::string& ext,
                  const std::filesystem::path& base_dir, const GltfOptions& options) {
  if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0)
    return parse_glb(bytes, where, base_dir, options);
  if (ext == ".glb") fail("not a GLB file (no 'glTF' magic at the start)");
  if (bytes.empty()) fail("empty file");
  return parse_text(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), where,
                    base_dir, options);
}

std::vector<unsigned char> read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail("file not found");
  if (std::filesystem::is_directory(path, ec)) fail("is a directory, not a glTF file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) fail("cannot read the file's size: " + ec.message());
  if (size > kMaxGltfFileBytes)
    fail(std::to_string(size) + " bytes: larger than the limit of " + std::to_string(kMaxGltfFileBytes) +
         " (see README \"Limits\")");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open file for reading");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  if (in.bad()) fail("read error");
  return bytes;
}

// Runs one load and turns every failure into raio::Error(where, one line): the loader's own
// problems, running out of memory, and whatever a dependency throws (tinygltf indexes with
// .at() and lets std::out_of_range escape on some malformed files).
template <class Load>
Scene guarded(const std::string& where, Load load) {
  try {
    return load();
  } catch (const gltf::Problem& p) {
    throw Error(where, p.what());
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw Error(where, "out of memory while loading");
  } catch (const std::exception& e) {
    throw Error(where, "loading failed: " + one_line(e.what()));
  }
}

}  // namespace

Scene load_gltf_file(const std::filesystem::path& path, const GltfOptions& options) {
  const std::string where = path.string();
  return guarded(where, [&] {
    const std::vector<unsigned char> bytes = read_file(path);
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return parse_bytes(bytes, where, ext, path.parent_path(), options);
  });
}

Scene load_gltf_text(std::string_view json_text, const std::string& name,
                     const std::filesystem::path& base_dir, const GltfOptions& options) {
  return guarded(name, [&] { return parse_text(json_text, name, base_dir, options); });
}

Scene load_gltf_bytes(std::span<const unsigned char> bytes, const std::string& name,
                      const std::filesystem::path& base_dir, const GltfOptions& options) {
  return guarded(name, [&] { return parse_bytes(bytes, name, "", base_dir, options); });
}

}  // namespace raio
