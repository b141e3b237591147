// Pieces of the glTF loader shared by its .cpp files; nothing outside engine/gltf_*.cpp
// includes this (tinygltf is a private dependency of raio_engine).
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <tiny_gltf.h>

#include "scene.h"

namespace raio::gltf {

// A problem in the document. Thrown without the file name; load_gltf_* catch it and rethrow
// it as raio::Error with where() = the file, so each piece need not carry the path around.
class Problem : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
[[noreturn]] void fail(const std::string& what);

// Accessor reading with every offset checked against its buffer view and buffer; handles
// byteStride and sparse substitution. `what` names the attribute in messages ("POSITION").
std::vector<glm::vec3> read_vec3_float(const tinygltf::Model& model, int accessor,
                                       const std::string& what);
std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int accessor);

// Materials per docs/materials.md. warnings collects notes for the user.
gpu::Material map_material(const tinygltf::Material& material, int index,
                           std::vector<std::string>& warnings);
bool material_uses_textures(const tinygltf::Material& material);

// Cameras and KHR_lights_punctual lights placed by their node's world matrix.
CameraDesc map_camera(const tinygltf::Camera& camera, int index, const glm::dmat4& world);
gpu::Light map_light(const tinygltf::Light& light, int index, const glm::dmat4& world);

// The node walk: fills triangles, normals, materials, cameras and lights of a parsed model.
void build_scene(const tinygltf::Model& model, Scene& scene);

}  // namespace raio::gltf
