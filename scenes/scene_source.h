// One name for every way a scene arrives: a glTF/GLB path, a built-in (paper:f9) or a
// generated mesh (gen:sphere:100000).
#pragma once
#include <string>

#include "engine/gltf_loader.h"
#include "engine/scene.h"

namespace raio {
inline constexpr const char* kDefaultScene = "paper:f9";
// Throws raio::Error naming the spec or file and the problem.
// gltf: how a file's buffer URIs may resolve (--allow-external-uris).
Scene load_scene_spec(const std::string& spec, const GltfOptions& gltf = {});
}  // namespace raio
