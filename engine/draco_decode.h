// KHR_draco_mesh_compression: one primitive's compressed buffer view decoded with Google's
// Draco (Debian's libdraco) into plain attribute arrays and triangle indices.
#pragma once
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace raio {

struct DracoMesh {
  std::map<std::string, std::vector<glm::vec4>> attributes;  // by glTF semantic
  std::vector<std::uint32_t> indices;                          // 3 per triangle
};

// attribute_ids: the extension's "attributes" (semantic -> Draco unique id). Throws
// std::runtime_error with Draco's reason when the data does not decode, names a missing
// attribute, or is not a triangle mesh.
DracoMesh decode_draco(std::span<const unsigned char> bytes, const std::map<std::string, int>& attribute_ids);

}  // namespace raio
