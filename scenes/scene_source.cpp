#include "scene_source.h"

#include "builtin_scenes.h"
#include "engine/error.h"
#include "engine/gltf_loader.h"
#include "generated_scenes.h"

namespace raio {

Scene load_scene_spec(const std::string& spec, const GltfOptions& gltf) {
  if (is_builtin_scene(spec)) return load_builtin_scene(spec);
  if (is_generated_scene(spec)) return generate_scene(spec);
  return load_gltf_file(spec, gltf);
}

}  // namespace raio
