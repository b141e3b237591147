#include "support/gltf_writer.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

namespace raio::test {

GltfWriter::GltfWriter() {
  doc_ = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", nlohmann::json::array()}}}},
          {"nodes", nlohmann::json::array()}, {"meshes", nlohmann::json::array()},
          {"accessors", nlohmann::json::array()}, {"bufferViews", nlohmann::json::array()}};
}

int GltfWriter::add_view(const void* data, std::size_t size, std::size_t byte_stride) {
  while (bin_.size() % 4) bin_.push_back(0);
  nlohmann::json v = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", size}};
  if (byte_stride) v["byteStride"] = byte_stride;
  const auto* p = static_cast<const std::uint8_t*>(data);
  bin_.insert(bin_.end(), p, p + size);
  doc_["bufferViews"].push_back(v);
  return int(doc_["bufferViews"].size()) - 1;
}

int GltfWriter::add_accessor(int view, int component_type, std::size_t count,
                             const std::string& type, std::size_t byte_offset) {
  nlohmann::json a = {{"componentType", component_type}, {"count", count}, {"type", type}};
  if (view >= 0) a["bufferView"] = view;
  if (byte_offset) a["byteOffset"] = byte_offset;
  doc_["accessors"].push_back(a);
  return int(doc_["accessors"].size()) - 1;
}

int GltfWriter::add_vec3(const std::vector<glm::vec3>& values) {
  int view = add_view(values.data(), values.size() * sizeof(glm::vec3));
  return add_accessor(view, kFloat, values.size(), "VEC3");
}

int GltfWriter::add_indices(const std::vector<std::uint32_t>& indices, int component_type) {
  std::vector<std::uint8_t> raw;
  for (std::uint32_t i : indices) {
    if (component_type == kUByte) {
      raw.push_back(std::uint8_t(i));
    } else if (component_type == kUShort) {
      std::uint16_t s = std::uint16_t(i);
      raw.insert(raw.end(), reinterpret_cast<std::uint8_t*>(&s), reinterpret_cast<std::uint8_t*>(&s) + 2);
    } else {
      raw.insert(raw.end(), reinterpret_cast<std::uint8_t*>(&i), reinterpret_cast<std::uint8_t*>(&i) + 4);
    }
  }
  int view = add_view(raw.data(), raw.size());
  return add_accessor(view, component_type, indices.size(), "SCALAR");
}

nlohmann::json GltfWriter::primitive(int position_accessor, int mode, int index_accessor) {
  nlohmann::json p = {{"attributes", {{"POSITION", position_accessor}}}, {"mode", mode}};
  if (index_accessor >= 0) p["indices"] = index_accessor;
  return p;
}

int GltfWriter::add_mesh(const nlohmann::json& primitives) {
  doc_["meshes"].push_back({{"primitives", primitives}});
  return int(doc_["meshes"].size()) - 1;
}

int GltfWriter::add_node(const nlohmann::json& node, bool root) {
  doc_["nodes"].push_back(node);
  int index = int(doc_["nodes"].size()) - 1;
  if (root) doc_["scenes"][0]["nodes"].push_back(index);
  return index;
}

int GltfWriter::add_material(const nlohmann::json& material) {
  doc_["materials"].push_back(material);
  return int(doc_["materials"].size()) - 1;
}

int GltfWriter::add_camera(const nlohmann::json& camera) {
  doc_["cameras"].push_back(camera);
  return int(doc_["cameras"].size()) - 1;
}

int GltfWriter::add_light(const nlohmann::json& light) {
  auto& lights = doc_["extensions"]["KHR_lights_punctual"]["lights"];
  lights.push_back(light);
  auto& used = doc_["extensionsUsed"];
  if (used.is_null() || std::find(used.begin(), used.end(), "KHR_lights_punctual") == used.end())
    used.push_back("KHR_lights_punctual");
  return int(lights.size()) - 1;
}

nlohmann::json GltfWriter::with_buffer(const std::string& uri) const {
  nlohmann::json d = doc_;
  nlohmann::json b = {{"byteLength", bin_.size()}};
  if (!uri.empty()) b["uri"] = uri;
  d["buffers"] = nlohmann::json::array({b});  // not {b}: clang reads that as a copy of b
  return d;
}

std::string GltfWriter::gltf_text() const {
  return with_buffer("data:application/octet-stream;base64," + base64(bin_)).dump(1);
}

void GltfWriter::write_gltf(const std::filesystem::path& path, bool external_bin) const {
  if (!external_bin) {
    write_text(path, gltf_text());
    return;
  }
  std::filesystem::path bin = path;
  bin.replace_extension(".bin");
  write_bytes(bin, bin_);
  write_text(path, with_buffer(bin.filename().string()).dump(1));
}

std::vector<std::uint8_t> GltfWriter::glb_bytes() const {
  std::string json = with_buffer("").dump();
  while (json.size() % 4) json += ' ';
  std::vector<std::uint8_t> bin = bin_;
  while (bin.size() % 4) bin.push_back(0);
  std::vector<std::uint8_t> out;
  auto u32 = [&out](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
  };
  const std::uint32_t total = 12 + 8 + std::uint32_t(json.size()) + 8 + std::uint32_t(bin.size());
  out.insert(out.end(), {'g', 'l', 'T', 'F'});
  u32(2);
  u32(total);
  u32(std::uint32_t(json.size()));
  out.insert(out.end(), {'J', 'S', 'O', 'N'});
  out.insert(out.end(), json.begin(), json.end());
  u32(std::uint32_t(bin.size()));
  out.insert(out.end(), {'B', 'I', 'N', '\0'});
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

void GltfWriter::write_glb(const std::filesystem::path& path) const { write_bytes(path, glb_bytes()); }

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    std::uint32_t v = std::uint32_t(bytes[i]) << 16 | std::uint32_t(bytes[i + 1]) << 8 | bytes[i + 2];
    for (int k = 3; k >= 0; --k) out += table[(v >> (6 * k)) & 63];
  }
  if (i + 1 == bytes.size()) {
    std::uint32_t v = std::uint32_t(bytes[i]) << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    std::uint32_t v = std::uint32_t(bytes[i]) << 16 | std::uint32_t(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

void write_bytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  write_bytes(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

std::filesystem::path fresh_temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("raio-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace raio::test
