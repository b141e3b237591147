// glTF 2.0 (.gltf with external or data-URI buffers, or .glb) to raio::Scene.
//
// Load order, which the primid AOV reports, is fixed here: a depth-first walk of the default
// scene's root nodes (scene 0 when none is marked default), each node's mesh primitives in
// order, each primitive's triangles in index order. Triangles that are degenerate or have
// non-finite vertices are dropped by add_triangle() and counted, so ids stay dense.
// Materials follow docs/materials.md. Every failure is a raio::Error with a one-line message
// whose where() is the file (or the name given to load_gltf_text).
//
// Files are hostile until checked (README "Limits"): the JSON's nesting, the node hierarchy
// and every size are checked against the limits below before anything is allocated for them,
// and buffer and image URIs resolve inside the asset's folder only. Images are decoded from
// memory (engine/texture_decode.h), their declared size checked before any pixel is allocated.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "scene.h"

namespace raio {

// Deeper JSON is refused before any parser recurses into it (glTF's own objects nest ~8 deep).
inline constexpr std::size_t kMaxJsonDepth = 64;
// tinygltf takes a 32-bit length; checked before the file is read.
inline constexpr std::uint64_t kMaxGltfFileBytes = (std::uint64_t{1} << 32) - 1;
// External buffer files, checked (by size on disk) before they are read.
inline constexpr std::uint64_t kMaxBufferBytes = (std::uint64_t{1} << 32) - 1;
inline constexpr std::size_t kMaxNodes = std::size_t{1} << 20;
// Elements of one accessor (vertices, indices), checked before its array is allocated.
inline constexpr std::size_t kMaxAccessorElements = std::size_t{1} << 28;
// Triangles of a whole scene (48 B each, plus normals and BVH nodes), checked per primitive
// before its triangles are added.
inline constexpr std::size_t kMaxTriangles = std::size_t{1} << 26;
// External image files, checked (by size on disk) before they are read.
inline constexpr std::uint64_t kMaxImageFileBytes = std::uint64_t{1} << 30;

struct GltfOptions {
  // Lets buffer URIs leave the asset's folder: `..` above it, absolute paths, file: URIs.
  bool allow_external_uris = false;
  // Which of the file's scenes to load (--scene N); -1: the default scene (or scene 0).
  int scene = -1;
  // Decode and bind textures; false: every material keeps its factors (--no-textures).
  bool textures = true;
  // Lower than kMaxTriangles for callers with less memory to spend (the fuzz target).
  std::size_t max_triangles = kMaxTriangles;
};

// .gltf or .glb, told apart by the GLB magic bytes rather than the file name.
Scene load_gltf_file(const std::filesystem::path& path, const GltfOptions& options = {});

// A .gltf document held in memory; relative buffer URIs resolve against base_dir.
Scene load_gltf_text(std::string_view json_text, const std::string& name,
                     const std::filesystem::path& base_dir, const GltfOptions& options = {});

// .gltf text or .glb bytes held in memory (the fuzz target's entry point).
Scene load_gltf_bytes(std::span<const unsigned char> bytes, const std::string& name,
                      const std::filesystem::path& base_dir, const GltfOptions& options = {});

}  // namespace raio
