// Scenes the binary carries: the paper's test scenes F8 (one triangle) and F9 (22 triangles,
// one light), embedded from scenes/paper_*.gltf at build time and loaded by the glTF loader.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "engine/scene.h"

namespace raio {

std::vector<std::string> builtin_scene_names();  // {"paper:f8", "paper:f9"}
bool is_builtin_scene(std::string_view spec);    // the "paper:" prefix
// Throws raio::Error naming the spec and listing the valid names.
Scene load_builtin_scene(std::string_view spec);

}  // namespace raio
