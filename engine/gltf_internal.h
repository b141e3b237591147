// Pieces of the glTF loader shared by its .cpp files; nothing outside engine/gltf_*.cpp
// includes this (tinygltf is a private dependency of raio_engine).
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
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

// A double that must fit a float (camera, light and colour values): fails naming `label`.
float to_float(double v, const std::string& label);

// What the loader must know about the JSON before tinygltf parses it, gathered in one
// streaming (non-recursive) pass that also refuses nesting deeper than kMaxJsonDepth, syntax
// errors (with line and column), negative or fractional offsets tinygltf would read as 0,
// zero-length buffers and more than kMaxNodes nodes.
struct BufferRef {
  int index = 0;
  bool has_uri = false;
  bool data_uri = false;
  std::string uri;            // empty for data URIs (they can be megabytes)
  std::uint64_t byte_length = 0;
};
struct JsonFacts {
  std::vector<BufferRef> buffers;
};
JsonFacts scan_json(std::string_view text);

// Buffer files the loader may read, keyed by the path tinygltf will ask for; the values are
// the files checked by resolve_buffer_uri. Everything else (image files included) does not
// exist as far as tinygltf can tell.
struct FileGrant {
  std::map<std::string, std::filesystem::path> files;
};
// Resolves an external buffer URI per glTF 2.0 section 3.6.1.1 (an RFC 3986 relative
// reference, percent-decoded) inside base_dir; fails naming the URI when it leaves the folder
// (`..`, an absolute path, file:, a symbolic link) unless allow_external, names a folder,
// does not exist or its size differs from byteLength.
std::filesystem::path resolve_buffer_uri(const BufferRef& buffer, const std::filesystem::path& base_dir,
                                         bool allow_external);
// Fills grant with every external buffer of facts (tinygltf's lookup key -> checked file);
// fails for a buffer without a URI unless it is a GLB's first (its BIN chunk).
// tinygltf_base is the base_dir string handed to tinygltf.
void grant_buffers(const JsonFacts& facts, const std::filesystem::path& base_dir,
                   const std::string& tinygltf_base, bool glb, bool allow_external, FileGrant& grant);
// tinygltf file-system callbacks that read only what grant holds.
tinygltf::FsCallbacks granted_fs(FileGrant& grant);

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
