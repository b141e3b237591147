// glTF 2.0 (.gltf with external or data-URI buffers, or .glb) to raio::Scene.
//
// Load order, which the primid AOV reports, is fixed here: a depth-first walk of the default
// scene's root nodes (scene 0 when none is marked default), each node's mesh primitives in
// order, each primitive's triangles in index order. Triangles that are degenerate or have
// non-finite vertices are dropped by add_triangle() and counted, so ids stay dense.
// Materials follow docs/materials.md. Every failure is a raio::Error with a one-line message
// whose where() is the file (or the name given to load_gltf_text).
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "scene.h"

namespace raio {

// .gltf or .glb, told apart by the GLB magic bytes rather than the file name.
Scene load_gltf_file(const std::filesystem::path& path);

// A .gltf document held in memory; relative buffer URIs resolve against base_dir.
Scene load_gltf_text(std::string_view json_text, const std::string& name,
                     const std::filesystem::path& base_dir);

}  // namespace raio
