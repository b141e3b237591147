// Builds small glTF 2.0 documents for loader tests: raw bytes go into one buffer (written as a
// base64 data URI, an external .bin, or a GLB BIN chunk) and the JSON is edited directly, so a
// test can state exactly the odd layout (stride, sparse, index type) it means to check.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace raio::test {

constexpr int kFloat = 5126;
constexpr int kUByte = 5121;
constexpr int kUShort = 5123;
constexpr int kUInt = 5125;

class GltfWriter {
 public:
  GltfWriter();

  nlohmann::json& doc() { return doc_; }
  std::vector<std::uint8_t>& bytes() { return bin_; }

  // Appends bytes (4-byte aligned) as a new bufferView; returns its index.
  int add_view(const void* data, std::size_t size, std::size_t byte_stride = 0);
  // An accessor over an existing view.
  int add_accessor(int view, int component_type, std::size_t count, const std::string& type,
                   std::size_t byte_offset = 0);
  // Tightly packed float VEC3 data (positions, normals) with its own view and accessor.
  int add_vec3(const std::vector<glm::vec3>& values);
  // Index data of the given component type (kUByte, kUShort, kUInt).
  int add_indices(const std::vector<std::uint32_t>& indices, int component_type);

  // A primitive {"attributes": {"POSITION": pos}, "mode": mode[, "indices": idx]}.
  static nlohmann::json primitive(int position_accessor, int mode = 4, int index_accessor = -1);
  int add_mesh(const nlohmann::json& primitives);
  // Appends a node; if root, also lists it in scene 0. Returns the node index.
  int add_node(const nlohmann::json& node, bool root = true);
  int add_material(const nlohmann::json& material);
  int add_camera(const nlohmann::json& camera);
  int add_light(const nlohmann::json& light);  // KHR_lights_punctual, added to extensionsUsed

  // The document with the buffer as a data URI.
  std::string gltf_text() const;
  // The document referring to an external buffer file (written next to it by write_gltf).
  void write_gltf(const std::filesystem::path& path, bool external_bin = false) const;
  std::vector<std::uint8_t> glb_bytes() const;
  void write_glb(const std::filesystem::path& path) const;

 private:
  nlohmann::json with_buffer(const std::string& uri) const;
  nlohmann::json doc_;
  std::vector<std::uint8_t> bin_;
};

std::string base64(const std::vector<std::uint8_t>& bytes);
void write_bytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes);
void write_text(const std::filesystem::path& path, const std::string& text);
// A fresh directory under the system temp dir, unique to this test process and `name`.
std::filesystem::path fresh_temp_dir(const std::string& name);

}  // namespace raio::test
