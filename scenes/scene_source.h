// One name for every way a scene arrives: a glTF/GLB path, a built-in (paper:f9) or a
// generated mesh (gen:sphere:100000).
#pragma once
#include <string>

#include "engine/scene.h"

namespace raio {
inline constexpr const char* kDefaultScene = "paper:f9";
// Throws raio::Error naming the spec or file and the problem.
Scene load_scene_spec(const std::string& spec);
}  // namespace raio
