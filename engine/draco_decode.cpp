#include "draco_decode.h"

#include <stdexcept>

#include <draco/compression/decode.h>

namespace raio {

DracoMesh decode_draco(std::span<const unsigned char> bytes, const std::map<std::string, int>& attribute_ids) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok()) throw std::runtime_error("Draco: " + type.status().error_msg_string());
  if (type.value() != draco::TRIANGULAR_MESH) throw std::runtime_error("Draco data is a point cloud, not a triangle mesh");
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) throw std::runtime_error("Draco: " + decoded.status().error_msg_string());
  std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  DracoMesh out;
  const std::uint32_t points = mesh->num_points();
  out.indices.reserve(std::size_t(mesh->num_faces()) * 3);
  for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
    const draco::Mesh::Face& face = mesh->face(f);
    for (int k = 0; k < 3; ++k) out.indices.push_back(face[k].value());
  }
  for (const auto& [semantic, id] : attribute_ids) {
    const draco::PointAttribute* att = id >= 0 ? mesh->GetAttributeByUniqueId(std::uint32_t(id)) : nullptr;
    if (!att) throw std::runtime_error("Draco data has no attribute " + std::to_string(id) + " (" + semantic + ")");
    const int n = std::min<int>(att->num_components(), 4);
    std::vector<glm::vec4> values(points, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    for (std::uint32_t p = 0; p < points; ++p) {
      float v[4] = {0.0f, 0.0f, 0.0f, 1.0f};
      if (!att->ConvertValue<float>(att->mapped_index(draco::PointIndex(p)), std::int8_t(n), v))
        throw std::runtime_error("Draco attribute " + semantic + " cannot be read as floats");
      values[p] = glm::vec4(v[0], v[1], v[2], v[3]);
    }
    out.attributes.emplace(semantic, std::move(values));
  }
  return out;
}

}  // namespace raio
