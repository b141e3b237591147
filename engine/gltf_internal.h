// Pieces of the glTF loader shared by its .cpp files; nothing outside engine/gltf_*.cpp
// includes this (tinygltf is a private dependency of raio_engine).
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <tiny_gltf.h>

#include "gltf_loader.h"
#include "scene.h"
#include "texture_pool.h"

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
// A JSON number used as an index or count: an integer in [-1, 2^31), else fails naming `label`
// (tinygltf's GetNumberAsInt casts any double, which is undefined beyond int's range).
int to_index(const tinygltf::Value& v, const std::string& label);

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
struct ImageRef {
  int index = 0;
  std::string uri;  // external files only (data URIs are decoded by tinygltf)
};
struct JsonFacts {
  std::vector<BufferRef> buffers;
  std::vector<ImageRef> images;
  std::vector<std::string> extensions_required;
  std::vector<std::string> extensions_used;
};
JsonFacts scan_json(std::string_view text);

// Buffer files the loader may read, keyed by the path tinygltf will ask for; the values are
// the files checked by resolve_buffer_uri. Everything else (image files included) does not
// exist as far as tinygltf can tell.
struct FileGrant {
  std::map<std::string, std::filesystem::path> files;
  std::map<int, std::string> refused_images;  // image index -> why its file was not granted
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
// Image files: each external image URI is resolved like a buffer's (inside base_dir unless
// allow_external, a regular file, at most kMaxImageFileBytes); those that pass are granted,
// the others are recorded in grant.refused_images (a warning when a material uses them).
void grant_images(const JsonFacts& facts, const std::filesystem::path& base_dir, const std::string& tinygltf_base,
                  bool allow_external, FileGrant& grant);
// tinygltf file-system callbacks that read only what grant holds.
tinygltf::FsCallbacks granted_fs(FileGrant& grant);

// Accessor reading with every offset checked against its buffer view and buffer; handles
// byteStride and sparse substitution. `what` names the attribute in messages ("POSITION").
std::vector<glm::vec3> read_vec3_float(const tinygltf::Model& model, int accessor,
                                       const std::string& what);
std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int accessor);
// Any vertex attribute as vec4s: FLOAT, or (KHR_mesh_quantization, COLOR_0 and TEXCOORD_n in
// core glTF) BYTE/UNSIGNED_BYTE/SHORT/UNSIGNED_SHORT, normalized or not, per glTF 2.0
// section 3.11's decoding. components: what the accessor's type must hold (2, 3, or 3 or 4
// when `or_four`); missing components are 0 (w: 1).
std::vector<glm::vec4> read_attribute(const tinygltf::Model& model, int accessor, const std::string& what,
                                      int components, bool or_four, bool quantized_ok);

// Texture slot of a material: textureInfo's index, texCoord and KHR_texture_transform.
struct TextureSlot {
  int index = -1;
  int texcoord = 0;
  const tinygltf::Value* transform = nullptr;
};

// Images decoded once, pooled once per (image, colour space, mipmapped), a TextureRef per use.
class TextureBinder {
 public:
  TextureBinder(const tinygltf::Model& model, Scene& scene, const std::map<int, std::string>& refused,
                bool enabled = true);
  // The TextureRef index for slot (srgb: a colour texture), or RAIO_NO_TEXTURE after a warning
  // when its image cannot be used. Fails on an index or sampler that does not exist and on
  // sampler enums glTF does not define.
  std::uint32_t bind(const TextureSlot& slot, bool srgb, const std::string& label);
  bool uses_texcoord1() const { return uses_texcoord1_; }

 private:
  struct Decoded {
    bool tried = false, ok = false;
    Rgba8Image image;
  };
  const Rgba8Image* image(int index);
  std::string image_label(int index) const;
  void warn_image(int index, const std::string& why);
  const tinygltf::Model& model_;
  Scene& scene_;
  std::vector<Decoded> images_;
  std::map<std::tuple<int, bool, bool>, PooledImage> pooled_;
  std::set<int> warned_textures_;
  std::map<int, std::string> refused_;
  bool enabled_ = true;
  bool uses_texcoord1_ = false;
};
// tinygltf image callback: keeps the encoded bytes (see gltf_texture.cpp).
bool keep_encoded_image(tinygltf::Image* image, const int index, std::string* err, std::string* warn, int w, int h,
                        const unsigned char* bytes, int size, void* user);

// Materials per docs/materials.md. warnings collects notes for the user.
struct MappedMaterial {
  gpu::Material phong{};
  gpu::ShadingMaterial inputs{};  // textures bound through the TextureBinder
  enum class Alpha { opaque, mask, blend } alpha = Alpha::opaque;
  bool double_sided = false;
  bool varies = false;  // some texture bound: evaluated per hit
};
MappedMaterial map_material(const tinygltf::Material& material, int index, TextureBinder& textures,
                            std::vector<std::string>& warnings);
// Raio's default material (no material named) in the same terms.
MappedMaterial default_mapped_material();

// Cameras and KHR_lights_punctual lights placed by their node's world matrix.
CameraDesc map_camera(const tinygltf::Camera& camera, int index, const glm::dmat4& world);
gpu::Light map_light(const tinygltf::Light& light, int index, const glm::dmat4& world);

// The node walk: fills triangles, normals, materials, cameras and lights of a parsed model.
struct BuildOptions {
  int scene = -1;          // GltfOptions::scene
  bool quantized = false;  // the file uses KHR_mesh_quantization: integer attribute types allowed
  std::map<int, std::string> refused_images;  // FileGrant::refused_images
  bool textures = true;                       // GltfOptions::textures
  // At most max_triangles triangles (checked before each primitive's are added).
  std::size_t max_triangles = kMaxTriangles;
};
void build_scene(const tinygltf::Model& model, Scene& scene, const BuildOptions& options);

}  // namespace raio::gltf
